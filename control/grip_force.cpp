#include "control/grip_force.h"

#include <cmath>
#include <stdexcept>

namespace handsim {

GripForceRegulator::GripForceRegulator(const HandModel& model, const GripForceOptions& options)
    : model_(model), opt_(options) {
  const std::string what = "GripForceRegulator";
  if (opt_.fingers.empty()) throw std::invalid_argument(what + ": no fingers");
  if (!opt_.normal_forces) throw std::invalid_argument(what + ": no finger normal-force function");
  if (!std::isfinite(opt_.setpoint_N) || !(opt_.setpoint_N > 0))
    throw std::invalid_argument(what + ": the grip-force setpoint must be finite and > 0 N");
  if (!std::isfinite(opt_.integral_gain_Nm_per_Ns) || !(opt_.integral_gain_Nm_per_Ns > 0))
    throw std::invalid_argument(what + ": the integral gain must be finite and > 0 N m/(N s)");
  if (std::isnan(opt_.torque_limit_Nm) || !(opt_.torque_limit_Nm > 0))
    throw std::invalid_argument(what + ": the torque limit must be > 0 N m");
  for (const GripFinger& f : opt_.fingers) {
    int found = -1;
    for (size_t j = 0; j < model.joints().size(); ++j)
      if (model.joints()[j].name == f.motor) found = static_cast<int>(j);
    if (found < 0 || model.joints()[found].actuated_index < 0)
      throw std::invalid_argument(what + ": '" + f.motor + "' is not an actuated joint of the hand");
    if (f.closing_sign != 1 && f.closing_sign != -1)
      throw std::invalid_argument(what + ": the closing sign of '" + f.motor + "' must be +1 or -1");
    if (!std::isnan(f.setpoint_N) && !(std::isfinite(f.setpoint_N) && f.setpoint_N > 0))
      throw std::invalid_argument(what + ": the setpoint of '" + f.motor + "' must be finite and > 0 N");
    joint_.push_back(found);
  }
}

void GripForceRegulator::realizeTopology(SimTK::State& state) const {
  // z_a (the integral), then w_a (contact time so far: > 0 once the finger has touched)
  z_ = model_.forces().allocateZ(state, SimTK::Vector(2 * numFingers(), 0.0));
}

std::vector<double> GripForceRegulator::torques(const SimTK::State& state) const {
  const SimTK::Vector& z = model_.forces().getZ(state);
  std::vector<double> tau(numFingers());
  for (int a = 0; a < numFingers(); ++a) tau[a] = opt_.fingers[a].closing_sign * z[z_ + a];
  return tau;
}

std::vector<double> GripForceRegulator::normalForces(const SimTK::State& state) const {
  std::vector<double> F(numFingers(), 0.0);
  opt_.normal_forces(state, F);
  if (static_cast<int>(F.size()) != numFingers())
    throw std::invalid_argument("GripForceRegulator: the normal-force function returned the wrong count");
  return F;
}

void GripForceRegulator::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>&,
                                   SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const {
  const std::vector<double> F = normalForces(state);
  const SimTK::Vector& z = model_.forces().getZ(state);
  SimTK::Vector& zdot = model_.forces().updZDot(state);
  for (int a = 0; a < numFingers(); ++a) {
    const double za = z[z_ + a];
    // τ_a = s_a z_a on the motor's u
    mobilityForces[model_.joints()[joint_[a]].q_index] += opt_.fingers[a].closing_sign * za;
    // ż_a = k_i (F_set - F_a) once the finger has touched (w_a > 0 or F_a > 0), held at ±τ_max
    const bool touched = z[z_ + numFingers() + a] > 0 || F[a] > 0;
    double rate = touched ? opt_.integral_gain_Nm_per_Ns * (setpoint(a) - F[a]) : 0.0;
    if ((za >= opt_.torque_limit_Nm && rate > 0) || (za <= -opt_.torque_limit_Nm && rate < 0)) rate = 0;
    zdot[z_ + a] = rate;
    zdot[z_ + numFingers() + a] = F[a] > 0 ? 1.0 : 0.0;  // ẇ_a = [F_a > 0]
  }
}

double GripForceRegulator::setpoint(int a) const {
  const double own = opt_.fingers.at(a).setpoint_N;
  return std::isnan(own) ? opt_.setpoint_N : own;
}

GripForceRegulator& addGripForceRegulator(HandModel& model, const GripForceOptions& options) {
  auto* g = new GripForceRegulator(model, options);
  SimTK::Force::Custom(model.forces(), g);
  return *g;
}

Eigen::MatrixXd graspMatrix(const std::vector<Eigen::Vector3d>& p_W, const Eigen::Vector3d& p_ref_W) {
  const int n = static_cast<int>(p_W.size());
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(6, 3 * n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d r = p_W[i] - p_ref_W;
    G.block<3, 3>(0, 3 * i).setIdentity();
    Eigen::Matrix3d rx;  // [r]×: rx f = r × f
    rx << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    G.block<3, 3>(3, 3 * i) = rx;
  }
  return G;
}

InternalForceSplit splitContactForces(const Eigen::MatrixXd& G, const Eigen::VectorXd& f_N) {
  if (G.rows() != 6 || G.cols() != f_N.size())
    throw std::invalid_argument("splitContactForces: expected G 6 x 3n and f of 3n entries");
  InternalForceSplit out;
  out.wrench = G * f_N;
  if (f_N.size() == 0) {
    out.f_balancing_N = out.f_internal_N = Eigen::VectorXd();
    return out;
  }
  // f_b = G⁺ w: the least-norm solution of G f_b = w (G⁺ G f)
  out.f_balancing_N = G.completeOrthogonalDecomposition().solve(Eigen::VectorXd(out.wrench));
  out.f_internal_N = f_N - out.f_balancing_N;
  return out;
}

}  // namespace handsim
