#include "control/computed_torque.h"

#include <stdexcept>

namespace handsim {

InverseDynamicsWorkspace::InverseDynamicsWorkspace(const HandModel& model)
    : model_(model), na_(model.numActuated()), nu_(model.matter().getNumMobilities()) {
  const SimTK::Matrix S = model.couplingMatrix();
  act_of_u_.assign(nu_, -1);
  mult_of_u_.assign(nu_, 0.0);
  for (int u = 0; u < nu_; ++u)
    for (int a = 0; a < na_; ++a)
      if (S(u, a) != 0) {
        act_of_u_[u] = a;
        mult_of_u_[u] = S(u, a);
      }
  udot_.resize(nu_);
  zero_f_.resize(nu_);
  zero_f_ = 0;
  residual_.resize(nu_);
  M_.resize(nu_, nu_);
}

void InverseDynamicsWorkspace::expand(const SimTK::Vector& x_a, SimTK::Vector& y) const {
  // y = S x_a
  for (int u = 0; u < nu_; ++u) y[u] = act_of_u_[u] >= 0 ? mult_of_u_[u] * x_a[act_of_u_[u]] : 0.0;
}

void InverseDynamicsWorkspace::reduce(const SimTK::Vector& y, SimTK::Vector& x_a) const {
  // x_a = Sᵀ y
  x_a = 0;
  for (int u = 0; u < nu_; ++u)
    if (act_of_u_[u] >= 0) x_a[act_of_u_[u]] += mult_of_u_[u] * y[u];
}

void InverseDynamicsWorkspace::computedTorque(const SimTK::State& state, const SimTK::Vector& v_a,
                                              SimTK::Vector& tau_a) {
  // u̇ = S v_a;  f = M u̇ + C + G;  tau_a = Sᵀ f
  expand(v_a, udot_);
  model_.matter().calcResidualForceIgnoringConstraints(state, zero_f_, model_.gravity().getBodyForces(state), udot_,
                                                       residual_);
  reduce(residual_, tau_a);
}

void InverseDynamicsWorkspace::biasTorque(const SimTK::State& state, SimTK::Vector& b_a) {
  // b_a = Sᵀ (C + G)  (u̇ = 0)
  udot_ = 0;
  model_.matter().calcResidualForceIgnoringConstraints(state, zero_f_, model_.gravity().getBodyForces(state), udot_,
                                                       residual_);
  reduce(residual_, b_a);
}

void InverseDynamicsWorkspace::reducedMassMatrix(const SimTK::State& state, SimTK::Matrix& M_a) {
  // M_a = Sᵀ M S
  model_.matter().calcM(state, M_);
  if (M_a.nrow() != na_ || M_a.ncol() != na_) M_a.resize(na_, na_);
  M_a = 0;
  for (int i = 0; i < nu_; ++i) {
    if (act_of_u_[i] < 0) continue;
    for (int j = 0; j < nu_; ++j) {
      if (act_of_u_[j] < 0) continue;
      M_a(act_of_u_[i], act_of_u_[j]) += mult_of_u_[i] * M_(i, j) * mult_of_u_[j];
    }
  }
}

JointComputedTorque::JointComputedTorque(const HandModel& plant, std::shared_ptr<const JointReference> reference,
                                         const JointGains& gains, const ControllerOptions& options)
    : HandController(plant, options), reference_(std::move(reference)), gains_(gains), ws_(controllerModel().model()) {
  if (!reference_) throw std::invalid_argument("JointComputedTorque: no reference");
  if (reference_->size() != numActuated())
    throw std::invalid_argument("JointComputedTorque: reference has " + std::to_string(reference_->size()) +
                                " DOFs, the model has " + std::to_string(numActuated()) + " actuated DOFs");
  validateGains(gains_.kp_per_s2, gains_.kd_per_s, actuatedNames(), "JointComputedTorque");
  v_.resize(numActuated());
}

void JointComputedTorque::computeCommand(const SimTK::State& plant_state, ControlSample& out) const {
  const SimTK::State& s = controllerModel().sync(plant_state);
  const int na = numActuated();
  readActuated(s, out);
  reference_->evaluate(s.getTime(), out.q_des, out.qdot_des, out.qddot_des);
  // v = q̈d + Kd (q̇d - q̇) + Kp (qd - q)   (eq. 15)
  for (int a = 0; a < na; ++a)
    v_[a] = out.qddot_des[a] + gains_.kd_per_s[a] * (out.qdot_des[a] - out.qdot[a]) +
            gains_.kp_per_s2[a] * (out.q_des[a] - out.q[a]);
  ensureSize(out.tau_cmd, na);
  // tau = M v + C q̇ + G   (eqs. 14, 16)
  ws_.computedTorque(s, v_, out.tau_cmd);
}

JointComputedTorque& addJointComputedTorque(HandModel& plant, std::shared_ptr<const JointReference> reference,
                                            const JointGains& gains, const ControllerOptions& options) {
  return addController(plant, new JointComputedTorque(plant, std::move(reference), gains, options));
}

}  // namespace handsim
