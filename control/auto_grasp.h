// GraspIt! auto-grasp ([GraspIt] §3.2, §4) as a dynamic controller, with
// the BarrettHand breakaway clutch ([GraspIt] §4.2).
//
// Each actuated DOF ("motor") a is a torque-limited velocity servo on a ramping
// reference:  q_ref(t) = q_anchor + v_a max(0, t - t_anchor), clipped to the joint
// limit (t_anchor: the run's start, or AutoGraspOptions::start_s if later),  tau_a = sat(Kp (q_ref - q_mot) + Kd (v_ref - q̇_mot), tau_max).
// Auto-grasp rule: when a link touches the object, every motor driving a joint
// before that link in its chain stops: its reference freezes at
// max(q_ref, q_mot + tau_grip / Kp) (in the closing direction), so it holds
// with at least the grip torque; motors of later joints keep closing until
// they touch or reach their limit.
//
// Breakaway (one entry per coupled follower joint f, e.g. the distal fk_j3 with
// q_f = m q_a + o): while engaged the motor drives the leader a (the coupler
// carries the follower). When the motor torque in the closing direction
// exceeds the breakaway torque (the proximal link is obstructed) the clutch
// slips: the follower's CoordinateCoupler is disabled, the leader holds at its
// reference of that instant (non-backdrivable worm drive) and the motor drives
// the follower alone in motor coordinates, q_mot = (q_f - o) / m,
// tau_f = tau_mot / m (same motor power). A contact on links before f does not
// stop a clutched motor (engaged: the clutch decides; broken away: the motor
// drives only f). The clutch
// re-engages when the motion reverses back past the coupling line,
// q_f < m q_a + o - hysteresis.
//
// Event resolution: the switching conditions are event functions
// (eventCount / evalEvents / onRoot) meant for a root-finding integrator
// (sim/integrators.h CVODE): the integration stops at the located root,
// onRoot changes the State (modes, Constraint::disable/enable), the integrator
// restarts. Contact status comes from a driver-supplied function (control/
// does not know the contact model); it is read at onStart and at every root
// (the contact model's onset roots), so stops latch at the contact onset.
#pragma once
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "model/hand_model.h"
#include "model/simbody.h"

namespace handsim {

/// in_contact[l] for every link l of model.links(); state realized to Velocity.
using LinkContactStatus = std::function<void(const SimTK::State&, std::vector<bool>& in_contact)>;

/// One actuated DOF's servo (motor coordinates = the leader joint's q, rad | m).
struct AutoGraspMotor {
  double velocity = 0;          ///< closing velocity v (rad/s | m/s); 0: holds its start position
  double kp = 0;                ///< N m/rad | N/m, >= 0
  double kd = 0;                ///< N m s/rad | N s/m, >= 0
  double torque_limit = std::numeric_limits<double>::infinity();  ///< |tau| bound, > 0
  double grip_torque = 0;       ///< minimum holding torque after a contact stop, >= 0
};

/// A clutch on the coupling of follower joint `follower` (e.g. "f1_j3").
struct BreakawaySpec {
  std::string follower;
  double torque = 0;            ///< breakaway motor torque (N m), >= 0
};

struct AutoGraspOptions {
  std::vector<AutoGraspMotor> motors;   ///< one per model.actuatedJoints(), in that order
  std::vector<BreakawaySpec> breakaway;
  double reengage_hysteresis = 1e-4;    ///< rad, > 0
  /// Broken away, the leader holds with Kp_hold = scale Kp (stiff, like the worm drive), >= 1.
  double leader_hold_kp_scale = 20;
  /// From this time on every motor opens at -v from where it is (tests re-engagement); +inf: never.
  double reverse_at_s = std::numeric_limits<double>::infinity();
  /// The ramps start here (the motors hold their start position before: e.g.
  /// while an arm carries the hand to the object); -inf: at the run's start.
  double start_s = -std::numeric_limits<double>::infinity();
  LinkContactStatus contact_status;     ///< required
};

enum class MotorMode { Running = 0, Stopped = 1 };

/// Per-motor status at one instant.
struct MotorStatus {
  MotorMode mode = MotorMode::Running;
  double q_ref = 0, q_mot = 0, tau = 0;  ///< reference, motor coordinate, applied motor torque
  double stop_time_s = -1;               ///< < 0: not stopped
  int stopped_by_link = -1;              ///< index into model.links() of the contact that stopped it
};

/// Per-clutch status at one instant.
struct BreakawayStatus {
  std::string follower;
  bool engaged = true;
  int breakaways = 0, reengagements = 0;
  double first_breakaway_s = -1;         ///< < 0: never
  double leader_hold_q = 0;              ///< leader reference held since the last breakaway
};

struct AutoGraspStatus {
  double t_s = 0;
  std::vector<MotorStatus> motors;
  std::vector<BreakawayStatus> clutches;
  bool reversed = false;
};

class AutoGraspController : public SimTK::Force::Custom::Implementation {
 public:
  /// Throws std::invalid_argument naming the joint and the key on: a motors
  /// count != numActuated, negative or non-finite gains / grip torque, a torque
  /// limit <= 0, a breakaway follower that is unknown or not coupled to a motor
  /// (ModelError text included), a negative breakaway torque, hysteresis <= 0,
  /// a missing contact_status.
  AutoGraspController(const HandModel& model, const AutoGraspOptions& options);

