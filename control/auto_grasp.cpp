#include "control/auto_grasp.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/model_error.h"

namespace handsim {

struct AutoGraspController::Mode {
  struct Motor {
    MotorMode mode = MotorMode::Running;
    double anchor_t = NAN, anchor_q = NAN;  ///< ramp start (set by onStart)
    double hold_q = 0;
    double stop_t = -1;
    int stopped_by = -1;
  };
  struct Clutch {
    bool engaged = true;
    int breakaways = 0, reengagements = 0;
    double first_t = -1, leader_hold = 0;
  };
  std::vector<Motor> motors;
  std::vector<Clutch> clutches;
  bool reversed = false;
};

namespace {

double sat(double x, double limit) { return std::clamp(x, -limit, limit); }
double sign(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); }

void checkNonNegative(double v, const std::string& what) {
  if (!(v >= 0) || !std::isfinite(v))
    throw std::invalid_argument("auto-grasp: " + what + " must be finite and >= 0, got " + std::to_string(v));
}

}  // namespace

AutoGraspController::AutoGraspController(const HandModel& model, const AutoGraspOptions& options)
    : model_(model), opt_(options) {
  const auto& joints = model.joints();
  const int na = model.numActuated();
  if (static_cast<int>(opt_.motors.size()) != na)
    throw std::invalid_argument("auto-grasp: motors: " + std::to_string(opt_.motors.size()) + " given, the hand has " +
                                std::to_string(na) + " actuated DOFs");
  if (!opt_.contact_status) throw std::invalid_argument("auto-grasp: contact_status function is required");
  if (!(opt_.leader_hold_kp_scale >= 1) || !std::isfinite(opt_.leader_hold_kp_scale))
    throw std::invalid_argument("auto-grasp: leader_hold_kp_scale must be finite and >= 1");
  if (!(opt_.reengage_hysteresis > 0))
    throw std::invalid_argument("auto-grasp: reengage_hysteresis must be > 0");
  for (int a = 0; a < na; ++a) {
    const JointInfo& j = joints[model.actuatedJoints()[a]];
    const AutoGraspMotor& m = opt_.motors[a];
    if (!std::isfinite(m.velocity))
      throw std::invalid_argument("auto-grasp: velocity of joint '" + j.name + "' must be finite");
    checkNonNegative(m.kp, "kp of joint '" + j.name + "'");
    checkNonNegative(m.kd, "kd of joint '" + j.name + "'");
    checkNonNegative(m.grip_torque, "grip_torque of joint '" + j.name + "'");
    if (!(m.torque_limit > 0))
      throw std::invalid_argument("auto-grasp: torque_limit of joint '" + j.name + "' must be > 0");
    motor_joint_.push_back(model.actuatedJoints()[a]);
    const std::pair<double, double> range = motorRange(model, a);
    lower_.push_back(range.first);
    upper_.push_back(range.second);
  }
  clutch_of_motor_.assign(na, -1);
  for (const BreakawaySpec& b : opt_.breakaway) {
    Clutch c;
    c.follower = b.follower;
    try {
      c.joint = model.jointIndex(b.follower);
      model.coupler(c.joint);
    } catch (const ModelError& e) {
      throw std::invalid_argument("auto-grasp: breakaway follower '" + b.follower + "': " + e.what());
    }
    const JointInfo& j = joints[c.joint];
    if (!(j.multiplier > 0))
      throw std::invalid_argument("auto-grasp: breakaway follower '" + b.follower + "': coupling multiplier must be > 0");
    checkNonNegative(b.torque, "breakaway torque of '" + b.follower + "'");
    c.motor = joints[j.leader].actuated_index;
    if (clutch_of_motor_[c.motor] >= 0)
      throw std::invalid_argument("auto-grasp: breakaway follower '" + b.follower + "': motor '" +
                                  joints[j.leader].name + "' already has a clutch");
    c.m = j.multiplier;
    c.o = j.offset;
    c.torque = b.torque;
    clutch_of_motor_[c.motor] = static_cast<int>(clutches_.size());
    clutches_.push_back(c);
  }
  path_ = jointsBeforeLinks(model);  // joints before each link, root first
}

