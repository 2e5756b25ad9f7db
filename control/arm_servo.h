// A six-axis arm carrying a hand ([VisionGrasp] steps 3-4): joint computed
// torque on the arm's joints of one HandModel that holds arm and hand; the
// hand's motors belong to another controller (control/auto_grasp.h).
//
// Reference through waypoints (t_k, q_k), a minimum-jerk blend per segment:
//   q_r = q_k + (q_{k+1} - q_k) s(τ),  s = 10τ³ - 15τ⁴ + 6τ⁵,  τ = (t - t_k) / (t_{k+1} - t_k)
// (q̇_r, q̈_r zero at every waypoint). After the last waypoint, image-based
// visual servoing: at each camera frame t_n = t_last + n T the driver's servo
// law returns a joint rate q̇_c (from the image features it measures); then
//   q_r(t) = q_r(t_n) + q̇_c (t - t_n),  q̇_r = q̇_c,  q̈_r = 0.
// The law ([Barrett2013] eqs. 14-16 on the arm's coordinates):
//   v = q̈_r + Kd (q̇_r - q̇) + Kp (q_r - q)  on the arm's u, 0 on every other u,
//   τ_arm = [M(q) u̇ + C(q,u) + G(q)]_arm with u̇ = v  (Simbody inverse dynamics).
// The model includes the hand, so its weight and inertia are compensated; a
// grasped object is not in it (its weight is rejected by the PD alone).
//
// The camera frames are events (eventCount / evalEvents / onRoot, as
// control/auto_grasp.h) for a root-finding integrator: g = t - t_next.
#pragma once
#include <array>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "model/hand_model.h"
#include "model/simbody.h"

namespace handsim {

using ArmJoints = std::array<double, 6>;

/// A waypoint of the arm reference: joint angles (rad) at time t_s.
struct ArmWaypoint {
  double t_s = 0;
  ArmJoints q_rad{};
};

/// What the servo law decides at one camera frame.
struct ServoCommand {
  ArmJoints qdot_rad_per_s{};  ///< joint rate until the next frame
  int goal = 0;                ///< the goal it servos to (the law may advance it)
  double error_px = std::numeric_limits<double>::quiet_NaN();  ///< RMS image feature error
  int visible = 0;             ///< features seen in this frame
  bool lost = false;           ///< too few features: the arm holds (q̇_c = 0)
  std::vector<double> memory;  ///< what the law keeps to the next frame (e.g. the tracked pose)
};

/// The servo law at a camera frame: State realized to Velocity, the previous
/// frame's command (a default one at the first frame) and the frame number n.
using ServoLaw = std::function<ServoCommand(const SimTK::State&, const ServoCommand& last, long frame)>;

struct ArmServoOptions {
  std::vector<std::string> joints;       ///< the six arm joints (actuated, revolute), base first
  std::vector<ArmWaypoint> waypoints;    ///< >= 1, strictly increasing times; before the first: hold it
  double wn_rad_per_s = 20, zeta = 1;    ///< Kp = ωn², Kd = 2 ζ ωn
  double frame_period_s = 1.0 / 30;      ///< camera frame period T (> 0)
  ServoLaw servo;                        ///< empty: hold the last waypoint
};

/// The controller's state at one instant (for logging).
struct ArmServoStatus {
  ArmJoints q_ref_rad{}, qdot_ref_rad_per_s{}, tau_Nm{};
  bool servoing = false;
  long frames = 0;           ///< camera frames taken
  long lost_frames = 0;      ///< frames with a lost track
  int goal = 0;
  double error_px = std::numeric_limits<double>::quiet_NaN();
  int visible = 0;
};

class ArmServoController : public SimTK::Force::Custom::Implementation {
 public:
  /// Throws std::invalid_argument naming the problem: not six joints, a joint
  /// that is unknown, not actuated or not revolute (ModelError text), no
  /// waypoint, waypoint times not strictly increasing, ωn or ζ < 0 or not
  /// finite, a frame period <= 0.
  ArmServoController(const HandModel& model, const ArmServoOptions& options);

  /// One event (g = t - t_next_frame) when there is a servo law, else none.
  int eventCount() const { return opt_.servo ? 1 : 0; }
  void evalEvents(const SimTK::State& state, double* g) const;
  /// Resets the mode (no frame taken; the first frame at the last waypoint).
  void onStart(SimTK::State& state) const;
  /// A camera frame (dirs[0] != 0): anchors the reference and asks the servo law.
  void onRoot(SimTK::State& state, const int* dirs) const;

  /// Reference and torque at `state` (realized to Velocity).
  ArmServoStatus status(const SimTK::State& state) const;
  /// q_r, q̇_r, q̈_r of the waypoint blend at t (rad, rad/s, rad/s²); holds the
  /// first waypoint before it and the last after it.
  void waypointReference(double t_s, ArmJoints& q, ArmJoints& qdot, ArmJoints& qddot) const;
  /// The arm's joint angles in `state` (rad).
  ArmJoints armQ(const SimTK::State& state) const;
  double servoStart() const { return opt_.waypoints.back().t_s; }

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  void realizeTopology(SimTK::State& state) const override;

  struct Mode;  ///< the discrete state: the servo anchor, rate and goal

 private:
  const Mode& mode(const SimTK::State& s) const;
  void reference(const SimTK::State& s, ArmJoints& q, ArmJoints& qdot, ArmJoints& qddot) const;
  void torque(const SimTK::State& s, ArmJoints& tau) const;

  const HandModel& model_;
  ArmServoOptions opt_;
  std::vector<int> joint_;  ///< index into model.joints() of each arm joint
  double kp_ = 0, kd_ = 0;
  // Topology information (set by realizeTopology, as in control/auto_grasp.h), not per-run data.
  mutable SimTK::DiscreteVariableIndex mode_index_;
};

/// Adds the controller (constructed here) to model.forces(); returns it. Call before finalize().
ArmServoController& addArmServo(HandModel& model, const ArmServoOptions& options);

}  // namespace handsim
