#include "control/arm_servo.h"

#include <cmath>
#include <stdexcept>

namespace handsim {

struct ArmServoController::Mode {
  bool servoing = false;       ///< a frame has been taken: the reference is the servo ramp
  double t_anchor = 0;         ///< time of the last frame
  ArmJoints q_anchor{};        ///< q_r at that frame
  ArmJoints qdot{};            ///< q̇_c since that frame
  double next_frame_s = 0;
  long frames = 0, lost_frames = 0;
  ServoCommand last;           ///< the last frame's command
};

ArmServoController::ArmServoController(const HandModel& model, const ArmServoOptions& options)
    : model_(model), opt_(options) {
  if (opt_.joints.size() != 6)
    throw std::invalid_argument("ArmServoController: " + std::to_string(opt_.joints.size()) + " arm joints given, 6 expected");
  for (const std::string& name : opt_.joints) {
    int j = -1;
    try {
      j = model_.jointIndex(name);
    } catch (const std::exception& e) {
      throw std::invalid_argument(std::string("ArmServoController: ") + e.what());
    }
    const JointInfo& info = model_.joints()[j];
    if (info.actuated_index < 0 || info.type != JointType::Revolute)
      throw std::invalid_argument("ArmServoController: arm joint '" + name + "' is not an actuated revolute joint");
    joint_.push_back(j);
  }
  if (opt_.waypoints.empty()) throw std::invalid_argument("ArmServoController: no waypoint");
  for (size_t k = 1; k < opt_.waypoints.size(); ++k)
    if (!(opt_.waypoints[k].t_s > opt_.waypoints[k - 1].t_s))
      throw std::invalid_argument("ArmServoController: waypoint " + std::to_string(k) + " time " +
                                  std::to_string(opt_.waypoints[k].t_s) + " s is not after the previous one");
  if (!(std::isfinite(opt_.wn_rad_per_s) && opt_.wn_rad_per_s >= 0 && std::isfinite(opt_.zeta) && opt_.zeta >= 0))
    throw std::invalid_argument("ArmServoController: wn_rad_per_s and zeta must be finite and >= 0");
  if (!(opt_.frame_period_s > 0 && std::isfinite(opt_.frame_period_s)))
    throw std::invalid_argument("ArmServoController: frame_period_s must be > 0");
  kp_ = opt_.wn_rad_per_s * opt_.wn_rad_per_s;
  kd_ = 2 * opt_.zeta * opt_.wn_rad_per_s;
}

void ArmServoController::realizeTopology(SimTK::State& state) const {
  mode_index_ = model_.forces().allocateDiscreteVariable(state, SimTK::Stage::Dynamics, new SimTK::Value<Mode>(Mode{}));
}

const ArmServoController::Mode& ArmServoController::mode(const SimTK::State& s) const {
  return SimTK::Value<Mode>::downcast(model_.forces().getDiscreteVariable(s, mode_index_)).get();
}

ArmJoints ArmServoController::armQ(const SimTK::State& s) const {
  ArmJoints q{};
  for (int i = 0; i < 6; ++i) q[i] = s.getQ()[model_.joints()[joint_[i]].q_index];
  return q;
}

void ArmServoController::waypointReference(double t, ArmJoints& q, ArmJoints& qdot, ArmJoints& qddot) const {
  const std::vector<ArmWaypoint>& w = opt_.waypoints;
  qdot.fill(0);
  qddot.fill(0);
  if (t <= w.front().t_s || w.size() == 1) {
    q = t <= w.front().t_s ? w.front().q_rad : w.back().q_rad;
    return;
  }
  if (t >= w.back().t_s) {
    q = w.back().q_rad;
    return;
  }
  size_t k = 0;
  while (t >= w[k + 1].t_s) ++k;
  // minimum jerk: s = 10τ³ - 15τ⁴ + 6τ⁵, ds/dτ = 30τ²(1-τ)², d²s/dτ² = 60τ(1-τ)(1-2τ)
  const double T = w[k + 1].t_s - w[k].t_s, tau = (t - w[k].t_s) / T;
  const double s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
  const double ds = 30 * tau * tau * (1 - tau) * (1 - tau) / T;
  const double dds = 60 * tau * (1 - tau) * (1 - 2 * tau) / (T * T);
  for (int i = 0; i < 6; ++i) {
    const double dq = w[k + 1].q_rad[i] - w[k].q_rad[i];
    q[i] = w[k].q_rad[i] + dq * s;
    qdot[i] = dq * ds;
    qddot[i] = dq * dds;
  }
}

void ArmServoController::reference(const SimTK::State& s, ArmJoints& q, ArmJoints& qdot, ArmJoints& qddot) const {
  const Mode& m = mode(s);
  if (!m.servoing) return waypointReference(s.getTime(), q, qdot, qddot);
  // q_r = q_r(t_n) + q̇_c (t - t_n)
  const double dt = s.getTime() - m.t_anchor;
  for (int i = 0; i < 6; ++i) {
    q[i] = m.q_anchor[i] + m.qdot[i] * dt;
    qdot[i] = m.qdot[i];
    qddot[i] = 0;
  }
}

void ArmServoController::torque(const SimTK::State& s, ArmJoints& tau) const {
  ArmJoints q_r, qd_r, qdd_r;
  reference(s, q_r, qd_r, qdd_r);
  // u̇ = v on the arm's u, 0 elsewhere; f = M u̇ + C + G (gravity as applied body forces)
  const int nu = s.getNU();
  SimTK::Vector udot(nu, 0.0), zero_f(nu, 0.0), f(nu);
  for (int i = 0; i < 6; ++i) {
    const int u = model_.joints()[joint_[i]].q_index;
    udot[u] = qdd_r[i] + kd_ * (qd_r[i] - s.getU()[u]) + kp_ * (q_r[i] - s.getQ()[u]);
  }
  model_.matter().calcResidualForceIgnoringConstraints(s, zero_f, model_.gravity().getBodyForces(s), udot, f);
  for (int i = 0; i < 6; ++i) tau[i] = f[model_.joints()[joint_[i]].q_index];
}

void ArmServoController::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                                   SimTK::Vector& mobilityForces) const {
  ArmJoints tau;
  torque(s, tau);
  for (int i = 0; i < 6; ++i) mobilityForces[model_.joints()[joint_[i]].q_index] += tau[i];
}