const AutoGraspController::Mode& AutoGraspController::mode(const SimTK::State& s) const {
  return SimTK::Value<Mode>::downcast(model_.forces().getDiscreteVariable(s, mode_index_)).get();
}

AutoGraspController::Mode& AutoGraspController::updMode(SimTK::State& s) const {
  return SimTK::Value<Mode>::updDowncast(model_.forces().updDiscreteVariable(s, mode_index_)).upd();
}

void AutoGraspController::realizeTopology(SimTK::State& state) const {
  Mode m;
  m.motors.resize(opt_.motors.size());
  m.clutches.resize(clutches_.size());
  mode_index_ = model_.forces().allocateDiscreteVariable(state, SimTK::Stage::Dynamics, new SimTK::Value<Mode>(m));
}

double AutoGraspController::qRef(const Mode& md, int a, double t, double* v_ref) const {
  const Mode::Motor& m = md.motors[a];
  if (m.mode == MotorMode::Stopped) {
    *v_ref = 0;
    return m.hold_q;
  }
  double lo = lower_[a], hi = upper_[a];
  const int c = clutch_of_motor_[a];
  if (c >= 0 && !md.clutches[c].engaged) {
    // broken away: the follower's own range in motor coordinates
    const JointInfo& j = model_.joints()[clutches_[c].joint];
    lo = j.has_limits ? (j.lower - j.offset) / j.multiplier : -INFINITY;
    hi = j.has_limits ? (j.upper - j.offset) / j.multiplier : INFINITY;
  }
  const double v = md.reversed ? -opt_.motors[a].velocity : opt_.motors[a].velocity;
  // q_ref = q_anchor + v max(0, t - t_anchor), clipped to [lo, hi]
  const bool started = t >= m.anchor_t;
  const double q = m.anchor_q + (started ? v * (t - m.anchor_t) : 0.0);
  const double qc = std::clamp(q, std::min(lo, m.anchor_q), std::max(hi, m.anchor_q));
  *v_ref = started && qc == q ? v : 0;
  return qc;
}

double AutoGraspController::motorTorque(const SimTK::State& s, const Mode& md, int a, double* q_mot_out) const {
  const int c = clutch_of_motor_[a];
  double q_mot, u_mot;
  if (c >= 0 && !md.clutches[c].engaged) {
    // q_mot = (q_f - o) / m
    const Clutch& cl = clutches_[c];
    q_mot = (s.getQ()[qf(cl)] - cl.o) / cl.m;
    u_mot = s.getU()[qf(cl)] / cl.m;
  } else {
    q_mot = s.getQ()[qa(a)];
    u_mot = s.getU()[qa(a)];
  }
  double v_ref = 0;
  const double q_ref = qRef(md, a, s.getTime(), &v_ref);
  if (q_mot_out) *q_mot_out = q_mot;
  const AutoGraspMotor& m = opt_.motors[a];
  // tau = sat(Kp (q_ref - q_mot) + Kd (v_ref - q̇_mot))
  return sat(m.kp * (q_ref - q_mot) + m.kd * (v_ref - u_mot), m.torque_limit);
}

void AutoGraspController::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                                    SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const {
  const Mode& md = mode(s);
  for (size_t a = 0; a < opt_.motors.size(); ++a) {
    if (std::isnan(md.motors[a].anchor_t))
      throw std::logic_error("AutoGraspController: onStart(state) was not called before integrating");
    const double tau = motorTorque(s, md, static_cast<int>(a), nullptr);
    const int c = clutch_of_motor_[a];
    if (c >= 0 && !md.clutches[c].engaged) {
      const Clutch& cl = clutches_[c];
      const AutoGraspMotor& m = opt_.motors[a];
      // follower: tau_f = tau_mot / m; leader held: tau_a = sat(s Kp (q_hold - q_a) - Kd q̇_a)
      mobilityForces[qf(cl)] += tau / cl.m;
      mobilityForces[qa(a)] +=
          sat(opt_.leader_hold_kp_scale * m.kp * (md.clutches[c].leader_hold - s.getQ()[qa(a)]) - m.kd * s.getU()[qa(a)], m.torque_limit);
    } else {
      mobilityForces[qa(a)] += tau;
    }
  }
}

