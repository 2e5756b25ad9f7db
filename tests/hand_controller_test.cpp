// HandController: gain construction and checks (messages name the joint),
// torque limits from the URDF, saturation reported and applied.
#include "control/hand_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "control/computed_torque.h"
#include "model/urdf_loader.h"

using namespace handsim;

namespace {

std::string hand(const std::string& f) { return std::string(HANDSIM_SOURCE_DIR) + "/model/hands/" + f; }

SimTK::Vector vec(std::initializer_list<double> v) {
  SimTK::Vector out(static_cast<int>(v.size()));
  int i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

}  // namespace

TEST(HandController, NaturalFrequencyGains) {
  const JointGains g = gainsFromNaturalFrequency({20, 5}, {1.0, 0.5});
  // Kp = ωn², Kd = 2 ζ ωn
  EXPECT_DOUBLE_EQ(g.kp_per_s2[0], 400);
  EXPECT_DOUBLE_EQ(g.kd_per_s[0], 40);
  EXPECT_DOUBLE_EQ(g.kp_per_s2[1], 25);
  EXPECT_DOUBLE_EQ(g.kd_per_s[1], 5);
  EXPECT_THROW(gainsFromNaturalFrequency({20}, {1, 1}), std::invalid_argument);
}

TEST(HandController, BadGainsAreRejectedNamingTheJoint) {
  HandModel model(loadUrdfFile(hand("planar_finger.urdf")));
  auto ref = makeJointConstant(vec({0, 0}));
  auto expectThrowNaming = [&](const JointGains& g, std::vector<std::string> words) {
    try {
      JointComputedTorque ct(model, ref, g);
      FAIL() << "no throw";
    } catch (const std::invalid_argument& e) {
      for (const auto& w : words) EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
    }
  };
  expectThrowNaming({{100, -1}, {20, 20}}, {"Kp", "'j2'"});
  expectThrowNaming({{100, 100}, {NAN, 20}}, {"Kd", "'j1'"});
  expectThrowNaming({{100, 100}, {20, INFINITY}}, {"Kd", "'j2'"});
  expectThrowNaming({{100}, {20}}, {"expected 2", "j1, j2"});
  const std::vector<std::string> names{"j1", "j2"};
  for (auto [wn, zeta, word] : {std::tuple<double, double, const char*>{-5, 1, "natural frequency"},
                                {5, -1, "damping ratio"}, {NAN, 1, "natural frequency"}}) {
    try {
      gainsFromNaturalFrequency({20, wn}, {1, zeta}, names);
      FAIL() << word;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("'j2'"), std::string::npos) << e.what();
    }
  }
  // Wrong reference size, bad torque limit.
  EXPECT_THROW(JointComputedTorque(model, makeJointConstant(vec({0})), uniformGains(2, 10, 1)), std::invalid_argument);
  ControllerOptions bad;
  bad.torque_limit = {1.0, -2.0};
  try {
    JointComputedTorque ct(model, ref, uniformGains(2, 10, 1), bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'j2'"), std::string::npos) << e.what();
  }
}

TEST(HandController, SaturationIsReportedAndApplied) {
  HandModel model(loadUrdfFile(hand("planar_finger.urdf")));
  ControllerOptions opt;
  const double limit = 0.005;  // N m: well below what a 1 rad step at ωn = 30 asks for
  opt.torque_limit = {limit, SimTK::Infinity};
  auto ref = makeJointStep(vec({0, 0}), vec({1, 0}), 0.0);
  JointComputedTorque& ct = addJointComputedTorque(model, ref, uniformGains(2, 30, 1), opt);
  model.finalize();
  // Default limits come from the URDF effort (10 N m) when none are given.
  EXPECT_EQ(torqueLimitsFromUrdf(model), (std::vector<double>{10, 10}));
  SimTK::State s = model.makeState();
  model.system().realize(s, SimTK::Stage::Velocity);
  const ControlSample cs = ct.sample(s);
  ASSERT_TRUE(cs.saturated[0]);
  EXPECT_FALSE(cs.saturated[1]);
  EXPECT_EQ(cs.numSaturated(), 1);
  EXPECT_GT(std::abs(cs.tau_cmd[0]), limit);
  EXPECT_EQ(cs.tau[0], std::copysign(limit, cs.tau_cmd[0]));
  EXPECT_EQ(cs.tau[1], cs.tau_cmd[1]);
  // What calcForce applies is the saturated torque.
  SimTK::Vector_<SimTK::SpatialVec> F(model.matter().getNumBodies(), SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
  SimTK::Vector_<SimTK::Vec3> P;
  SimTK::Vector f(s.getNU(), 0.0);
  ct.calcForce(s, F, P, f);
  EXPECT_EQ(f[model.joints()[model.jointIndex("j1")].q_index], cs.tau[0]);
  EXPECT_EQ(ct.saturationEvents(s)[0], 1);
  EXPECT_EQ(ct.saturationEvents(s)[1], 0);
}