  /// Event functions (g_i; a root where g_i falls through 0 switches):
  /// per clutch: breakaway tau_break - dir tau_mot, re-engage
  /// q_f - (m q_a + o) + hysteresis; one more for t - reverse_at_s.
  int eventCount() const;
  void evalEvents(const SimTK::State& state, double* g) const;
  /// Latches contact stops from contact_status (state realized to Velocity).
  void onStart(SimTK::State& state) const;
  /// dirs[i] = -1 / +1 / 0 for this controller's events (eventCount() entries);
  /// applies breakaway / re-engagement / reversal, then latches contact stops.
  void onRoot(SimTK::State& state, const int* dirs) const;

  AutoGraspStatus status(const SimTK::State& state) const;
  /// Joint indices (into model.joints()) before link l in its chain, root first.
  const std::vector<int>& jointsBefore(int link) const { return path_[link]; }

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  void realizeTopology(SimTK::State& state) const override;

  struct Mode;  ///< the discrete state (per motor, per clutch)

 private:
  struct Clutch {
    std::string follower;
    int joint = -1, motor = -1;
    double m = 1, o = 0;       ///< q_f = m q_a + o
    double torque = 0;
  };
  const Mode& mode(const SimTK::State& s) const;
  Mode& updMode(SimTK::State& s) const;
  double qRef(const Mode& md, int a, double t, double* v_ref) const;
  double motorTorque(const SimTK::State& s, const Mode& md, int a, double* q_mot) const;
  void latchContacts(SimTK::State& s) const;

  const HandModel& model_;
  AutoGraspOptions opt_;
  std::vector<int> motor_joint_;       ///< each motor's leader joint (index into model.joints())
  // q (== u) indices exist once the model is finalized: looked up at use
  int qa(int a) const { return model_.joints()[motor_joint_[a]].q_index; }
  int qf(const Clutch& c) const { return model_.joints()[c.joint].q_index; }
  std::vector<double> lower_, upper_;  ///< motor-coordinate limits (engaged)
  std::vector<int> clutch_of_motor_;   ///< -1 or index into clutches_
  std::vector<Clutch> clutches_;
  std::vector<std::vector<int>> path_;
  // Topology information, not per-run data: the index of the Mode discrete
  // variable, set by realizeTopology (as Simbody's own subsystems store the
  // indices they allocate there); the Mode itself lives in each State.
  mutable SimTK::DiscreteVariableIndex mode_index_;
};

/// Range [lo, hi] of motor `motor`'s coordinate (its leader joint's q, rad | m)
/// over which the leader and every joint coupled to it stay within their URDF
/// limits: lower_f <= m q + o <= upper_f for each follower (bounds swap when
/// m < 0); ±inf where unlimited. Throws std::out_of_range on a bad motor index.
std::pair<double, double> motorRange(const HandModel& model, int motor);

/// GraspIt!'s DOF closing velocity when the config gives none (rad/s | m/s): a
/// motor starting at q0 in [lo, hi] closes toward the farther end of its range,
/// reaching it in close_time_s: v = (q_far − q0) / T. 0 (the motor holds) when
/// both ends are equally far (within 1e-9 of the range: a spread or abduction
/// joint at its centre) or an end is infinite. Throws std::invalid_argument if
/// close_time_s is not finite and > 0.
double defaultClosingVelocity(double lo, double hi, double q0, double close_time_s);

/// Adds the controller (constructed here) to model.forces(); returns it. Call before finalize().
AutoGraspController& addAutoGrasp(HandModel& model, const AutoGraspOptions& options);

}  // namespace handsim
