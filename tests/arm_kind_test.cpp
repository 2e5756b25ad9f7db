// The arm that carries the hand ([VisionGrasp] steps 3-4): the generated
// URDF's Simbody kinematics against the DH closed form of model/puma560.h; the
// arm controller (control/arm_servo.h) on the bare Puma against the closed-form
// error dynamics of computed torque; and kind arm end to end: the shipped
// config picks up the mug, servos it to its goals and holds it, and the same
// run with too little friction reports a drop; bad input names the key.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "control/arm_servo.h"
#include "experiments/config.h"
#include "experiments/runner.h"
#include "experiments/view.h"
#include "model/hand_model.h"
#include "model/puma560.h"
#include "model/urdf_loader.h"
#include "tests/experiments_test_util.h"

using namespace handsim;

namespace {

constexpr double kFkTol = 1e-12;           // URDF chain vs DH product (m, rotation entries)
constexpr double kErrorDynamicsTol = 1e-7; // rad: simulated joint error vs the closed form
constexpr double kGoalTol_mm = 5;          // the servo's final position error
constexpr double kSlipTol_mm = 5;          // the monitor's slip bound for a held grasp
constexpr double kDecayRelTol = 0.05;      // IBVS image-error decay rate vs λ (arm lag, pixel noise)
constexpr double kGripRelTol = 0.01;       // each finger's final normal force vs its setpoint
constexpr double kStaticRelTol = 0.01;     // net contact force vs the weight at the last goal (residual motion)

const std::vector<std::string> kArm{"puma_j1", "puma_j2", "puma_j3", "puma_j4", "puma_j5", "puma_j6"};

// The bare arm: the generated URDF cut at the flange.
HandDescription bareArm() {
  const std::string text = test::slurp(test::urdf("puma560_barrett.urdf"));
  const size_t cut = text.find("<joint name=\"hand_mount\"");
  return parseUrdfString(text.substr(0, cut) + "</robot>\n", "bare puma560");
}

void setArm(const HandModel& m, SimTK::State& s, const ArmJoints& q) {
  for (int i = 0; i < 6; ++i) s.updQ()[m.joints()[m.jointIndex(kArm[i])].q_index] = q[i];
}

RunOutcome runArm(YAML::Node root, const std::string& out) {
  return runExperiment(parseConfig(root, test::shippedConfig("arm_grasp_mug.yaml")), out);
}

}  // namespace

TEST(ArmModel, UrdfChainIsTheDhClosedForm) {
  const HandModel model(loadUrdfFile(test::urdf("puma560_barrett.urdf")));
  HandModel& m = const_cast<HandModel&>(model);
  m.finalize();
  SimTK::State s = model.makeState();
  const LinkInfo& flange = model.link("puma_flange");
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (int k = 0; k < 100; ++k) {
    const ArmJoints q{u(rng), u(rng), u(rng), u(rng), u(rng), u(rng)};
    setArm(model, s, q);
    model.system().realize(s, SimTK::Stage::Position);
    const SimTK::Transform X = model.matter().getMobilizedBody(flange.mobod).getBodyTransform(s) * flange.X_BL;
    const SimTK::Transform X_dh = puma560Fk(q);
    EXPECT_NEAR((X.p() - X_dh.p()).norm(), 0, kFkTol) << k;
    EXPECT_NEAR((X.R().asMat33() - X_dh.R().asMat33()).norm(), 0, kFkTol) << k;
  }
  // the hand's palm sits 75 mm out along the flange's z
  const SimTK::Transform X_TH = ~flange.X_BL * model.link("palm").X_BL;
  EXPECT_NEAR((X_TH.p() - SimTK::Vec3(0, 0, 0.075)).norm(), 0, kFkTol);
}

