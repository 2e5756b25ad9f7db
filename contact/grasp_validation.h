// The field's grasp success test, in the dynamics ([DexGraspNet2023], [DexGraspBench2025];
// docs/references.md). From a closed grasp, the
// object is released (a free body with its mass and inertia, excluded from gravity) while
// each actuated joint holds with its final torque plus a servo about its final position,
//   τ_k = τ_hold,k + kp (q_k* − q_k) − kd q̇_k,
// and six independent continuations push the object with F = m g_test d at its centre of
// mass, d = ±x, ±y, ±z of World, for hold_s each. A direction passes when the object's
// centre of mass stays within the displacement bound and its rotation within the angle
// bound for the whole hold (a strict pair and DexGraspBench's 10 cm / 180°).
// Frames: World W, object O (its body frame). Units: SI.
#pragma once
#include <string>
#include <vector>

#include <cmath>
#include <functional>

#include "contact/contact_force.h"
#include "model/hand_model.h"
#include "sim/integrators.h"

namespace handsim {

struct HoldTestOptions {
  double g_test_m_per_s2 = 9.81;        ///< disturbance per unit mass
  double hold_s = 1.0;                  ///< each continuation's duration
  double sample_dt_s = 0.01;            ///< displacement and rotation checked at these samples
  double strict_displacement_m = 0.02, strict_rotation_rad = 15 * M_PI / 180;
  double bench_displacement_m = 0.10, bench_rotation_rad = M_PI;  ///< DexGraspBench's thresholds
  /// Hold servo gains per actuated joint (N m/rad and N m s/rad, or N/m and N s/m); empty:
  /// 3 and 0.05 for every joint.
  std::vector<double> kp, kd;
  SimulationOptions sim;                ///< integrator, accuracy (t_final_s, sample_dt_s, events are set here)
  /// Polled at every sample and after each continuation (optional): it may throw to
  /// abandon the test (e.g. on a stop signal); the exception propagates out of
  /// validateGraspHold (the throw inside a sample ends that continuation; the one after it
  /// leaves).
  std::function<void()> poll;
};

struct HoldDirection {
  std::string name;                     ///< "+x", "-x", ...
  SimTK::Vec3 d_W{0};
  double max_displacement_m = 0;        ///< max over the samples of |c(t) − c(0)|, c the centre of mass
  double max_rotation_rad = 0;          ///< max over the samples of the angle of R_WO(0)ᵀ R_WO(t)
  double final_displacement_m = 0;
  SimTK::Vec3 final_offset_W{0};        ///< c(end) − c(0), World
  int contacts_at_end = 0;              ///< hand-object pairs in contact at the end
  bool pass_strict = false, pass_bench = false;
  std::string status;                   ///< "ok", or the integrator's failure reason (a failure does not pass)
};

struct HoldTestResult {
  double initial_penetration_m = 0;     ///< the deepest hand-object pair at the release
  std::vector<HoldDirection> directions;  ///< +x, -x, +y, -y, +z, -z
  int directions_passed = 0;            ///< strict
  bool success = false;                 ///< all six pass, strict
  double max_displacement_m = 0, max_rotation_rad = 0;  ///< over the six
};

/// Runs the six continuations on a new model of `desc` (options `mo`) with `object` made
/// free (mass object.mass_kg), the contact `points` and `contact_options`, the hand at
/// actuated coordinates q_hand with zero velocity and the object at object.X_WO at rest.
/// tau_hold: per actuated joint. Throws std::invalid_argument on sizes that do not match
/// the model, a half-space object or non-positive mass, durations or thresholds.
HoldTestResult validateGraspHold(const HandDescription& desc, const ModelOptions& mo, ContactObjectSpec object,
                             const std::vector<ContactPointSpec>& points, const ContactOptions& contact_options,
                             const SimTK::Vector& q_hand, const SimTK::Vector& tau_hold, const HoldTestOptions& options);

}  // namespace handsim
