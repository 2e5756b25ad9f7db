#include "control/task_space_control.h"

#include <cmath>
#include <stdexcept>

namespace handsim {

namespace {

Eigen::MatrixXd axesMatrix(const StationTask& t) {
  const int k = static_cast<int>(t.axes_W.size());
  if (k < 1 || k > 3)
    throw std::invalid_argument("task on '" + t.link + "': expected 1 to 3 task axes, got " + std::to_string(k));
  Eigen::MatrixXd P(k, 3);
  for (int i = 0; i < k; ++i)
    for (int c = 0; c < 3; ++c) P(i, c) = t.axes_W[i][c];
  if (!(P * P.transpose()).isApprox(Eigen::MatrixXd::Identity(k, k), 1e-9))
    throw std::invalid_argument("task on '" + t.link + "': task axes must be orthonormal");
  return P;
}

void requireGain(double v, const std::string& what, const std::string& name) {
  if (!std::isfinite(v) || v < 0)
    throw std::invalid_argument(what + ": " + name + " must be finite and >= 0, got " + std::to_string(v));
}

// One gain per task axis from `given` (1 entry: all k axes; k entries: one
// per axis), each finite and >= 0.
std::vector<double> perAxisGains(const std::vector<double>& given, int k, const std::string& what,
                                 const std::string& name) {
  if (given.size() != 1 && given.size() != static_cast<size_t>(k))
    throw std::invalid_argument(what + ": " + name + " has " + std::to_string(given.size()) +
                                " entries, expected 1 (all task axes) or " + std::to_string(k) +
                                " (one per task axis)");
  std::vector<double> out = given.size() == 1 ? std::vector<double>(k, given.front()) : given;
  for (int i = 0; i < k; ++i)
    requireGain(out[i], what, given.size() == 1 ? name : name + " of task axis " + std::to_string(i));
  return out;
}

bool allEqual(const std::vector<double>& v) {
  for (double x : v)
    if (x != v.front()) return false;
  return true;
}

// Station location and velocity in World.
void stationKinematics(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s,
                       SimTK::MobilizedBodyIndex mb, const SimTK::Vec3& p_B, SimTK::Vec3& p_W, SimTK::Vec3& v_W) {
  const SimTK::MobilizedBody& body = matter.getMobilizedBody(mb);
  p_W = body.findStationLocationInGround(s, p_B);
  v_W = body.findStationVelocityInGround(s, p_B);
}

}  // namespace

StationTask fingertipTask(const HandModel& model, const std::string& tip_link, const SimTK::Vec3& p_L) {
  ControllerModel cm(model, ModelMismatch{});
  const HandModel& copy = cm.copy();
  const LinkInfo& li = copy.link(tip_link);
  const ActuationMap& map = cm.actuation();
  SimTK::State s = cm.makeState();
  // Jacobian columns at three configurations: their span is the task space.
  Eigen::MatrixXd cols(3, 3 * map.na());
  std::vector<bool> moves(map.na(), false);
  const double qs[3][2] = {{0.0, 0.0}, {0.3, 0.6}, {0.7, -0.4}};
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(3, 3), Ja;
  SimTK::Matrix J;
  for (int c = 0; c < 3; ++c) {
    for (int u = 0; u < s.getNU(); ++u) s.updQ()[u] = qs[c][u % 2];
    copy.system().realize(s, SimTK::Stage::Position);
    copy.matter().calcStationJacobian(s, li.mobod, li.X_BL * p_L, J);
    reducedTaskJacobian(J, map, P, Ja);
    cols.middleCols(c * map.na(), map.na()) = Ja;
    for (int a = 0; a < map.na(); ++a) moves[a] = moves[a] || Ja.col(a).norm() > 0;
  }
  int n = 0;
  for (bool m : moves) n += m ? 1 : 0;
  if (n == 0) throw std::invalid_argument("fingertipTask: no actuated DOF moves link '" + tip_link + "'");
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(cols, Eigen::ComputeFullU);
  const Eigen::Vector3d sv = svd.singularValues();
  int r = 0;
  for (int i = 0; i < 3; ++i) r += sv[i] > 1e-9 * sv[0] ? 1 : 0;
  StationTask t;
  t.link = tip_link;
  t.p_L = p_L;
  if (r == 3 && n >= 3) {
    t.axes_W = {SimTK::UnitVec3(1, 0, 0), SimTK::UnitVec3(0, 1, 0), SimTK::UnitVec3(0, 0, 1)};
  } else if (r == 2) {
    const Eigen::Vector3d normal = svd.matrixU().col(2);
    for (int i = 0; i < 3; ++i)
      if (std::abs(std::abs(normal[i]) - 1) < 1e-9) {  // plane normal along World axis i: use the other two
        for (int c = 0; c < 3; ++c)
          if (c != i) t.axes_W.push_back(SimTK::UnitVec3(SimTK::CoordinateAxis(c)));
      }
    if (t.axes_W.empty())
      for (int c = 0; c < 2; ++c)
        t.axes_W.push_back(SimTK::UnitVec3(svd.matrixU()(0, c), svd.matrixU()(1, c), svd.matrixU()(2, c)));
  } else if (r == 1) {
    t.axes_W.push_back(SimTK::UnitVec3(svd.matrixU()(0, 0), svd.matrixU()(1, 0), svd.matrixU()(2, 0)));
  } else {
    throw std::invalid_argument("fingertipTask: link '" + tip_link + "' moves in 3-D with only " + std::to_string(n) +
                                " actuated DOFs: give the task axes explicitly");
  }
  return t;
}

TaskSpaceComputedTorque::TaskSpaceComputedTorque(const HandModel& plant, const StationTask& task,
                                                 std::shared_ptr<const CartesianReference> reference,
                                                 const TaskSpaceGains& gains, const ControllerOptions& options)
    : HandController(plant, options), task_(task), reference_(std::move(reference)), gains_(gains) {
  const std::string what = "TaskSpaceComputedTorque on '" + task.link + "'";
  if (!reference_) throw std::invalid_argument(what + ": no reference");
  P_ = axesMatrix(task_);
  const int k = static_cast<int>(P_.rows());
  kp_ = perAxisGains(gains.kp_per_s2, k, what, "Kp");
  kd_ = perAxisGains(gains.kd_per_s, k, what, "Kd");
  uniform_ = allEqual(kp_) && allEqual(kd_);
  requireGain(gains.null_damping_Nms, what, "null-space damping");
  const LinkInfo& li = controllerModel().copy().link(task.link);
  mobod_ = li.mobod;
  p_B_ = li.X_BL * task.p_L;
}

void TaskSpaceComputedTorque::realizeTopology(SimTK::State& state) const {
  HandController::realizeTopology(state);
  const int na = numActuated(), k = static_cast<int>(P_.rows());
  Scratch sc(InverseDynamicsWorkspace(controllerModel().dynamicsModel(), controllerModel().actuation()), na, k);
  scratch_index_ = allocateRunData(state, sc);
}

void TaskSpaceComputedTorque::computeCommand(const SimTK::State& plant_state, ControlSample& out) const {
  const ControllerModel& cm = controllerModel();
  const SimTK::State& s = modelState(plant_state);
  const HandModel& m = cm.dynamicsModel();
  Scratch& sc = runData<Scratch>(plant_state, scratch_index_);
  const int na = numActuated();
  readActuated(s, out);
  if (out.p_des_W.size() != 1) {
    out.p_des_W.assign(1, SimTK::Vec3(0));
    out.p_W.assign(1, SimTK::Vec3(0));
  }
  SimTK::Vec3 v_des, a_des, v_W;
  reference_->evaluate(s.getTime(), out.p_des_W[0], v_des, a_des);
  stationKinematics(m.matter(), s, mobod_, p_B_, out.p_W[0], v_W);
  // J_a, J̇u, M_a, b_a, Λ, J̄, N (control/operational_space.h)
  OperationalSpace& os = sc.os;
  computeOperationalSpace(m, cm.actuation(), s, mobod_, p_B_, P_, out.qdot, os);
  const Eigen::Vector3d& Jdotu_e = os.Jdotu;
  if (uniform_) {
    // x* = P (ẍd + Kd (ṗd - ṗ) + Kp (pd - p) - J̇u), scalar Kp, Kd (World expression)
    const SimTK::Vec3 acc_star = a_des + kd_[0] * (v_des - v_W) + kp_[0] * (out.p_des_W[0] - out.p_W[0]);
    const Eigen::Vector3d acc_star_e(acc_star[0], acc_star[1], acc_star[2]);
    sc.xstar.noalias() = P_ * (acc_star_e - Jdotu_e);
  } else {
    // x*_i = P_i (ẍd - J̇u) + kd_i ė_i + kp_i e_i,  e_i = P_i (pd - p), ė_i = P_i (ṗd - ṗ)
    const SimTK::Vec3 e_W = out.p_des_W[0] - out.p_W[0], ed_W = v_des - v_W;
    const Eigen::Vector3d a_e(a_des[0], a_des[1], a_des[2]), e(e_W[0], e_W[1], e_W[2]), ed(ed_W[0], ed_W[1], ed_W[2]);
    for (int i = 0; i < P_.rows(); ++i)
      sc.xstar[i] = P_.row(i).dot(a_e - Jdotu_e) + kd_[i] * P_.row(i).dot(ed) + kp_[i] * P_.row(i).dot(e);
  }
  // F = Λ (x* - P J̇u) + J̄ᵀ b_a  (= Λ x* + μ + p); τ = Jᵀ F + N (b_a - c q̇)
  sc.F.noalias() = os.Lambda * sc.xstar;
  sc.F.noalias() += os.Jbar.transpose() * os.b;
  operationalTorque(os, sc.F, gains_.null_damping_Nms, sc.tau);
  ensureSize(out.tau_cmd, na);
  for (int a = 0; a < na; ++a) out.tau_cmd[a] = sc.tau[a];
}

JacobianTransposePd::JacobianTransposePd(const HandModel& plant, const StationTask& task,
                                         std::shared_ptr<const CartesianReference> reference,
                                         const JacobianTransposeGains& gains, const ControllerOptions& options)
    : HandController(plant, options), task_(task), reference_(std::move(reference)), gains_(gains) {
  const std::string what = "JacobianTransposePd on '" + task.link + "'";
  if (!reference_) throw std::invalid_argument(what + ": no reference");
  P_ = axesMatrix(task_);
  const int k = static_cast<int>(P_.rows());
  K_ = perAxisGains(gains.stiffness_N_per_m, k, what, "stiffness (N/m)");
  B_ = perAxisGains(gains.damping_Ns_per_m, k, what, "damping (N s/m)");
  uniform_ = allEqual(K_) && allEqual(B_);
  requireGain(gains.joint_damping_Nms, what, "joint damping");
  const LinkInfo& li = controllerModel().copy().link(task.link);
  mobod_ = li.mobod;
  p_B_ = li.X_BL * task.p_L;
}

void JacobianTransposePd::realizeTopology(SimTK::State& state) const {
  HandController::realizeTopology(state);
  scratch_index_ = allocateRunData(state, Scratch{});
}

void JacobianTransposePd::computeCommand(const SimTK::State& plant_state, ControlSample& out) const {
  const ControllerModel& cm = controllerModel();
  const SimTK::State& s = modelState(plant_state);
  const HandModel& m = cm.dynamicsModel();
  Scratch& sc = runData<Scratch>(plant_state, scratch_index_);
  const int na = numActuated();
  readActuated(s, out);
  if (out.p_des_W.size() != 1) {
    out.p_des_W.assign(1, SimTK::Vec3(0));
    out.p_W.assign(1, SimTK::Vec3(0));
  }
  SimTK::Vec3 v_des, a_des, v_W;
  reference_->evaluate(s.getTime(), out.p_des_W[0], v_des, a_des);
  stationKinematics(m.matter(), s, mobod_, p_B_, out.p_W[0], v_W);
  m.matter().calcStationJacobian(s, mobod_, p_B_, sc.J);
  Eigen::MatrixXd Ja;
  reducedTaskJacobian(sc.J, cm.actuation(), P_, Ja);
  Eigen::VectorXd F;
  if (uniform_) {
    // F = P (K_x (pd - p) + B_x (ṗd - ṗ)), scalar K_x, B_x (World expression)
    const SimTK::Vec3 F_W = K_[0] * (out.p_des_W[0] - out.p_W[0]) + B_[0] * (v_des - v_W);
    F = P_ * Eigen::Vector3d(F_W[0], F_W[1], F_W[2]);
  } else {
    // F_i = K_i e_i + B_i ė_i,  e_i = P_i (pd - p), ė_i = P_i (ṗd - ṗ)
    const SimTK::Vec3 e_W = out.p_des_W[0] - out.p_W[0], ed_W = v_des - v_W;
    const Eigen::Vector3d e(e_W[0], e_W[1], e_W[2]), ed(ed_W[0], ed_W[1], ed_W[2]);
    F.resize(P_.rows());
    for (int i = 0; i < P_.rows(); ++i) F[i] = K_[i] * P_.row(i).dot(e) + B_[i] * P_.row(i).dot(ed);
  }
  // τ = J_aᵀ F - c q̇_a
  const Eigen::VectorXd tau = Ja.transpose() * F;
  ensureSize(out.tau_cmd, na);
  for (int a = 0; a < na; ++a) out.tau_cmd[a] = tau[a] - gains_.joint_damping_Nms * out.qdot[a];
}

TaskSpaceComputedTorque& addTaskSpaceComputedTorque(HandModel& plant, const StationTask& task,
                                                    std::shared_ptr<const CartesianReference> reference,
                                                    const TaskSpaceGains& gains, const ControllerOptions& options) {
  return addController(plant, new TaskSpaceComputedTorque(plant, task, std::move(reference), gains, options));
}

JacobianTransposePd& addJacobianTransposePd(HandModel& plant, const StationTask& task,
                                            std::shared_ptr<const CartesianReference> reference,
                                            const JacobianTransposeGains& gains, const ControllerOptions& options) {
  return addController(plant, new JacobianTransposePd(plant, task, std::move(reference), gains, options));
}

}  // namespace handsim