TEST(ArmServo, ComputedTorqueFollowsTheClosedFormErrorDynamics) {
  // ë + 2ζωn ė + ωn² e = 0 with ζ = 1: e(t) = e0 (1 + ωn t) e^(-ωn t) from rest
  HandModel model(bareArm());
  ArmServoOptions o;
  o.joints = kArm;
  const ArmJoints q_ref{0.2, -0.5, 0.9, 0.1, 0.6, -0.3};
  o.waypoints = {{0, q_ref}};
  o.wn_rad_per_s = 10;
  ArmServoController& arm = addArmServo(model, o);
  model.finalize();
  SimTK::State s = model.makeState();
  const double e0 = 0.05;
  ArmJoints q0 = q_ref;
  q0[1] -= e0;
  setArm(model, s, q0);
  arm.onStart(s);
  SimTK::RungeKuttaMersonIntegrator integ(model.system());
  integ.setAccuracy(1e-10);
  SimTK::TimeStepper ts(model.system(), integ);
  ts.initialize(s);
  for (double t : {0.05, 0.1, 0.2, 0.4}) {
    ts.stepTo(t);
    const ArmJoints q = arm.armQ(ts.getState());
    const double e_closed = e0 * (1 + o.wn_rad_per_s * t) * std::exp(-o.wn_rad_per_s * t);
    EXPECT_NEAR(q_ref[1] - q[1], e_closed, kErrorDynamicsTol) << t;
    for (int i : {0, 2, 3, 4, 5}) EXPECT_NEAR(q[i], q_ref[i], kErrorDynamicsTol) << t << " joint " << i;
  }
}

TEST(ArmKind, PicksUpTheMugAndServosItToItsGoals) {
  const std::string dir = test::freshDir("arm_held");
  const RunOutcome oc = runArm(readConfigYaml(test::shippedConfig("arm_grasp_mug.yaml")), dir);
  ASSERT_TRUE(oc.ok) << oc.reason << oc.verdict;
  EXPECT_EQ(oc.metric("dropped"), 0) << oc.verdict;
  EXPECT_EQ(oc.metric("goals_reached"), 1) << oc.verdict;  // the index of the last of two goals
  EXPECT_LT(oc.metric("final_goal_error_mm"), kGoalTol_mm) << oc.verdict;
  EXPECT_LT(oc.metric("max_slip_mm"), kSlipTol_mm) << oc.verdict;
  EXPECT_GT(oc.metric("min_contacts_held"), 0);
  EXPECT_EQ(oc.metric("lost_frames"), 0);
  // grip force: every finger at its setpoint (3 N, F3 6 N) and, the mug at rest at the last goal,
  // the net contact force on it is its weight (static equilibrium, a second oracle)
  const YAML::Node shipped = readConfigYaml(test::shippedConfig("arm_grasp_mug.yaml"));
  const double weight_N = shipped["objects"][0]["mass_kg"].as<double>() * 9.80665;
  EXPECT_LT(oc.metric("grip_fn_max_error_N"), kGripRelTol * shipped["arm"]["grip_force"]["setpoint_N"].as<double>());
  EXPECT_NEAR(oc.metric("contact_net_force_N"), weight_N, kStaticRelTol * weight_N);
  // IBVS: the image error decays as e^(-λ t) (the arm tracks its rate command closely:
  // ωn = 20 rad/s against λ = 1.5/s): the least-squares slope of ln e(t) while servoing
  // to the first goal, between 100 px and 3 px, is -λ
  const YAML::Node cfg = readConfigYaml(test::shippedConfig("arm_grasp_mug.yaml"));
  const double lambda = cfg["arm"]["servo"]["gain_per_s"].as<double>();
  double st = 0, sy = 0, stt = 0, sty = 0;
  int n = 0;
  for (const auto& r : test::csvRows(dir + "/trajectory.csv")) {
    const double e = std::stod(r.at("image_error_px")), t = std::stod(r.at("time_s"));
    if (r.at("goal") != "0" || !(e < 100 && e > 3)) continue;
    st += t, sy += std::log(e), stt += t * t, sty += t * std::log(e), ++n;
  }
  ASSERT_GT(n, 50);
  const double slope = (n * sty - st * sy) / (n * stt - st * st);
  EXPECT_NEAR(-slope, lambda, kDecayRelTol * lambda);
}

