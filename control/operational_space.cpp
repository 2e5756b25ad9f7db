#include "control/operational_space.h"

namespace handsim {

OperationalSpace::OperationalSpace(const InverseDynamicsWorkspace& workspace, int na, int k) : ws(workspace) {
  b_a.resize(na);
  Ja.resize(k, na);
  Ma.resize(na, na);
  MinvJt.resize(na, k);
  Lambda.resize(k, k);
  Jbar.resize(na, k);
  Nt.resize(na, na);
  b.resize(na);
  qdot.resize(na);
}

void reducedTaskJacobian(const SimTK::Matrix& J, const ActuationMap& map, const Eigen::MatrixXd& P, Eigen::MatrixXd& Ja) {
  // J S: column a sums the u columns that actuated DOF a drives, times their multipliers
  Eigen::Matrix<double, 3, Eigen::Dynamic> JS = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, map.na());
  for (int u = 0; u < map.nu(); ++u) {
    const int a = map.act_of_u[u];
    if (a < 0) continue;
    for (int r = 0; r < 3; ++r) JS(r, a) += J(r, u) * map.mult_of_u[u];
  }
  Ja.noalias() = P * JS;
}

void computeOperationalSpace(const HandModel& model, const ActuationMap& map, const SimTK::State& s,
                             SimTK::MobilizedBodyIndex body, const SimTK::Vec3& p_B, const Eigen::MatrixXd& P,
                             const SimTK::Vector& qdot_a, OperationalSpace& os) {
  // J (3 x nu), J̇u, M_a = Sᵀ M S, b_a = Sᵀ (C + G)
  model.matter().calcStationJacobian(s, body, p_B, os.J);
  const SimTK::Vec3 Jdotu = model.matter().calcBiasForStationJacobian(s, body, p_B);
  os.Jdotu = Eigen::Vector3d(Jdotu[0], Jdotu[1], Jdotu[2]);
  reducedTaskJacobian(os.J, map, P, os.Ja);
  os.ws.reducedMassMatrix(s, os.M_a);
  os.ws.biasTorque(s, os.b_a);
  const int na = map.na();
  for (int i = 0; i < na; ++i) {
    os.b[i] = os.b_a[i];
    os.qdot[i] = qdot_a[i];
    for (int j = 0; j < na; ++j) os.Ma(i, j) = os.M_a(i, j);
  }
  // Λ = (J M⁻¹ Jᵀ)⁻¹, J̄ = M⁻¹ Jᵀ Λ, N = I - Jᵀ J̄ᵀ
  const Eigen::LLT<Eigen::MatrixXd> Mllt(os.Ma);
  os.MinvJt = Mllt.solve(os.Ja.transpose());
  os.Lambda = (os.Ja * os.MinvJt).inverse();
  os.Jbar.noalias() = os.MinvJt * os.Lambda;
  os.Nt.setIdentity(na, na);
  os.Nt.noalias() -= os.Ja.transpose() * os.Jbar.transpose();
}

void operationalTorque(const OperationalSpace& os, const Eigen::VectorXd& F, double null_damping_Nms, Eigen::VectorXd& tau) {
  // τ = Jᵀ F + N (b_a - c q̇)
  tau.noalias() = os.Ja.transpose() * F;
  tau.noalias() += os.Nt * (os.b - null_damping_Nms * os.qdot);
}

}  // namespace handsim
