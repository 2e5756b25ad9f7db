// Planar two-link closed forms: IK(FK(q)) == q on both branches; Jacobian vs finite differences.
#include "model/planar_kinematics.h"

#include <gtest/gtest.h>

#include "tests/test_util.h"

using namespace handsim;

namespace {
constexpr double kIkTol_rad = 1e-10;
constexpr double kFdStep = 1e-6;
constexpr double kFdTol = 1e-8;  // central differences: O(h²) = 1e-12 plus round-off eps/h ~ 1e-10 * l
}  // namespace

TEST(PlanarKinematics, IkInvertsFkOnBothBranches) {
  const PlanarFingerGeometry g{0.05, 0.04};
  test::Rng rng(7);
  for (int i = 0; i < 2000; ++i) {
    const int branch = i % 2 ? 1 : -1;
    // stay away from the singular straight/folded configurations (|q2| > 0.01)
    const Eigen::Vector2d q(rng.uniform(-3.1, 3.1), branch * rng.uniform(0.01, 3.13));
    const PlanarIkResult r = planarIk(g, planarFk(g, q), branch);
    ASSERT_TRUE(r.reachable) << r.reason;
    EXPECT_NEAR(r.q_rad[0], q[0], kIkTol_rad);
    EXPECT_NEAR(r.q_rad[1], q[1], kIkTol_rad);
  }
}

TEST(PlanarKinematics, UnreachableTargetsAreReportedNotNaN) {
  const PlanarFingerGeometry g{0.05, 0.04};
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(0.2, 0), Eigen::Vector2d(0.005, 0.0), Eigen::Vector2d(0, 0.0901)}) {
    const PlanarIkResult r = planarIk(g, p, 1);
    EXPECT_FALSE(r.reachable);
    EXPECT_NE(r.reason.find("workspace"), std::string::npos) << r.reason;
  }
  EXPECT_FALSE(planarIk(g, {NAN, 0}, 1).reachable);
  EXPECT_FALSE(planarIk(g, {0.05, 0}, 0).reachable);
}

TEST(PlanarKinematics, JacobianMatchesFiniteDifferences) {
  const PlanarFingerGeometry g;
  test::Rng rng(8);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector2d q(rng.uniform(-3, 3), rng.uniform(-3, 3));
    const Eigen::Matrix2d J = planarJacobian(g, q);
    for (int c = 0; c < 2; ++c) {
      Eigen::Vector2d dq = Eigen::Vector2d::Zero();
      dq[c] = kFdStep;
      const Eigen::Vector2d fd = (planarFk(g, q + dq) - planarFk(g, q - dq)) / (2 * kFdStep);
      EXPECT_LT((fd - J.col(c)).norm(), kFdTol);
    }
    // J̇ q̇ against d/dt (J(q + q̇ t)) q̇ by central differences
    const Eigen::Vector2d qd(rng.uniform(-5, 5), rng.uniform(-5, 5));
    const Eigen::Vector2d fd =
        (planarJacobian(g, q + kFdStep * qd) - planarJacobian(g, q - kFdStep * qd)) * qd / (2 * kFdStep);
    EXPECT_LT((fd - planarJdotQdot(g, q, qd)).norm(), 1e3 * kFdTol);
  }
}
