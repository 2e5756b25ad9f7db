// Reference trajectories: closed forms, exact derivatives (vs central finite
// differences), via points hit at their times, bad input named.
#include "control/reference_trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace handsim;

namespace {

constexpr double kExactTol = 1e-12;      // closed form vs implementation (round-off)
constexpr double kFdStep_s = 1e-5;       // central difference step
constexpr double kFdTol = 1e-5;          // relative to the derivative scale: O(h²) truncation + eps/h round-off

SimTK::Vector vec(std::initializer_list<double> v) {
  SimTK::Vector out(static_cast<int>(v.size()));
  int i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

// q̇ and q̈ of a joint reference agree with central differences of q and q̇.
void expectDerivativesMatchFd(const JointReference& r, double t, double scale) {
  SimTK::Vector q, qd, qdd, qp, qdp, qddp, qm, qdm, qddm;
  r.evaluate(t, q, qd, qdd);
  r.evaluate(t + kFdStep_s, qp, qdp, qddp);
  r.evaluate(t - kFdStep_s, qm, qdm, qddm);
  for (int i = 0; i < r.size(); ++i) {
    EXPECT_NEAR(qd[i], (qp[i] - qm[i]) / (2 * kFdStep_s), kFdTol * scale) << "t=" << t << " dof " << i;
    EXPECT_NEAR(qdd[i], (qdp[i] - qdm[i]) / (2 * kFdStep_s), kFdTol * scale) << "t=" << t << " dof " << i;
  }
}

}  // namespace

TEST(ReferenceTrajectory, ExponentialMatchesEq17) {
  const SimTK::Vector q0 = vec({0.1, -0.2}), qf = vec({0.5, 0.3});
  const double T = 0.2;
  auto r = makeJointExponential(q0, qf, T);
  SimTK::Vector q, qd, qdd;
  for (double t : {0.0, 0.05, 0.3, 1.0, 3.0}) {
    r->evaluate(t, q, qd, qdd);
    for (int i = 0; i < 2; ++i) {
      const double e = std::exp(-t / T);
      // qd = q0 + (qf - q0)(1 - e^(-t/T))
      EXPECT_NEAR(q[i], q0[i] + (qf[i] - q0[i]) * (1 - e), kExactTol);
      EXPECT_NEAR(qd[i], (qf[i] - q0[i]) * e / T, kExactTol);
      EXPECT_NEAR(qdd[i], -(qf[i] - q0[i]) * e / (T * T), kExactTol);
    }
    if (t > 0) expectDerivativesMatchFd(*r, t, 1.0 / (T * T));
  }
}

TEST(ReferenceTrajectory, StepHoldsThenJumps) {
  auto r = makeJointStep(vec({0.0}), vec({1.0}), 0.5);
  SimTK::Vector q, qd, qdd;
  r->evaluate(0.49, q, qd, qdd);
  EXPECT_EQ(q[0], 0.0);
  r->evaluate(0.5, q, qd, qdd);
  EXPECT_EQ(q[0], 1.0);
  EXPECT_EQ(qd[0], 0.0);
  EXPECT_EQ(qdd[0], 0.0);
}

TEST(ReferenceTrajectory, MinimumJerkRestToRestWithExactDerivatives) {
  const double t0 = 0.2, D = 0.8;
  auto r = makeJointMinimumJerk(vec({0.0, 1.0}), vec({1.0, -1.0}), t0, D);
  SimTK::Vector q, qd, qdd;
  r->evaluate(t0, q, qd, qdd);
  EXPECT_NEAR(q[0], 0.0, kExactTol);
  EXPECT_NEAR(qd[0], 0.0, kExactTol);
  EXPECT_NEAR(qdd[0], 0.0, kExactTol);
  r->evaluate(t0 + D / 2, q, qd, qdd);
  EXPECT_NEAR(q[0], 0.5, kExactTol);                 // symmetric profile
  EXPECT_NEAR(qd[0], 1.875 / D, kExactTol);          // peak speed 15/8 Δ/D
  r->evaluate(t0 + D, q, qd, qdd);
  EXPECT_NEAR(q[1], -1.0, kExactTol);
  EXPECT_NEAR(qd[1], 0.0, kExactTol);
  EXPECT_NEAR(qdd[1], 0.0, kExactTol);
  for (double t : {0.3, 0.5, 0.77, 0.95}) expectDerivativesMatchFd(*r, t, 10.0 / (D * D));
}

TEST(ReferenceTrajectory, ViaPointsPassThroughEachPointAtRest) {
  const std::vector<double> times{0.0, 0.5, 1.5, 2.0};
  const std::vector<SimTK::Vector> pts{vec({0.0}), vec({0.4}), vec({-0.2}), vec({0.1})};
  auto r = makeJointViaPoints(times, pts);
  SimTK::Vector q, qd, qdd;
  for (size_t k = 0; k < times.size(); ++k) {
    r->evaluate(times[k], q, qd, qdd);
    EXPECT_NEAR(q[0], pts[k][0], kExactTol) << "via point " << k;
    EXPECT_NEAR(qd[0], 0.0, kExactTol) << "via point " << k;
    EXPECT_NEAR(qdd[0], 0.0, kExactTol) << "via point " << k;
  }
  for (double t : {0.1, 0.7, 1.2, 1.9}) expectDerivativesMatchFd(*r, t, 10.0 / 0.25);
}

TEST(ReferenceTrajectory, CartesianMinimumJerkIsAStraightLine) {
  const SimTK::Vec3 a(0.05, 0, 0.02), b(0.03, 0, 0.06);
  auto r = makeCartesianMinimumJerk(a, b, 0.0, 1.0);
  SimTK::Vec3 p, v, acc;
  for (double t : {0.1, 0.4, 0.9}) {
    r->evaluate(t, p, v, acc);
    // p - a is parallel to b - a, and v, acc too: cross products vanish
    EXPECT_NEAR((SimTK::cross(p - a, b - a)).norm(), 0.0, kExactTol);
    EXPECT_NEAR((SimTK::cross(v, b - a)).norm(), 0.0, kExactTol);
    EXPECT_NEAR((SimTK::cross(acc, b - a)).norm(), 0.0, kExactTol);
  }
  r->evaluate(1.0, p, v, acc);
  EXPECT_NEAR((p - b).norm(), 0.0, kExactTol);
  ASSERT_EQ(r->keyPoints().size(), 2u);
}

TEST(ReferenceTrajectory, ExponentialChainStartsEachSegmentWhereThePreviousIs) {
  BlendSpec<SimTK::Vec3> spec;
  spec.shape = ProfileShape::Exponential;
  spec.points = {SimTK::Vec3(0), SimTK::Vec3(1, 0, 0), SimTK::Vec3(1, 1, 0)};
  spec.times_s = {0.0, 1.0};
  spec.time_constant_s = 0.5;
  auto r = makeCartesianBlend(spec);
  SimTK::Vec3 pm, pp, v, a;
  r->evaluate(1.0 - 1e-12, pm, v, a);
  r->evaluate(1.0, pp, v, a);
  EXPECT_NEAR((pp - pm).norm(), 0.0, 1e-9);  // position continuous at the switch
}

TEST(ReferenceTrajectory, BadInputIsNamed) {
  try {
    makeJointExponential(vec({0.0}), vec({1.0}), -1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("time constant T"), std::string::npos) << e.what();
  }
  try {
    makeJointMinimumJerk(vec({0.0, 1.0}), vec({1.0}), 0, 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("point 1"), std::string::npos) << e.what();
  }
  try {
    makeJointViaPoints({0.0, 1.0, 0.5}, {vec({0.0}), vec({1.0}), vec({2.0})});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("time 2"), std::string::npos) << e.what();
  }
  try {
    makeJointViaPoints({0.0, 1.0}, {vec({0.0}), vec({NAN})});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("point 1"), std::string::npos) << e.what();
  }
}
