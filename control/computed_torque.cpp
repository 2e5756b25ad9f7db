#include "control/computed_torque.h"

#include <stdexcept>

namespace handsim {

InverseDynamicsWorkspace::InverseDynamicsWorkspace(const HandModel& model, const ActuationMap& map)
    : model_(&model), map_(&map) {
  udot_.resize(map_->nu());
  zero_f_.resize(map_->nu());
  zero_f_ = 0;
  residual_.resize(map_->nu());
  M_.resize(map_->nu(), map_->nu());
}

void InverseDynamicsWorkspace::computedTorque(const SimTK::State& state, const SimTK::Vector& v_a,
                                              SimTK::Vector& tau_a) {
  // u̇ = S v_a;  f = M u̇ + C + G;  tau_a = Sᵀ f
  map_->expand(v_a, udot_);
  model_->matter().calcResidualForceIgnoringConstraints(state, zero_f_, model_->gravity().getBodyForces(state), udot_,
                                                       residual_);
  map_->reduce(residual_, tau_a);
}

void InverseDynamicsWorkspace::biasTorque(const SimTK::State& state, SimTK::Vector& b_a) {
  // b_a = Sᵀ (C + G)  (u̇ = 0)
  udot_ = 0;
  model_->matter().calcResidualForceIgnoringConstraints(state, zero_f_, model_->gravity().getBodyForces(state), udot_,
                                                       residual_);
  map_->reduce(residual_, b_a);
}

void InverseDynamicsWorkspace::reducedMassMatrix(const SimTK::State& state, SimTK::Matrix& M_a) {
  // M_a = Sᵀ M S
  model_->matter().calcM(state, M_);
  const int na = map_->na(), nu = map_->nu();
  if (M_a.nrow() != na || M_a.ncol() != na) M_a.resize(na, na);
  M_a = 0;
  for (int i = 0; i < nu; ++i) {
    const int ai = map_->act_of_u[i];
    if (ai < 0) continue;
    for (int j = 0; j < nu; ++j) {
      const int aj = map_->act_of_u[j];
      if (aj >= 0) M_a(ai, aj) += map_->mult_of_u[i] * M_(i, j) * map_->mult_of_u[j];
    }
  }
}

JointComputedTorque::JointComputedTorque(const HandModel& plant, std::shared_ptr<const JointReference> reference,
                                         const JointGains& gains, const ControllerOptions& options)
    : HandController(plant, options), reference_(std::move(reference)), gains_(gains) {
  if (!reference_) throw std::invalid_argument("JointComputedTorque: no reference");
  if (reference_->size() != numActuated())
    throw std::invalid_argument("JointComputedTorque: reference has " + std::to_string(reference_->size()) +
                                " DOFs, the model has " + std::to_string(numActuated()) + " actuated DOFs");
  validateGains(gains_.kp_per_s2, gains_.kd_per_s, actuatedNames(), "JointComputedTorque");
}

void JointComputedTorque::realizeTopology(SimTK::State& state) const {
  HandController::realizeTopology(state);
  Scratch initial{InverseDynamicsWorkspace(controllerModel().dynamicsModel(), controllerModel().actuation()),
                  SimTK::Vector(numActuated())};
  scratch_index_ = allocateRunData(state, initial);
}

void JointComputedTorque::evaluateReference(const SimTK::State&, double t_s, SimTK::Vector& q, SimTK::Vector& qdot,
                                            SimTK::Vector& qddot) const {
  reference_->evaluate(t_s, q, qdot, qddot);
}

void JointComputedTorque::computeCommand(const SimTK::State& plant_state, ControlSample& out) const {
  const SimTK::State& s = modelState(plant_state);
  Scratch& sc = runData<Scratch>(plant_state, scratch_index_);
  const int na = numActuated();
  readActuated(s, out);
  evaluateReference(plant_state, s.getTime(), out.q_des, out.qdot_des, out.qddot_des);
  // v = q̈d + Kd (q̇d - q̇) + Kp (qd - q)   (eq. 15)
  const double *qd = vecData(out.q_des), *qdd = vecData(out.qdot_des), *qddd = vecData(out.qddot_des);
  const double *q = vecData(out.q), *qdot = vecData(out.qdot);
  double* v = vecData(sc.v);
  for (int a = 0; a < na; ++a)
    v[a] = qddd[a] + gains_.kd_per_s[a] * (qdd[a] - qdot[a]) + gains_.kp_per_s2[a] * (qd[a] - q[a]);
  ensureSize(out.tau_cmd, na);
  // tau = M v + C q̇ + G   (eqs. 14, 16)
  sc.ws.computedTorque(s, sc.v, out.tau_cmd);
}

JointComputedTorque& addJointComputedTorque(HandModel& plant, std::shared_ptr<const JointReference> reference,
                                            const JointGains& gains, const ControllerOptions& options) {
  return addController(plant, new JointComputedTorque(plant, std::move(reference), gains, options));
}

}  // namespace handsim
