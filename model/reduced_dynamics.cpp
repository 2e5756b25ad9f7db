#include "model/reduced_dynamics.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <string>

namespace handsim {

std::vector<bool> enabledCouplers(const HandModel& model, const SimTK::State& state) {
  std::vector<bool> on(model.numCouplings());
  for (int k = 0; k < model.numCouplings(); ++k) on[k] = !model.coupler(model.couplerJoint(k)).isDisabled(state);
  return on;
}

Eigen::MatrixXd reducedVelocityMap(const HandModel& model, const std::vector<bool>& enabled) {
  if (static_cast<int>(enabled.size()) != model.numCouplings())
    throw ModelError(model.description().source + ": " + std::to_string(enabled.size()) +
                     " coupler flags for " + std::to_string(model.numCouplings()) + " couplers");
  const int nu = model.matter().getNumMobilities();
  // follower u index -> (leader u index, multiplier) for the enabled couplers
  std::vector<int> leader_of(nu, -1);
  std::vector<double> multiplier(nu, 0.0);
  for (int k = 0; k < model.numCouplings(); ++k) {
    if (!enabled[k]) continue;
    const JointInfo& f = model.joints()[model.couplerJoint(k)];
    leader_of[f.q_index] = model.joints()[f.leader].q_index;
    multiplier[f.q_index] = f.multiplier;
  }
  // one column per independent mobility, in mobility order
  std::vector<int> column(nu, -1);
  int na = 0;
  for (int i = 0; i < nu; ++i)
    if (leader_of[i] < 0) column[i] = na++;
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(nu, na);
  for (int i = 0; i < nu; ++i) {
    if (leader_of[i] < 0) S(i, column[i]) = 1.0;
    else S(i, column[leader_of[i]]) = multiplier[i];
  }
  return S;
}

void reducedUDot(const HandModel& model, const SimTK::State& s_free, const Eigen::MatrixXd& S, SimTK::Vector& udot) {
  const SimTK::SimbodyMatterSubsystem& matter = model.matter();
  const int nu = matter.getNumMobilities();
  // M S (one O(n) operator pass per column) and M u̇_free = f - C
  const int na = static_cast<int>(S.cols());
  Eigen::MatrixXd MS(nu, na);
  SimTK::Vector col(nu), Mcol(nu);
  for (int a = 0; a < na; ++a) {
    for (int i = 0; i < nu; ++i) col[i] = S(i, a);
    matter.multiplyByM(s_free, col, Mcol);
    for (int i = 0; i < nu; ++i) MS(i, a) = Mcol[i];
  }
  matter.multiplyByM(s_free, s_free.getUDot(), Mcol);
  Eigen::VectorXd f_minus_C(nu);
  for (int i = 0; i < nu; ++i) f_minus_C[i] = Mcol[i];
  // u̇ = S (Sᵀ M S)⁻¹ Sᵀ M u̇_free
  const Eigen::LLT<Eigen::MatrixXd> llt(S.transpose() * MS);
  if (llt.info() != Eigen::Success)
    throw ModelError(model.description().source + ": reduced mass matrix Sᵀ M S is not positive definite");
  const Eigen::VectorXd ua_dot = llt.solve(S.transpose() * f_minus_C);
  const Eigen::VectorXd ud = S * ua_dot;
  udot.resize(nu);
  for (int i = 0; i < nu; ++i) udot[i] = ud[i];
}

CouplingRows couplingRows(const HandModel& model, const SimTK::State& state) {
  const SimTK::SimbodyMatterSubsystem& matter = model.matter();
  CouplingRows rows;
  // the subtree (Ground child) of every mobility
  rows.subtree_of_u.assign(matter.getNumMobilities(), -1);
  for (SimTK::MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
    const SimTK::MobilizedBody& mb = matter.getMobilizedBody(b);
    // the highest ancestor that moves: above it everything is welded to Ground
    const SimTK::MobilizedBody* top = &mb;
    for (const SimTK::MobilizedBody* a = &mb; !a->isGround(); a = &a->getParentMobilizedBody())
      if (a->getNumU(state) > 0) top = a;
    for (int i = 0; i < mb.getNumU(state); ++i) rows.subtree_of_u[mb.getFirstUIndex(state) + i] = top->getMobilizedBodyIndex();
  }
  const std::vector<bool> enabled = enabledCouplers(model, state);
  for (int k = 0; k < model.numCouplings(); ++k) {
    if (!enabled[k]) continue;
    const JointInfo& f = model.joints()[model.couplerJoint(k)];
    rows.follower_u.push_back(f.q_index);
    rows.leader_u.push_back(model.joints()[f.leader].q_index);
    rows.multiplier.push_back(f.multiplier);
  }
  // greedy: a coupling joins the first pass whose subtrees it does not touch
  std::vector<std::vector<int>> pass_subtrees;
  for (int k = 0; k < static_cast<int>(rows.follower_u.size()); ++k) {
    const int a = rows.subtree_of_u[rows.follower_u[k]], b = rows.subtree_of_u[rows.leader_u[k]];
    size_t p = 0;
    for (; p < rows.passes.size(); ++p) {
      const std::vector<int>& used = pass_subtrees[p];
      if (std::find(used.begin(), used.end(), a) == used.end() && std::find(used.begin(), used.end(), b) == used.end()) break;
    }
    if (p == rows.passes.size()) {
      rows.passes.emplace_back();
      pass_subtrees.emplace_back();
    }
    rows.passes[p].push_back(k);
    pass_subtrees[p].push_back(a);
    pass_subtrees[p].push_back(b);
  }
  return rows;
}

void coupledUDot(const HandModel& model, const SimTK::State& s_free, const CouplingRows& rows, SimTK::Vector& udot) {
  const SimTK::SimbodyMatterSubsystem& matter = model.matter();
  const int nu = matter.getNumMobilities();
  const int nc = static_cast<int>(rows.follower_u.size());
  udot = s_free.getUDot();
  if (nc == 0) return;
  // columns of M⁻¹ Gᵀ, g_k = e_f - m e_l: one pass per group of disjoint subtrees,
  // column k keeps the pass result on the subtrees of coupling k
  Eigen::MatrixXd MinvGt = Eigen::MatrixXd::Zero(nu, nc);
  SimTK::Vector g(nu, 0.0), Minv_g(nu);
  for (const std::vector<int>& pass : rows.passes) {
    for (int k : pass) {
      g[rows.follower_u[k]] += 1.0;
      g[rows.leader_u[k]] -= rows.multiplier[k];
    }
    matter.multiplyByMInv(s_free, g, Minv_g);
    for (int k : pass) {
      const int a = rows.subtree_of_u[rows.follower_u[k]], b = rows.subtree_of_u[rows.leader_u[k]];
      for (int i = 0; i < nu; ++i)
        if (rows.subtree_of_u[i] == a || rows.subtree_of_u[i] == b) MinvGt(i, k) = Minv_g[i];
      g[rows.follower_u[k]] = 0.0;
      g[rows.leader_u[k]] = 0.0;
    }
  }
  // G M⁻¹ Gᵀ and G u̇_free from the sparse rows
  Eigen::MatrixXd A(nc, nc);
  Eigen::VectorXd Gud(nc);
  for (int k = 0; k < nc; ++k) {
    const int f = rows.follower_u[k], l = rows.leader_u[k];
    const double m = rows.multiplier[k];
    for (int j = 0; j < nc; ++j) A(k, j) = MinvGt(f, j) - m * MinvGt(l, j);
    Gud[k] = udot[f] - m * udot[l];
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(A);
  if (llt.info() != Eigen::Success)
    throw ModelError(model.description().source + ": coupling matrix G M⁻¹ Gᵀ is not positive definite");
  // u̇ = u̇_free - M⁻¹ Gᵀ λ
  const Eigen::VectorXd correction = MinvGt * llt.solve(Gud);
  for (int i = 0; i < nu; ++i) udot[i] -= correction[i];
}

}  // namespace handsim