TEST(ArmKind, TooLittleFrictionDropsTheMug) {
  const std::string dir = test::freshDir("arm_drop");
  YAML::Node root = readConfigYaml(test::shippedConfig("arm_grasp_mug.yaml"));
  root["objects"][0]["mu"] = 0.05;
  root["duration_s"] = 5.0;  // the drop happens during the lift
  const RunOutcome oc = runArm(root, dir);
  EXPECT_EQ(oc.metric("dropped"), 1) << oc.verdict;
  EXPECT_NE(oc.verdict.find("dropped"), std::string::npos) << oc.verdict;
  // handsim view draws the falling mug where trajectory.csv has it, frame by frame
  const ViewSummary v = writeRunView(dir);
  const std::string page = test::slurp(v.html_path);
  EXPECT_EQ(page.find("drawn at their initial pose"), std::string::npos);
  EXPECT_NE(page.find("\"objects\":[["), std::string::npos);
}

TEST(ArmKind, BadInputNamesTheKey) {
  YAML::Node far = readConfigYaml(test::shippedConfig("arm_grasp_mug.yaml"));
  far["objects"][0]["position_mm"][0] = 3000;  // beyond the arm's 0.86 m reach
  try {
    runArm(far, test::freshDir("arm_far"));
    FAIL() << "an unreachable grasp was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("arm.grasp"), std::string::npos) << e.what();
  }
  YAML::Node bad_grip = readConfigYaml(test::shippedConfig("arm_grasp_mug.yaml"));
  bad_grip["arm"]["grip_force"]["setpoints_N"]["puma_j1"] = 5.0;  // not one of the grip motors
  try {
    runArm(bad_grip, test::freshDir("arm_bad_grip"));
    FAIL() << "a setpoint of a motor that is not regulated was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("arm.grip_force.setpoints_N.puma_j1"), std::string::npos) << e.what();
  }
  YAML::Node short_run = readConfigYaml(test::shippedConfig("arm_grasp_mug.yaml"));
  short_run["duration_s"] = 3.0;
  try {
    runArm(short_run, test::freshDir("arm_short"));
    FAIL() << "a run shorter than its phases was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("duration_s"), std::string::npos) << e.what();
  }
}

TEST(ArmKind, ACameraBehindTheHandLosesTrackAndTheArmHolds) {
  // the camera looks at the mug past the hand (from the arm's side): the hand's boxes hide the
  // features, so every frame has fewer than 4 and the arm holds the lifted pose
  YAML::Node root = readConfigYaml(test::shippedConfig("arm_grasp_mug.yaml"));
  root["arm"]["camera"]["position_mm"] = std::vector<double>{-400, 100, -150};
  root["arm"]["camera"]["target_mm"] = std::vector<double>{650, 100, -200};
  root["duration_s"] = 5.0;
  const RunOutcome oc = runArm(root, test::freshDir("arm_occluded"));
  ASSERT_TRUE(oc.ok) << oc.reason;
  EXPECT_GT(oc.metric("camera_frames"), 0);
  EXPECT_EQ(oc.metric("lost_frames"), oc.metric("camera_frames")) << oc.verdict;
  EXPECT_NE(oc.verdict.find("lost track"), std::string::npos) << oc.verdict;
  EXPECT_EQ(oc.metric("goals_reached"), 0);
  EXPECT_EQ(oc.metric("dropped"), 0) << oc.verdict;
}

TEST(ArmKind, ConfigYamlAndMetaJsonOfARunReproduceIt) {
  // the resolved config (with the noise draws' seed) reproduces the run byte for byte
  YAML::Node root = readConfigYaml(test::shippedConfig("arm_grasp_mug.yaml"));
  root["duration_s"] = 5.0;
  const std::string a = test::freshDir("arm_rt_a"), b = test::freshDir("arm_rt_b"), c = test::freshDir("arm_rt_c");
  const RunOutcome ref_run = runArm(root, a);
  ASSERT_TRUE(ref_run.ok) << ref_run.reason;
  test::expectRunReproducedByItsRecord(ref_run, a, b, c, {"trajectory.csv", "monitor.json"});
}