int AutoGraspController::eventCount() const { return 2 * static_cast<int>(clutches_.size()) + 1; }

void AutoGraspController::evalEvents(const SimTK::State& s, double* g) const {
  const Mode& md = mode(s);
  for (size_t c = 0; c < clutches_.size(); ++c) {
    const Clutch& cl = clutches_[c];
    const int a = cl.motor;
    const double dir = sign(md.reversed ? -opt_.motors[a].velocity : opt_.motors[a].velocity);
    const bool engaged = md.clutches[c].engaged;
    // breakaway: tau_break - dir tau_mot
    g[2 * c] = engaged && dir > 0 && md.motors[a].mode == MotorMode::Running ? cl.torque - dir * motorTorque(s, md, a, nullptr)
                                                                            : 1.0;
    // re-engage: q_f - (m q_a + o) + hysteresis
    g[2 * c + 1] = engaged ? 1.0
                           : s.getQ()[qf(cl)] - (cl.m * s.getQ()[qa(a)] + cl.o) + opt_.reengage_hysteresis;
  }
  g[2 * clutches_.size()] = std::isfinite(opt_.reverse_at_s) ? s.getTime() - opt_.reverse_at_s : -1.0;
}

void AutoGraspController::onStart(SimTK::State& s) const {
  Mode& md = updMode(s);
  for (size_t a = 0; a < md.motors.size(); ++a) {
    md.motors[a].anchor_t = std::max(s.getTime(), opt_.start_s);
    md.motors[a].anchor_q = s.getQ()[qa(a)];
  }
  latchContacts(s);
}

void AutoGraspController::onRoot(SimTK::State& s, const int* dirs) const {
  const double t = s.getTime();
  Mode md = mode(s);
  const int nc = static_cast<int>(clutches_.size());
  std::vector<double> q_ref(md.motors.size());
  for (size_t a = 0; a < md.motors.size(); ++a) {
    double v = 0;
    q_ref[a] = qRef(md, static_cast<int>(a), t, &v);
  }
  for (int c = 0; c < nc; ++c) {
    Mode::Clutch& mc = md.clutches[c];
    if (dirs[2 * c] < 0 && mc.engaged) {
      // clutch slips: leader holds its reference, coupler released
      mc.engaged = false;
      mc.leader_hold = q_ref[clutches_[c].motor];
      if (mc.breakaways++ == 0) mc.first_t = t;
      model_.coupler(clutches_[c].joint).disable(s);
    } else if (dirs[2 * c + 1] < 0 && !mc.engaged) {
      mc.engaged = true;
      ++mc.reengagements;
      model_.coupler(clutches_[c].joint).enable(s);
    }
  }
  if (dirs[2 * nc] > 0 && !md.reversed) {
    // open from where each motor is
    md.reversed = true;
    for (size_t a = 0; a < md.motors.size(); ++a) {
      md.motors[a].mode = MotorMode::Running;
      md.motors[a].anchor_q = q_ref[a];
      md.motors[a].anchor_t = t;
    }
  }
  updMode(s) = md;
  latchContacts(s);
}

