// Human finger FK ([Telemanip] eq. 1) against composed homogeneous transforms; ranges; YAML errors.
#include "model/human_hand.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <fstream>

#include "tests/test_util.h"
#include "model/units.h"

using namespace handsim;

namespace {

constexpr double kFkTol_m = 1e-14;

// Oracle: T = Trans(r) · Rz(-θa) · Rx(θm) · Ty(lm) · Rx(θp) · Ty(lp) · Rx(θd) · Ty(ld), tip = T · 0.
// (abduction turns the finger's +y toward +x; flexion about the finger's lateral axis toward +z)
Eigen::Vector3d tipByTransforms(const HumanFingerParams& p, const HumanFingerAngles& q) {
  using Eigen::AngleAxisd;
  using Eigen::Translation3d;
  using Eigen::Vector3d;
  const Eigen::Affine3d T = Translation3d(p.p_HhBase_m) * AngleAxisd(-q.abduction_rad, Vector3d::UnitZ()) *
                            AngleAxisd(q.metacarpal_rad, Vector3d::UnitX()) * Translation3d(0, p.metacarpal_m, 0) *
                            AngleAxisd(q.proximal_rad, Vector3d::UnitX()) * Translation3d(0, p.proximal_m, 0) *
                            AngleAxisd(q.distal_rad, Vector3d::UnitX()) * Translation3d(0, p.distal_m, 0);
  return T * Vector3d::Zero();
}

HumanHandParams fromYaml(const std::string& text) { return humanHandFromYaml(YAML::Load(text), "test.yaml"); }

std::string errorOf(const std::string& text) {
  try {
    fromYaml(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(HumanHand, FkMatchesComposedTransforms) {
  HumanHandParams hand;
  test::Rng rng(7);
  for (int k = 0; k < kHumanFingerCount; ++k) {
    HumanFingerParams& p = hand.fingers[k];
    p.metacarpal_m = rng.uniform(0.03, 0.06);
    p.proximal_m = rng.uniform(0.02, 0.04);
    p.distal_m = rng.uniform(0.015, 0.03);
    for (int i = 0; i < 500; ++i) {
      const HumanFingerAngles q{rng.uniform(-0.5, 2.0), rng.uniform(-0.5, 2.2), rng.uniform(-0.5, 1.3),
                                rng.uniform(-0.6, 0.6)};
      const Eigen::Vector3d expect = tipByTransforms(p, q);
      const Eigen::Vector3d got = humanFingertipInHand(p, q);
      EXPECT_LT((got - expect).norm(), kFkTol_m) << humanFingerName(static_cast<HumanFinger>(k)) << " sample " << i;
    }
  }
}

TEST(HumanHand, OpenFingerLiesAlongItsAbductedAxis) {
  const HumanFingerParams p;  // 50 / 28 / 22 mm
  const HumanFingerAngles q{0, 0, 0, 20 * kDeg};
  const Eigen::Vector3d tip = humanFingertipInHand(p, q);
  EXPECT_NEAR(tip.norm(), humanFingerOpenLength(p), kFkTol_m);
  EXPECT_NEAR(humanFingerOpenLength(p), 0.100, kFkTol_m);
  EXPECT_NEAR(std::atan2(tip.x(), tip.y()), 20 * kDeg, 1e-14);
}

TEST(HumanHand, RangeViolationsNameFingerAndJoint) {
  const HumanFingerParams p;
  EXPECT_TRUE(humanRangeViolations(p, HumanFinger::Index, {100 * kDeg, 115 * kDeg, 65 * kDeg, 0}).empty());
  EXPECT_TRUE(humanRangeViolations(p, HumanFinger::Index, {0, 0, 0, 0}).empty());
  const auto v = humanRangeViolations(p, HumanFinger::Ring, {0, 120 * kDeg, -5 * kDeg, 0});
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NE(v[0].find("ring.proximal"), std::string::npos) << v[0];
  EXPECT_NE(v[0].find("115"), std::string::npos) << v[0];
  EXPECT_NE(v[1].find("ring.distal"), std::string::npos) << v[1];
  EXPECT_EQ(humanRangeViolations(p, HumanFinger::Thumb, {0, 0, 0, 40 * kDeg}).size(), 1u);
}

TEST(HumanHand, NonFiniteAngleThrows) {
  const HumanFingerParams p;
  try {
    humanFingertipInHand(p, {0, NAN, 0, 0});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("proximal"), std::string::npos) << e.what();
  }
}

TEST(HumanHand, YamlOverridesDefaults) {
  const HumanHandParams h = fromYaml(
      "index:\n  metacarpal_mm: 45\n  proximal_mm: 25\n  distal_mm: 20\n  base_mm: [1, 2, 3]\n"
      "  proximal_range_deg: [-10, 100]\nthumb:\n  abduction_range_deg: [-5, 60]\n");
  const HumanFingerParams& i = h.finger(HumanFinger::Index);
  EXPECT_DOUBLE_EQ(i.metacarpal_m, 0.045);
  EXPECT_DOUBLE_EQ(i.proximal_m, 0.025);
  EXPECT_DOUBLE_EQ(i.distal_m, 0.020);
  EXPECT_TRUE(i.p_HhBase_m.isApprox(Eigen::Vector3d(0.001, 0.002, 0.003)));
  EXPECT_DOUBLE_EQ(i.proximal_range.min_rad, -10 * kDeg);
  EXPECT_DOUBLE_EQ(i.proximal_range.max_rad, 100 * kDeg);
  EXPECT_DOUBLE_EQ(i.distal_range.max_rad, 65 * kDeg);  // default kept
  EXPECT_DOUBLE_EQ(h.finger(HumanFinger::Thumb).abduction_range.max_rad, 60 * kDeg);
  EXPECT_DOUBLE_EQ(h.finger(HumanFinger::Ring).metacarpal_m, 0.050);  // untouched finger keeps defaults
}

TEST(HumanHand, YamlFileRoundTrip) {
  const std::string path = testing::TempDir() + "human_hand_test.yaml";
  {
    std::ofstream f(path);
    f << "ring:\n  distal_mm: 19\n";
  }
  EXPECT_DOUBLE_EQ(loadHumanHandYaml(path).finger(HumanFinger::Ring).distal_m, 0.019);
  std::remove(path.c_str());
}

TEST(HumanHand, BadYamlKeysGiveClearErrors) {
  EXPECT_NE(errorOf("pinky:\n  distal_mm: 20\n").find("pinky"), std::string::npos);
  EXPECT_NE(errorOf("index:\n  distal_length: 20\n").find("index.distal_length"), std::string::npos);
  EXPECT_NE(errorOf("index:\n  proximal_mm: -3\n").find("index.proximal_mm"), std::string::npos);
  EXPECT_NE(errorOf("index:\n  proximal_mm: abc\n").find("index.proximal_mm"), std::string::npos);
  EXPECT_NE(errorOf("middle:\n  base_mm: [1, 2]\n").find("middle.base_mm"), std::string::npos);
  EXPECT_NE(errorOf("thumb:\n  distal_range_deg: [60, 10]\n").find("thumb.distal_range_deg"), std::string::npos);
  EXPECT_NE(errorOf("thumb: 3\n").find("thumb"), std::string::npos);
  EXPECT_NE(errorOf("[1, 2]\n").find("top level"), std::string::npos);
  const std::string missing = "/nonexistent/dir/hand.yaml";
  try {
    loadHumanHandYaml(missing);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
}
