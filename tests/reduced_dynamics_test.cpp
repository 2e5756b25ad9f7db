// Reduced-coordinate accelerations of the coupled BarrettHand against
// Simbody's multiplier solution (CoordinateCoupler), with all couplers
// enabled and with one broken away; and against the closed form on S's
// structure (followers move with their leaders: G u̇ = 0).
#include "model/reduced_dynamics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "contact_test_util.h"

namespace handsim {
namespace {

using testing::addJointTorque;
using testing::barrettHand;

// relative to max |u̇|: both are O(ε cond(M)) computations of the same solution
constexpr double kUDotRelTol = 1e-12;

struct Hand {
  HandModel model{barrettHand()};
  Hand() {
    addJointTorque(model, "f1_j2", 0.3);
    addJointTorque(model, "f3_j2", -0.2);
    addJointTorque(model, "f1_spread", 0.05);
    model.finalize();
  }
};

// A random state on the coupling manifold (followers on their leaders).
SimTK::State randomState(const HandModel& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> q(0.1, 1.2), u(-3, 3);
  SimTK::State s = model.makeState();
  SimTK::Vector qa(model.numActuated()), ua(model.numActuated());
  for (int a = 0; a < model.numActuated(); ++a) {
    qa[a] = q(rng);
    ua[a] = u(rng);
  }
  setActuatedQ(model, s, qa);
  setActuatedU(model, s, ua);
  return s;
}

// u̇ from a copy with every coupler disabled, realized: by the reduced
// coordinates (S form) or by the explicit multipliers (G form)
SimTK::Vector reduced(const HandModel& model, const SimTK::State& s, bool g_form = false) {
  SimTK::State free = s;
  for (int k = 0; k < model.numCouplings(); ++k) model.coupler(model.couplerJoint(k)).disable(free);
  model.system().realize(free, SimTK::Stage::Acceleration);
  SimTK::Vector udot;
  const std::vector<bool> on = enabledCouplers(model, s);
  if (g_form) coupledUDot(model, free, couplingRows(model, s), udot);
  else reducedUDot(model, free, reducedVelocityMap(model, on), udot);
  return udot;
}

double maxRelDiff(const SimTK::Vector& a, const SimTK::Vector& b) {
  double scale = 0, diff = 0;
  for (int i = 0; i < a.size(); ++i) {
    scale = std::max(scale, std::abs(b[i]));
    diff = std::max(diff, std::abs(a[i] - b[i]));
  }
  return diff / std::max(scale, 1.0);
}

TEST(ReducedDynamics, EqualsSimbodysCouplerSolutionOnRandomStates) {
  Hand h;
  ASSERT_GT(h.model.numCouplings(), 0);
  std::mt19937 rng(16);
  double worst = 0;
  for (int trial = 0; trial < 50; ++trial) {
    SimTK::State s = randomState(h.model, rng);
    h.model.system().realize(s, SimTK::Stage::Acceleration);
    const SimTK::Vector udot = reduced(h.model, s);
    worst = std::max(worst, maxRelDiff(udot, s.getUDot()));
    worst = std::max(worst, maxRelDiff(reduced(h.model, s, true), s.getUDot()));
    // the followers' accelerations follow their leaders': u̇_f = m u̇_l
    for (const JointInfo& j : h.model.joints()) {
      if (!j.coupled) continue;
      EXPECT_NEAR(udot[j.q_index], j.multiplier * udot[h.model.joints()[j.leader].q_index],
                  kUDotRelTol * std::max(1.0, std::abs(udot[j.q_index])));
    }
  }
  EXPECT_LT(worst, kUDotRelTol);
  std::printf("max relative |u̇ - u̇_simbody| over 50 states, S and G forms: %.2e\n", worst);
}

TEST(ReducedDynamics, EqualsSimbodyWithACouplerBrokenAway) {
  Hand h;
  std::mt19937 rng(17);
  const int k = 0;  // one clutch slips: its follower becomes independent
  const JointInfo& f = h.model.joints()[h.model.couplerJoint(k)];
  for (int trial = 0; trial < 20; ++trial) {
    SimTK::State s = randomState(h.model, rng);
    h.model.coupler(h.model.couplerJoint(k)).disable(s);
    h.model.system().realize(s, SimTK::Stage::Instance);
    // the follower off its coupling line, with its own speed
    s.updQ()[f.q_index] += 0.2;
    s.updU()[f.q_index] = -1.5;
    h.model.system().realize(s, SimTK::Stage::Acceleration);
    const std::vector<bool> on = enabledCouplers(h.model, s);
    EXPECT_FALSE(on[k]);
    EXPECT_EQ(reducedVelocityMap(h.model, on).cols(), h.model.numActuated() + 1);
    EXPECT_LT(maxRelDiff(reduced(h.model, s), s.getUDot()), kUDotRelTol);
    EXPECT_LT(maxRelDiff(reduced(h.model, s, true), s.getUDot()), kUDotRelTol);
  }
}

TEST(ReducedDynamics, VelocityMapIsTheCouplingMatrixWhenAllAreEnabled) {
  Hand h;
  const Eigen::MatrixXd S = reducedVelocityMap(h.model, std::vector<bool>(h.model.numCouplings(), true));
  const SimTK::Matrix C = h.model.couplingMatrix();
  ASSERT_EQ(S.rows(), C.nrow());
  ASSERT_EQ(S.cols(), C.ncol());
  for (int i = 0; i < C.nrow(); ++i)
    for (int j = 0; j < C.ncol(); ++j) EXPECT_EQ(S(i, j), C(i, j)) << i << "," << j;
  EXPECT_THROW(reducedVelocityMap(h.model, {true}), ModelError);
}

TEST(ReducedDynamics, CouplingsInDisjointFingersShareAnMInvPass) {
  // f1_j3, f2_j3, f3_j3 lie in three fingers; f2_spread couples f1 and f2
  Hand h;
  const SimTK::State s = h.model.makeState();
  const CouplingRows rows = couplingRows(h.model, s);
  ASSERT_EQ(rows.follower_u.size(), static_cast<size_t>(h.model.numCouplings()));
  EXPECT_EQ(rows.passes.size(), 2u);
  for (const auto& pass : rows.passes)
    for (size_t i = 0; i < pass.size(); ++i)
      for (size_t j = i + 1; j < pass.size(); ++j) {
        const int a = pass[i], b = pass[j];
        EXPECT_NE(rows.subtree_of_u[rows.follower_u[a]], rows.subtree_of_u[rows.follower_u[b]]);
        EXPECT_NE(rows.subtree_of_u[rows.leader_u[a]], rows.subtree_of_u[rows.leader_u[b]]);
      }
}

}  // namespace
}  // namespace handsim