void AutoGraspController::latchContacts(SimTK::State& s) const {
  if (mode(s).reversed) return;
  model_.system().realize(s, SimTK::Stage::Velocity);
  std::vector<bool> in_contact(model_.links().size(), false);
  opt_.contact_status(s, in_contact);
  Mode md = mode(s);
  const auto& joints = model_.joints();
  bool changed = false;
  for (size_t l = 0; l < in_contact.size(); ++l) {
    if (!in_contact[l]) continue;
    const std::vector<int>& path = path_[l];
    for (int j : path) {
      const JointInfo& ji = joints[j];
      const int a = ji.actuated_index >= 0 ? ji.actuated_index : (ji.coupled ? joints[ji.leader].actuated_index : -1);
      if (a < 0 || md.motors[a].mode == MotorMode::Stopped) continue;
      const int c = clutch_of_motor_[a];
      // a clutched motor stops only for links after its follower: before the
      // follower, the engaged clutch decides by torque, and a broken-away
      // motor no longer drives the (held) leader
      if (c >= 0 && std::find(path.begin(), path.end(), clutches_[c].joint) == path.end())
        continue;
      const AutoGraspMotor& m = opt_.motors[a];
      double v = 0, q_mot = 0;
      const double q_ref = qRef(md, a, s.getTime(), &v);
      motorTorque(s, md, a, &q_mot);
      // hold = max_dir(q_ref, q_mot + dir tau_grip / Kp)
      const double dir = sign(m.velocity);
      const double grip_q = m.kp > 0 ? q_mot + dir * m.grip_torque / m.kp : q_ref;
      Mode::Motor& mm = md.motors[a];
      mm.hold_q = dir >= 0 ? std::max(q_ref, grip_q) : std::min(q_ref, grip_q);
      mm.mode = MotorMode::Stopped;
      mm.stop_t = s.getTime();
      mm.stopped_by = static_cast<int>(l);
      changed = true;
    }
  }
  if (changed) updMode(s) = md;
}

AutoGraspStatus AutoGraspController::status(const SimTK::State& s) const {
  const Mode& md = mode(s);
  AutoGraspStatus st;
  st.t_s = s.getTime();
  st.reversed = md.reversed;
  for (size_t a = 0; a < md.motors.size(); ++a) {
    MotorStatus ms;
    ms.mode = md.motors[a].mode;
    double v = 0;
    ms.q_ref = qRef(md, static_cast<int>(a), s.getTime(), &v);
    ms.tau = motorTorque(s, md, static_cast<int>(a), &ms.q_mot);
    ms.stop_time_s = md.motors[a].stop_t;
    ms.stopped_by_link = md.motors[a].stopped_by;
    st.motors.push_back(ms);
  }
  for (size_t c = 0; c < clutches_.size(); ++c) {
    BreakawayStatus b;
    b.follower = clutches_[c].follower;
    b.engaged = md.clutches[c].engaged;
    b.breakaways = md.clutches[c].breakaways;
    b.reengagements = md.clutches[c].reengagements;
    b.first_breakaway_s = md.clutches[c].first_t;
    b.leader_hold_q = md.clutches[c].leader_hold;
    st.clutches.push_back(b);
  }
  return st;
}

std::pair<double, double> motorRange(const HandModel& model, int motor) {
  const std::vector<JointInfo>& joints = model.joints();
  const int leader = model.actuatedJoints().at(static_cast<size_t>(motor));
  const JointInfo& l = joints[leader];
  double lo = l.has_limits ? l.lower : -INFINITY, hi = l.has_limits ? l.upper : INFINITY;
  // coupled followers: lower_f <= m q + o <= upper_f, the bounds swap when m < 0
  for (const JointInfo& j : joints) {
    if (!j.coupled || j.leader != leader || !j.has_limits || j.multiplier == 0) continue;
    const double a = (j.lower - j.offset) / j.multiplier, b = (j.upper - j.offset) / j.multiplier;
    lo = std::max(lo, std::min(a, b));
    hi = std::min(hi, std::max(a, b));
  }
  return {lo, hi};
}

double defaultClosingVelocity(double lo, double hi, double q0, double close_time_s) {
  if (!(close_time_s > 0) || !std::isfinite(close_time_s))
    throw std::invalid_argument("auto-grasp: close time must be finite and > 0");
  if (!std::isfinite(lo) || !std::isfinite(hi)) return 0;
  // toward the farther end: v = (q_far − q0) / T; none when both are equally far
  const double to_hi = hi - q0, to_lo = q0 - lo;
  if (std::abs(to_hi - to_lo) <= 1e-9 * (hi - lo)) return 0;
  return (to_hi > to_lo ? to_hi : -to_lo) / close_time_s;
}

AutoGraspController& addAutoGrasp(HandModel& model, const AutoGraspOptions& options) {
  auto* c = new AutoGraspController(model, options);
  SimTK::Force::Custom(model.forces(), c);
  return *c;
}

}  // namespace handsim