void ArmServoController::evalEvents(const SimTK::State& s, double* g) const {
  if (opt_.servo) g[0] = s.getTime() - mode(s).next_frame_s;
}

void ArmServoController::onStart(SimTK::State& s) const {
  Mode m;
  m.next_frame_s = std::max(s.getTime(), servoStart());
  SimTK::Value<Mode>::updDowncast(model_.forces().updDiscreteVariable(s, mode_index_)).upd() = m;
}

void ArmServoController::onRoot(SimTK::State& s, const int* dirs) const {
  if (!opt_.servo || dirs[0] == 0) return;
  ArmJoints q_r, qd_r, qdd_r;
  reference(s, q_r, qd_r, qdd_r);
  model_.system().realize(s, SimTK::Stage::Velocity);
  Mode m = mode(s);
  const ServoCommand c = opt_.servo(s, m.last, m.frames);
  m.servoing = true;
  m.t_anchor = s.getTime();
  m.q_anchor = q_r;
  m.qdot = c.lost ? ArmJoints{} : c.qdot_rad_per_s;
  m.last = c;
  m.lost_frames += c.lost ? 1 : 0;
  ++m.frames;
  m.next_frame_s = servoStart() + static_cast<double>(m.frames) * opt_.frame_period_s;
  SimTK::Value<Mode>::updDowncast(model_.forces().updDiscreteVariable(s, mode_index_)).upd() = m;
}

ArmServoStatus ArmServoController::status(const SimTK::State& s) const {
  ArmServoStatus st;
  ArmJoints qdd;
  reference(s, st.q_ref_rad, st.qdot_ref_rad_per_s, qdd);
  torque(s, st.tau_Nm);
  const Mode& m = mode(s);
  st.servoing = m.servoing;
  st.frames = m.frames;
  st.lost_frames = m.lost_frames;
  st.goal = m.last.goal;
  st.error_px = m.last.error_px;
  st.visible = m.last.visible;
  return st;
}

ArmServoController& addArmServo(HandModel& model, const ArmServoOptions& options) {
  auto* impl = new ArmServoController(model, options);
  SimTK::Force::Custom(model.forces(), impl);
  return *impl;
}

}  // namespace handsim
