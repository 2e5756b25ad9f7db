#include "control/impedance_control.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace handsim {

namespace {

// One value per task axis from `given` (1 entry: all k axes; k entries: one per axis).
std::vector<double> perAxis(const std::vector<double>& given, int k, const std::string& what, const std::string& name,
                            bool positive) {
  if (given.size() != 1 && given.size() != static_cast<size_t>(k))
    throw std::invalid_argument(what + ": " + name + " has " + std::to_string(given.size()) +
                                " entries, expected 1 (all task axes) or " + std::to_string(k) + " (one per task axis)");
  std::vector<double> out = given.size() == 1 ? std::vector<double>(k, given.front()) : given;
  for (int i = 0; i < k; ++i)
    if (!std::isfinite(out[i]) || out[i] < 0 || (positive && out[i] == 0))
      throw std::invalid_argument(what + ": " + name + " of task axis " + std::to_string(i) + " must be finite and " +
                                  (positive ? "> 0" : ">= 0") + ", got " + std::to_string(out[i]));
  return out;
}

Eigen::Vector3d eig(const SimTK::Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

}  // namespace

CartesianImpedance::CartesianImpedance(const HandModel& plant, const StationTask& task,
                                       std::shared_ptr<const CartesianReference> reference,
                                       const ImpedanceGains& gains, TipForceSensor sensor,
                                       const ControllerOptions& options, const ForceTrackingOptions& tracking)
    : HandController(plant, options), task_(task), reference_(std::move(reference)), gains_(gains),
      sensor_(std::move(sensor)), tracking_(tracking) {
  const std::string what = "CartesianImpedance on '" + task.link + "'";
  if (!reference_) throw std::invalid_argument(what + ": no reference");
  const int k = static_cast<int>(task.axes_W.size());
  if (k < 1 || k > 3) throw std::invalid_argument(what + ": expected 1 to 3 task axes, got " + std::to_string(k));
  P_.resize(k, 3);
  for (int i = 0; i < k; ++i) P_.row(i) = eig(task.axes_W[i]).transpose();
  if (!(P_ * P_.transpose()).isApprox(Eigen::MatrixXd::Identity(k, k), 1e-9))
    throw std::invalid_argument(what + ": task axes must be orthonormal");
  K_ = perAxis(gains.stiffness_N_per_m, k, what, "stiffness (N/m)", false);
  B_ = perAxis(gains.damping_Ns_per_m, k, what, "damping (N s/m)", false);
  shaped_ = !gains.inertia_kg.empty();
  M_ = shaped_ ? perAxis(gains.inertia_kg, k, what, "inertia (kg)", true) : std::vector<double>(k, 0.0);
  kf_ = gains.force_gain.empty() ? std::vector<double>(k, 0.0) : perAxis(gains.force_gain, k, what, "force gain", false);
  const Eigen::VectorXd Fd = P_ * eig(gains.F_Tip_W_desired);
  if (!Fd.allFinite()) throw std::invalid_argument(what + ": desired force must be finite");
  Fd_.assign(Fd.data(), Fd.data() + k);
  bool needs_sensor = shaped_;
  for (double g : kf_) needs_sensor = needs_sensor || g != 0;
  if (needs_sensor && !sensor_)
    throw std::invalid_argument(what + ": inertia shaping and force gains need a force sensor");
  if (!std::isfinite(gains.null_damping_Nms) || gains.null_damping_Nms < 0)
    throw std::invalid_argument(what + ": null-space damping must be finite and >= 0");
  if (!std::isfinite(gains.sensor_lag_s) || gains.sensor_lag_s < 0)
    throw std::invalid_argument(what + ": sensor lag must be finite and >= 0 s");
  if (gains.sensor_lag_s > 0 && !sensor_) throw std::invalid_argument(what + ": a sensor lag needs a force sensor");
  if (tracking.mode != ForceTracking::None) {
    for (int i = 0; i < k; ++i)
      if (Fd_[i] != 0) {
        if (ft_axis_ >= 0) throw std::invalid_argument(what + ": force tracking needs F_d on one task axis, got several");
        ft_axis_ = i;
      }
    if (ft_axis_ < 0) throw std::invalid_argument(what + ": force tracking needs a desired force F_d != 0 on a task axis");
    ft_sign_ = Fd_[ft_axis_] > 0 ? 1 : -1;
    if (!(K_[ft_axis_] > 0))
      throw std::invalid_argument(what + ": force tracking with a reference needs stiffness > 0 on the force axis " +
                                  std::to_string(ft_axis_));
    if (!std::isfinite(tracking.environment_position_m))
      throw std::invalid_argument(what + ": force tracking needs the environment position x_e (finite, m)");
    if (!std::isfinite(tracking.environment_stiffness_N_per_m) || !(tracking.environment_stiffness_N_per_m > 0))
      throw std::invalid_argument(what + ": force tracking needs an environment stiffness > 0 N/m (adaptive: the initial estimate)");
    if (tracking.mode == ForceTracking::Adaptive) {
      if (!std::isfinite(tracking.adaptation_rate_per_s) || !(tracking.adaptation_rate_per_s > 0))
        throw std::invalid_argument(what + ": the adaptation rate must be finite and > 0 1/s");
      if (!std::isfinite(tracking.adaptation_deadband_m) || !(tracking.adaptation_deadband_m > 0))
        throw std::invalid_argument(what + ": the adaptation deadband must be finite and > 0 m");
      if (!sensor_) throw std::invalid_argument(what + ": the adaptive stiffness estimate needs a force sensor");
      K_floor_ = 1e-3 * tracking.environment_stiffness_N_per_m;
    }
  }
  const LinkInfo& li = controllerModel().copy().link(task.link);
  mobod_ = li.mobod;
  p_B_ = li.X_BL * task.p_L;
}

double CartesianImpedance::guardSpeed(int axis) const {
  if (K_.at(axis) > 0) return 0;
  if (B_[axis] == 0) return INFINITY;
  return (1 + kf_[axis]) * std::abs(Fd_[axis]) / B_[axis];
}

void CartesianImpedance::realizeTopology(SimTK::State& state) const {
  HandController::realizeTopology(state);
  const int na = numActuated(), k = static_cast<int>(P_.rows());
  Scratch sc(InverseDynamicsWorkspace(controllerModel().dynamicsModel(), controllerModel().actuation()), na, k);
  scratch_index_ = allocateRunData(state, sc);
  if (gains_.sensor_lag_s > 0) z_lag_ = plant().forces().allocateZ(state, SimTK::Vector(3, 0.0));
  if (tracking_.mode == ForceTracking::Adaptive)
    z_stiffness_ = plant().forces().allocateZ(state, SimTK::Vector(1, tracking_.environment_stiffness_N_per_m));
}

SimTK::Vec3 CartesianImpedance::sensedForce(const SimTK::State& plant_state) const {
  if (z_lag_.isValid()) {
    const SimTK::Vector& z = plant().forces().getZ(plant_state);
    return SimTK::Vec3(z[z_lag_], z[z_lag_ + 1], z[z_lag_ + 2]);
  }
  return sensor_ ? sensor_(plant_state) : SimTK::Vec3(0);
}

double CartesianImpedance::stiffnessEstimate(const SimTK::State& plant_state) const {
  if (z_stiffness_.isValid()) return plant().forces().getZ(plant_state)[z_stiffness_];
  if (tracking_.mode == ForceTracking::KnownStiffness) return tracking_.environment_stiffness_N_per_m;
  return NAN;
}

void CartesianImpedance::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const {
  HandController::calcForce(state, bodyForces, particleForces, mobilityForces);
  if (!z_lag_.isValid() && !z_stiffness_.isValid()) return;
  const Scratch& sc = runData<Scratch>(state, scratch_index_);  // this evaluation's reading (computeCommand)
  SimTK::Vector& zdot = plant().forces().updZDot(state);
  if (z_lag_.isValid()) {
    const SimTK::Vec3 F_s = sensedForce(state);
    for (int c = 0; c < 3; ++c) zdot[z_lag_ + c] = (sc.F_raw_W[c] - F_s[c]) / gains_.sensor_lag_s;  // Ḟ_s = (F - F_s) / T
  }
  if (z_stiffness_.isValid()) {
    // dK̂e/dt = γ δ (f - K̂e δ) / (δ² + δ0²) for δ > 0, held above the floor
    const double K_hat = stiffnessEstimate(state), d = sc.delta_m, d0 = tracking_.adaptation_deadband_m;
    const double f = ft_sign_ * sc.Fk[ft_axis_];
    double rate = d > 0 ? tracking_.adaptation_rate_per_s * d * (f - K_hat * d) / (d * d + d0 * d0) : 0.0;
    if (K_hat <= K_floor_ && rate < 0) rate = 0;
    zdot[z_stiffness_] = rate;
  }
}

// w (task wrench per axis), F (measured force per axis, from the plant) and the reference
// acceleration p̈_r; kinematics on the model state s.
void CartesianImpedance::taskWrench(const SimTK::State& s, const SimTK::State& plant_state, ControlSample& out,
                                    Scratch& sc, Eigen::Vector3d& a_r) const {
  const HandModel& m = controllerModel().dynamicsModel();
  SimTK::Vec3 v_r, acc_r;
  reference_->evaluate(s.getTime(), out.p_des_W[0], v_r, acc_r);
  const SimTK::MobilizedBody& body = m.matter().getMobilizedBody(mobod_);
  out.p_W[0] = body.findStationLocationInGround(s, p_B_);
  if (ft_axis_ >= 0) {
    // the force axis' reference: P_i p_r = x_e + s |F_d,i| / K̂e, P_i ṗ_r = P_i p̈_r = 0
    const SimTK::Vec3 a_W(P_(ft_axis_, 0), P_(ft_axis_, 1), P_(ft_axis_, 2));
    const double K_hat = std::max(stiffnessEstimate(plant_state), K_floor_);
    const double x_r = tracking_.environment_position_m + Fd_[ft_axis_] / K_hat;
    out.p_des_W[0] += (x_r - SimTK::dot(a_W, out.p_des_W[0])) * a_W;
    v_r -= SimTK::dot(a_W, v_r) * a_W;
    acc_r -= SimTK::dot(a_W, acc_r) * a_W;
    sc.delta_m = ft_sign_ * (SimTK::dot(a_W, out.p_W[0]) - tracking_.environment_position_m);
  }
  const Eigen::Vector3d v = eig(body.findStationVelocityInGround(s, p_B_));
  const Eigen::Vector3d e = eig(out.p_des_W[0] - out.p_W[0]), ed = eig(v_r) - v;
  a_r = eig(acc_r);
  sc.F_raw_W = sensor_ ? sensor_(plant_state) : SimTK::Vec3(0);
  const Eigen::Vector3d F_W = eig(z_lag_.isValid() ? sensedForce(plant_state) : sc.F_raw_W);
  sc.Fk.noalias() = P_ * F_W;
  for (int i = 0; i < P_.rows(); ++i) {
    const bool position_axis = K_[i] > 0;
    const double ei = position_axis ? P_.row(i).dot(e) : 0.0;
    const double edi = position_axis ? P_.row(i).dot(ed) : -P_.row(i).dot(v);
    sc.w[i] = K_[i] * ei + B_[i] * edi + Fd_[i] + kf_[i] * (Fd_[i] - sc.Fk[i]);
  }
}

void CartesianImpedance::computeCommand(const SimTK::State& plant_state, ControlSample& out) const {
  const ControllerModel& cm = controllerModel();
  const SimTK::State& s = modelState(plant_state);
  const HandModel& m = cm.dynamicsModel();
  Scratch& sc = runData<Scratch>(plant_state, scratch_index_);
  const int na = numActuated(), k = static_cast<int>(P_.rows());
  readActuated(s, out);
  if (out.p_des_W.size() != 1) {
    out.p_des_W.assign(1, SimTK::Vec3(0));
    out.p_W.assign(1, SimTK::Vec3(0));
  }
  // The sensor reads the plant (the real contact), the model the controller's belief.
  Eigen::Vector3d a_r;
  taskWrench(s, plant_state, out, sc, a_r);
  // J_a, J̇u, M_a, b_a, Λ, J̄, N (control/operational_space.h)
  OperationalSpace& os = sc.os;
  computeOperationalSpace(m, cm.actuation(), s, mobod_, p_B_, P_, out.qdot, os);
  // a_ff,i = P_i p̈_r on position axes (0 on force axes) - P_i J̇u
  const Eigen::Vector3d& Jdotu = os.Jdotu;
  for (int i = 0; i < k; ++i) sc.acc[i] = (K_[i] > 0 ? P_.row(i).dot(a_r) : 0.0) - P_.row(i).dot(Jdotu);
  if (!shaped_) {
    // F_cmd = w + Λ a_ff + J̄ᵀ b_a (J_aᵀ J̄ᵀ b_a + N b_a = b_a: the full bias is compensated)
    sc.Fcmd = sc.w;
  } else {
    // a* = a_ff + (w - F) / m;  F_cmd = Λ a* + J̄ᵀ b_a + F
    for (int i = 0; i < k; ++i) sc.acc[i] += (sc.w[i] - sc.Fk[i]) / M_[i];
    sc.Fcmd = sc.Fk;
  }
  sc.Fcmd.noalias() += os.Lambda * sc.acc;
  sc.Fcmd.noalias() += os.Jbar.transpose() * os.b;
  // τ = J_aᵀ F_cmd + N (b_a - c q̇)
  operationalTorque(os, sc.Fcmd, gains_.null_damping_Nms, sc.tau);
  ensureSize(out.tau_cmd, na);
  for (int a = 0; a < na; ++a) out.tau_cmd[a] = sc.tau[a];
}

CartesianImpedance& addCartesianImpedance(HandModel& plant, const StationTask& task,
                                          std::shared_ptr<const CartesianReference> reference,
                                          const ImpedanceGains& gains, TipForceSensor sensor,
                                          const ControllerOptions& options, const ForceTrackingOptions& tracking) {
  return addController(plant, new CartesianImpedance(plant, task, std::move(reference), gains, std::move(sensor),
                                                     options, tracking));
}

double seriesSpringForce(double Kd_N_per_m, double Ke_N_per_m, double xd_minus_xe_m) {
  if (xd_minus_xe_m <= 0) return 0;
  return Kd_N_per_m * Ke_N_per_m * xd_minus_xe_m / (Kd_N_per_m + Ke_N_per_m);
}

double forceTrackingReference(double x_e_m, double Fd_N, double Ke_N_per_m) {
  if (!(Ke_N_per_m > 0)) throw std::invalid_argument("forceTrackingReference: K_e must be > 0");
  return x_e_m + Fd_N / Ke_N_per_m;
}

void dampedOscillatorResponse(double m, double b, double k, double e0, double v0, double t, double& e, double& edot) {
  if (k == 0) {  // m ë + b ė = 0: ė = v0 e^(-b t / m)
    const double r = b / m, x = std::exp(-r * t);
    e = e0 + v0 * (1 - x) / r;
    edot = v0 * x;
    return;
  }
  const double a = b / (2 * m), w0sq = k / m, disc = a * a - w0sq;
  if (std::abs(disc) <= 1e-12 * w0sq) {  // critical: e = (e0 + (v0 + a e0) t) e^(-a t)
    const double c = v0 + a * e0, x = std::exp(-a * t);
    e = (e0 + c * t) * x;
    edot = (c - a * (e0 + c * t)) * x;
  } else if (disc < 0) {  // under-damped
    const double wd = std::sqrt(-disc), c = (v0 + a * e0) / wd, x = std::exp(-a * t);
    const double cs = std::cos(wd * t), sn = std::sin(wd * t);
    e = x * (e0 * cs + c * sn);
    edot = x * (-a * (e0 * cs + c * sn) + wd * (-e0 * sn + c * cs));
  } else {  // over-damped: roots r1, r2 < 0
    const double sq = std::sqrt(disc), r1 = -a + sq, r2 = -a - sq;
    const double c1 = (v0 - r2 * e0) / (r1 - r2), c2 = e0 - c1;
    e = c1 * std::exp(r1 * t) + c2 * std::exp(r2 * t);
    edot = c1 * r1 * std::exp(r1 * t) + c2 * r2 * std::exp(r2 * t);
  }
}

}  // namespace handsim
