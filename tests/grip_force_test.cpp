// Grip-force regulation of a multi-finger grasp and the internal-force split
// (control/grip_force.h): the grasp matrix and the split against hand-made
// closed forms (two fingers squeezing a heavy object), and kind grasp with
// grasp.grip_force on the BarrettHand mug grasp (barrett_grasp_cylinder.yaml):
// every finger's normal force ends at its setpoint, the internal part carries
// no net wrench, and a config error names the key.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "control/grip_force.h"
#include "control_test_util.h"
#include "experiments/config.h"
#include "experiments/runner.h"
#include "tests/experiments_test_util.h"

namespace fs = std::filesystem;

namespace handsim {
namespace {

constexpr double kSplitTol = 1e-12;          // closed-form split (N)
constexpr double kGripRelTol = 0.01;         // each finger within 1 % of its setpoint at the end
constexpr double kNullSpaceRelTol = 1e-9;    // |G f_int| relative to |f|

const std::string kConfig = test::shippedConfig("barrett_grasp_cylinder.yaml");

// G f = (Σ f_i, Σ r_i × f_i): one contact at r = (0.1, 0, 0) with f = (0, 0, 2): torque r × f = (0, -0.2, 0).
TEST(GripForce, GraspMatrixIsForceAndMoment) {
  const Eigen::MatrixXd G = graspMatrix({Eigen::Vector3d(0.1, 0.2, 0.3)}, Eigen::Vector3d(0, 0.2, 0.3));
  const Eigen::VectorXd w = G * Eigen::Vector3d(0, 0, 2);
  Eigen::Matrix<double, 6, 1> expected;
  expected << 0, 0, 2, 0, -0.2, 0;
  EXPECT_LT((w - expected).norm(), kSplitTol);
}

// Two fingers at (±r, 0, 0) about the centre of mass squeeze with S and carry the weight W
// equally: f_1 = (-S, 0, W/2), f_2 = (S, 0, W/2) on the object. The least-norm forces of the
// same wrench (0, 0, W, 0, 0, 0) are (0, 0, W/2) each (symmetry; the moments cancel), so
// f_b = (0, 0, W/2) twice (balancing gravity) and f_int = (∓S, 0, 0) (the squeeze).
TEST(GripForce, SplitOfTwoFingerSqueezeIsSqueezePlusHalfTheWeight) {
  const double r = 0.04, S = 5, W = 2.5;
  const Eigen::MatrixXd G = graspMatrix({Eigen::Vector3d(r, 0, 0), Eigen::Vector3d(-r, 0, 0)}, Eigen::Vector3d::Zero());
  Eigen::VectorXd f(6);
  f << -S, 0, W / 2, S, 0, W / 2;
  const InternalForceSplit sp = splitContactForces(G, f);
  Eigen::VectorXd fb(6), fi(6);
  fb << 0, 0, W / 2, 0, 0, W / 2;
  fi << -S, 0, 0, S, 0, 0;
  EXPECT_LT((sp.f_balancing_N - fb).norm(), kSplitTol);
  EXPECT_LT((sp.f_internal_N - fi).norm(), kSplitTol);
  EXPECT_LT((G * sp.f_internal_N).norm(), kSplitTol);
  EXPECT_NEAR(sp.wrench[2], W, kSplitTol);
  EXPECT_THROW(splitContactForces(G, Eigen::VectorXd(3)), std::invalid_argument);
}

std::string tempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("handsim_grip_force_test_" + name);
  fs::remove_all(p);
  return p.string();
}

// The shipped mug grasp without clutches (each motor drives its whole finger through the
// coupling, so the loop's torque reaches every link the finger touches with) and a grip loop
// on the three finger motors.
YAML::Node withGrip(double setpoint_N) {
  YAML::Node root = readConfigYaml(kConfig);
  root["grasp"]["auto_grasp"]["breakaway"] = YAML::Node(YAML::NodeType::Sequence);
  YAML::Node g;
  g["motors"] = std::vector<std::string>{"f1_j2", "f2_j2", "f3_j2"};
  g["setpoint_N"] = setpoint_N;
  g["integral_gain_Nm_per_Ns"] = 2;
  g["torque_limit_Nm"] = 1;
  root["grasp"]["grip_force"] = g;
  return root;
}

// The mug grasp (fixed mug; without clutches F1/F2 stop at their proximal contact, F3 reaches
// over) with a grip-force loop on each finger motor: after contact the integral loop drives every finger's
// Σ Fn to the setpoint (within 1 % at 1.5 s); the internal forces carry no net wrench (they lie
// in the null space of G) and the split sums back to the contact forces.
TEST(GripForce, MugGraspFingersReachTheSetpoint) {
  const double Fset = 3;
  const std::string out = tempDir("mug");
  const RunOutcome r = runExperiment(parseConfig(withGrip(Fset), kConfig), out);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_LE(r.metric("grip_fn_max_error_N"), kGripRelTol * Fset);
  std::ifstream in(out + "/grip_force.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const auto& f : j["fingers"]) {
    EXPECT_NEAR(f["fn_N"].get<double>(), Fset, kGripRelTol * Fset) << f["motor"];
    ::testing::Test::RecordProperty("fn_" + f["motor"].get<std::string>() + "_N", test::sci(f["fn_N"].get<double>()));
  }
  const double fi = j["internal_force_N"].get<double>(), fb = j["balancing_force_N"].get<double>();
  EXPECT_LT(j["internal_wrench_residual"].get<double>(), kNullSpaceRelTol * std::hypot(fi, fb));
  EXPECT_GT(fi, 0);
  ::testing::Test::RecordProperty("internal_force_N", test::sci(fi));
  ::testing::Test::RecordProperty("balancing_force_N", test::sci(fb));
  ::testing::Test::RecordProperty("max_error_N", test::sci(r.metric("grip_fn_max_error_N")));
}

TEST(GripForce, ConfigErrorsNameTheKey) {
  YAML::Node root = withGrip(3);
  root["grasp"]["grip_force"]["motors"] = std::vector<std::string>{"f1_j2", "f1_spread"};  // the spread does not close
  try {
    runExperiment(parseConfig(root, kConfig), tempDir("bad"));
    ADD_FAILURE() << "a grip force on a motor that does not close was accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("grasp.grip_force.motors"), std::string::npos) << what;
    EXPECT_NE(what.find("does not close"), std::string::npos) << what;
  }
  root = withGrip(3);
  root["grasp"]["grip_force"].remove("setpoint_N");
  try {
    parseConfig(root, kConfig);
    ADD_FAILURE() << "grip_force without setpoint_N accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("grasp.grip_force.setpoint_N"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace handsim
