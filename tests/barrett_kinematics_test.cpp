// BarrettHand closed forms: IK(FK(q)) on the coupled path, off-path and out-of-range targets.
#include "model/barrett_kinematics.h"

#include <gtest/gtest.h>

#include "tests/test_util.h"

using namespace handsim;

namespace {
constexpr double kIkTol_rad = 1e-10;
const BarrettFinger kFingers[] = {BarrettFinger::F1, BarrettFinger::F2, BarrettFinger::F3};
}  // namespace

TEST(BarrettKinematics, CoupledIkInvertsFk) {
  const BarrettGeometry g;
  test::Rng rng(11);
  for (BarrettFinger f : kFingers) {
    for (int i = 0; i < 1000; ++i) {
      const double s = f == BarrettFinger::F3 ? 0 : rng.uniform(0.01, M_PI - 0.01);
      const double th2 = rng.uniform(0.01, g.proximal_max_rad - 0.01);
      const double th3 = th2 * g.coupling;
      const Eigen::Vector3d p = barrettTipInHand(g, f, s, th2, th3);
      const BarrettIkResult r = barrettIkCoupled(g, f, p, 1e-9);
      ASSERT_TRUE(r.reachable) << barrettFingerName(f) << ": " << r.reason;
      EXPECT_NEAR(r.spread_rad, s, kIkTol_rad);
      EXPECT_NEAR(r.proximal_rad, th2, kIkTol_rad);
      EXPECT_NEAR(r.distal_rad, th3, kIkTol_rad);
      // motor angle: θM = 125 θF2 = 375 θF3
      EXPECT_NEAR(r.motor_rad, 125 * th2, 125 * kIkTol_rad);
      EXPECT_NEAR(barrettDistalToMotor(g, r.distal_rad), r.motor_rad, 375 * kIkTol_rad);
    }
  }
}

TEST(BarrettKinematics, UncoupledIkInvertsFk) {
  const BarrettGeometry g;
  test::Rng rng(12);
  for (int i = 0; i < 1000; ++i) {
    const double s = rng.uniform(0.01, M_PI - 0.01);
    const double th2 = rng.uniform(0, g.proximal_max_rad);
    const double th3 = rng.uniform(0, g.distal_max_rad);
    const BarrettIkResult r = barrettIkUncoupled(g, BarrettFinger::F1, barrettTipInHand(g, BarrettFinger::F1, s, th2, th3), 1);
    ASSERT_TRUE(r.reachable) << r.reason;
    EXPECT_NEAR(r.proximal_rad, th2, kIkTol_rad);
    EXPECT_NEAR(r.distal_rad, th3, kIkTol_rad);
  }
}

TEST(BarrettKinematics, OffPathTargetIsUnreachable) {
  const BarrettGeometry g;
  // proximal 60°, distal 10° (not 20°): reachable uncoupled, off the coupled path
  const Eigen::Vector3d p = barrettTipInHand(g, BarrettFinger::F3, 0, 60 * M_PI / 180, 10 * M_PI / 180);
  EXPECT_TRUE(barrettIkUncoupled(g, BarrettFinger::F3, p, 1).reachable);
  const BarrettIkResult r = barrettIkCoupled(g, BarrettFinger::F3, p);
  EXPECT_FALSE(r.reachable);
  EXPECT_NE(r.reason.find("coupled"), std::string::npos) << r.reason;
}

TEST(BarrettKinematics, OutOfWorkspaceAndOutOfPlaneAreUnreachable) {
  const BarrettGeometry g;
  const BarrettIkResult far = barrettIkCoupled(g, BarrettFinger::F1, {0.025, 0.3, 0});
  EXPECT_FALSE(far.reachable);
  EXPECT_FALSE(far.reason.empty());
  const BarrettIkResult plane = barrettIkCoupled(g, BarrettFinger::F3, {0.01, -0.1, 0.05});
  EXPECT_FALSE(plane.reachable);
  EXPECT_NE(plane.reason.find("plane"), std::string::npos) << plane.reason;
  // reachable radius but joint angles outside 0..140° (the finger bent backwards)
  const BarrettIkResult back = barrettIkCoupled(g, BarrettFinger::F3, {0, -0.15, -0.05});
  EXPECT_FALSE(back.reachable);
}

TEST(BarrettKinematics, MotorConversionsRoundTrip) {
  const BarrettGeometry g;
  EXPECT_DOUBLE_EQ(barrettMotorToProximal(g, barrettProximalToMotor(g, 0.7)), 0.7);
  EXPECT_DOUBLE_EQ(barrettMotorToDistal(g, barrettDistalToMotor(g, 0.2)), 0.2);
  EXPECT_DOUBLE_EQ(barrettProximalToMotor(g, 0.3), barrettDistalToMotor(g, 0.1));
}
