// Grip-force regulation of a multi-finger grasp and the internal-force split
// of its contact forces.
//
// GripForceRegulator: per finger a (the contacts on the links its motor
// moves), with Σ normal force F_a (N) supplied by the driver (control/ does
// not know the contact model) and a motor (an actuated joint) whose closing
// direction is s_a = ±1, an integral force loop on top of whatever else drives
// the motor (e.g. control/auto_grasp.h):
//   τ_a = s_a z_a (N m | N on the motor's u),
//   ż_a = k_i (F_set - F_a) once the finger has touched the object, 0 before,
// z_a a Simbody z variable, z_a(0) = 0, held in [-τ_max, τ_max] (anti-windup:
// ż_a = 0 at a bound when the error drives it further). "Has touched" is a
// second z variable w_a, ẇ_a = [F_a > 0] (the contact time so far; > 0 once
// touched): no windup during the approach, and a finger that loses its
// contact closes again. τ_a is continuous (only ż_a switches, at the first
// contact), and at rest in contact F_a = F_set.
// With a contact of torque-to-force gain c_a = ∂F_a/∂τ_a the loop is
// first-order at low frequency: F_a - F_set ∝ e^(-k_i c_a t).
//
// Internal-force split: the contact forces f = (f_1..f_n) on the object (N,
// World) at the points p_i give the object the wrench w = G f about a
// reference point p_ref (the object's centre of mass), G = [I ...; [p_i - p_ref]× ...]
// (6 x 3n). f = f_b + f_int with f_b = G⁺ G f (the least-norm forces of the
// same wrench: those balancing gravity and the other external loads when the
// object is at rest) and f_int = f - f_b in the null space of G (the internal,
// squeezing forces: G f_int = 0).
#pragma once
#include <Eigen/Dense>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "model/hand_model.h"
#include "model/simbody.h"

namespace handsim {

/// F[a] = Σ normal force (N) of finger a's contacts, at a State realized to Velocity.
using FingerNormalForces = std::function<void(const SimTK::State&, std::vector<double>& F_N)>;

struct GripFinger {
  std::string motor;          ///< actuated joint driven (its u receives τ_a)
  double closing_sign = 1;    ///< s_a: +1 when a positive τ closes the finger on the object, else -1
  /// This finger's F_set (N, > 0); NaN: GripForceOptions::setpoint_N. A thumb opposing two
  /// fingers (the BarrettHand's F3) balances them at about twice their force.
  double setpoint_N = std::numeric_limits<double>::quiet_NaN();
};

struct GripForceOptions {
  std::vector<GripFinger> fingers;
  double setpoint_N = 0;                 ///< F_set per finger (N), > 0
  double integral_gain_Nm_per_Ns = 1;    ///< k_i (N m per N s), > 0
  double torque_limit_Nm = std::numeric_limits<double>::infinity();  ///< τ_max (N m | N), > 0
  FingerNormalForces normal_forces;      ///< required: one value per finger
};

class GripForceRegulator : public SimTK::Force::Custom::Implementation {
 public:
  /// Throws std::invalid_argument on: no fingers, an unknown or non-actuated
  /// motor (naming it), a closing sign not ±1, a setpoint, gain or torque limit
  /// that is not finite and > 0 (the limit may be +inf; a finger's own setpoint, when
  /// given, too), or no normal_forces.
  GripForceRegulator(const HandModel& model, const GripForceOptions& options);
  /// Number of regulated fingers n (one motor each).
  int numFingers() const { return static_cast<int>(opt_.fingers.size()); }
  /// The options as given (setpoint N, gain N m/(N s), limit N m).
  const GripForceOptions& options() const { return opt_; }
  /// F_set of finger a (N): its own setpoint, else the options' one.
  double setpoint(int a) const;
  /// τ_a = s_a z_a of each finger (N m | N) at `state`.
  std::vector<double> torques(const SimTK::State& state) const;
  /// F_a of each finger (N), state realized to Velocity.
  std::vector<double> normalForces(const SimTK::State& state) const;

  /// Adds τ_a to each motor's mobility force and sets ż_a, ẇ_a (state realized to Velocity).
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  /// Allocates the z variables (z_a and w_a per finger, 0 at start).
  void realizeTopology(SimTK::State& state) const override;

 private:
  const HandModel& model_;
  GripForceOptions opt_;
  std::vector<int> joint_;               // each finger's motor joint (index into model.joints())
  mutable SimTK::ZIndex z_;              // topology information: z_a at z_ + a, w_a at z_ + n + a
};

/// Builds the regulator, adds it to model.forces() (before finalize()) and returns it.
GripForceRegulator& addGripForceRegulator(HandModel& model, const GripForceOptions& options);

/// Grasp matrix G (6 x 3n) of point contacts at p_W[i] (m, World) about p_ref_W:
/// w = G f = (Σ f_i, Σ (p_i - p_ref) × f_i) (N, N m; World).
Eigen::MatrixXd graspMatrix(const std::vector<Eigen::Vector3d>& p_W, const Eigen::Vector3d& p_ref_W);

struct InternalForceSplit {
  Eigen::VectorXd f_balancing_N;   ///< f_b = G⁺ G f (3n, N, World)
  Eigen::VectorXd f_internal_N;    ///< f_int = f - f_b, G f_int = 0
  Eigen::Matrix<double, 6, 1> wrench;  ///< w = G f (N, N m)
};

/// f = G⁺ G f + (I - G⁺ G) f (G⁺ the pseudo-inverse, any rank). Throws
/// std::invalid_argument unless G has 6 rows and f as many entries as G columns.
InternalForceSplit splitContactForces(const Eigen::MatrixXd& G, const Eigen::VectorXd& f_N);

}  // namespace handsim
