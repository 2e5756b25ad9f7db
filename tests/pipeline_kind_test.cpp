// Kind `pipeline` end to end: with no pixel noise the estimated pose is the
// true one (1e-9) and the executed grasps are the plan's own (the same run with
// no pose error); with noise the pose error stays within the first-order bound
// and is passed to the execution exactly (the hand's pose relative to the true
// mug in execute/rank_1/config.yaml is X_OtrueOest X_OH); a camera that sees
// fewer than four features reports a lost track; `handsim view` shows the best
// executed grasp (or names the missing plan); bad input names the key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "experiments/config.h"
#include "experiments/kinds/common.h"
#include "experiments/object_config.h"
#include "experiments/runner.h"
#include "experiments/view.h"
#include "tests/experiments_test_util.h"

using namespace handsim;
using nlohmann::json;

namespace {

// the shipped pipeline on a small plan (300 steps, one restart, one execution), written next to `dir`
YAML::Node smallPipeline(const std::string& dir) {
  YAML::Node plan = readConfigYaml(test::shippedConfig("barrett_plan_mug.yaml"));
  plan["hand"]["urdf"] = test::urdf("barrett_bh8.urdf");
  plan["plan"]["steps"] = 300;
  plan["plan"]["restarts"] = 1;
  plan["plan"]["execute"]["grasps"] = 1;
  plan["plan"]["execute"]["config"] = test::shippedConfig("barrett_grasp_cylinder.yaml");
  YAML::Emitter em;
  em << plan;
  YAML::Node root = readConfigYaml(test::shippedConfig("vision_mug.yaml"));
  root["pipeline"]["plan_config"] = test::writeText(dir + "/plan.yaml", em.c_str());
  return root;
}

RunOutcome run(const YAML::Node& root, const std::string& out) {
  return runExperiment(parseConfig(root, test::shippedConfig("vision_mug.yaml")), out);
}

json readJson(const std::string& path) { return json::parse(test::slurp(path)); }

SimTK::Transform poseFromJson(const json& j) {
  const auto p = j["position_mm"], r = j["rpy_deg"];
  return poseOf({p[0].get<double>() * 1e-3, p[1].get<double>() * 1e-3, p[2].get<double>() * 1e-3},
                {r[0].get<double>() * M_PI / 180, r[1].get<double>() * M_PI / 180, r[2].get<double>() * M_PI / 180});
}

}  // namespace

TEST(PipelineKind, WithoutNoiseThePoseIsExactAndTheExecutionIsThePlans) {
  const std::string dir = test::freshDir("exact");
  YAML::Node root = smallPipeline(dir);
  root["pipeline"]["pixel_noise_px"] = 0.0;
  const RunOutcome oc = run(root, dir + "/run");
  ASSERT_TRUE(oc.ok) << oc.reason;
  EXPECT_EQ(oc.metric("visible_features"), 8);
  EXPECT_LT(oc.metric("pose_error_mm"), 1e-6);   // 1e-9 m
  EXPECT_LT(oc.metric("pose_error_deg"), 1e-7);
  // the plan alone (no pose error): the same executed grasp
  const RunOutcome alone = runExperiment(loadConfig(dir + "/plan.yaml"), dir + "/alone");
  ASSERT_TRUE(alone.ok);
  EXPECT_NEAR(oc.metric("best_executed_epsilon"), alone.metric("best_executed_epsilon"), 1e-6);
  EXPECT_EQ(oc.metric("held_grasps"), alone.metric("held_grasps"));
}

TEST(PipelineKind, NoisyPoseErrorIsBoundedAndReachesTheExecution) {
  const std::string dir = test::freshDir("noisy");
  YAML::Node root = smallPipeline(dir);
  root["pipeline"]["pixel_noise_px"] = 1.0;
  const RunOutcome oc = run(root, dir + "/run");
  ASSERT_TRUE(oc.ok) << oc.reason;
  // first order: depth error ~ Z² σ / (f · object size) = 2.4² m² · 1 px / (2500 px · 0.12 m) ≈ 19 mm; 5σ
  const double bound_mm = 5 * 2.4 * 2.4 * 1.0 / (2500 * 0.12) * 1e3;
  EXPECT_GT(oc.metric("pose_error_mm"), 0);
  EXPECT_LT(oc.metric("pose_error_mm"), bound_mm);
  // the execution's hand pose relative to the true mug is X_OtrueOest X_OH (X_OH from grasps.csv)
  const json pe = readJson(dir + "/run/pose_estimate.json");
  const SimTK::Transform X_WOtrue = poseFromJson(pe["true_X_WO"]), X_WOest = poseFromJson(pe["estimated_X_WO"]);
  const Config ec = loadConfig(dir + "/run/plan/execute/rank_1/config.yaml");
  const SimTK::Transform X_WOexec = toContactObjectSpec(ec.objects[0]).X_WO;
  const SimTK::Transform X_WH = modelOptions(ec.hand).X_WRoot;
  // the hand relative to the true mug in the execution, then relative to the believed one:
  // X_OestH = X_OestW X_WOtrue X_OtrueH must be the planned X_OH
  const SimTK::Transform X_OtrueH = ~X_WOexec * X_WH;
  const SimTK::Transform X_OestH = ~X_WOest * X_WOtrue * X_OtrueH;
  // rank 1 of grasps.csv
  const auto rows = test::csvRows(dir + "/run/plan/grasps.csv");
  ASSERT_FALSE(rows.empty());
  auto col = [&](const std::string& n) { return std::stod(rows.front().at(n)); };
  const SimTK::Vec3 u(std::sin(col("axis_theta_rad")) * std::cos(col("axis_phi_rad")),
                      std::sin(col("axis_theta_rad")) * std::sin(col("axis_phi_rad")), std::cos(col("axis_theta_rad")));
  const SimTK::Transform X_OH = SimTK::Transform(SimTK::Rotation(col("angle_rad"), SimTK::UnitVec3(u)),
                                                 SimTK::Vec3(col("tx_m"), col("ty_m"), col("tz_m"))) *
                                SimTK::Transform(SimTK::Vec3(0, 0, -col("executed_retreat_m")));
  // pose_estimate.json is written in mm and degrees with 17 digits
  constexpr double kTol = 1e-9;
  EXPECT_LT((X_OestH.p() - X_OH.p()).norm(), kTol);
  EXPECT_LT((X_OestH.R().asMat33() - X_OH.R().asMat33()).norm(), kTol);
  // handsim view of a pipeline run: its best executed grasp
  const ViewSummary v = writeRunView(dir + "/run");
  EXPECT_EQ(v.kind, "grasp");
  EXPECT_TRUE(std::filesystem::exists(dir + "/run/view.html"));
  std::printf("1 px noise: pose error %.3f mm (bound %.1f), %.4f deg; executed eps %g, planned %g\n", oc.metric("pose_error_mm"),
              bound_mm, oc.metric("pose_error_deg"), oc.metric("best_executed_epsilon"), oc.metric("planned_epsilon"));
}

TEST(PipelineKind, ACameraThatSeesTooFewFeaturesReportsALostTrack) {
  const std::string dir = test::freshDir("lost");
  YAML::Node root = smallPipeline(dir);
  root["pipeline"]["camera"]["target_mm"] = YAML::Load("[400, 2000, 50]");  // looking away
  const RunOutcome oc = run(root, dir + "/run");
  ASSERT_TRUE(oc.ok) << oc.reason;
  EXPECT_LT(oc.metric("visible_features"), 4);
  EXPECT_NE(oc.verdict.find("lost track"), std::string::npos) << oc.verdict;
  EXPECT_FALSE(std::filesystem::exists(dir + "/run/plan"));
  // nothing to view: the error names the missing plan
  try {
    writeRunView(dir + "/run");
    FAIL() << "expected ViewError";
  } catch (const ViewError& e) {
    EXPECT_NE(std::string(e.what()).find("plan/config.yaml"), std::string::npos) << e.what();
  }
}

TEST(PipelineKind, BadInputNamesTheKey) {
  const std::string dir = test::freshDir("bad");
  YAML::Node root = smallPipeline(dir);
  root["pipeline"]["plan_config"] = test::shippedConfig("barrett_grasp_cylinder.yaml");
  try {
    run(root, dir + "/run");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("pipeline.plan_config"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected kind plan"), std::string::npos) << e.what();
  }
  root = smallPipeline(dir);
  root["pipeline"]["camera"]["target_mm"] = root["pipeline"]["camera"]["position_mm"];
  try {
    run(root, dir + "/run");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("pipeline.camera"), std::string::npos) << e.what();
  }
}

TEST(PipelineKind, ShippedArmConfigRunsTheWholeLoop) {
  // see, estimate, plan, grasp with the arm, servo, monitor: vision_arm_mug.yaml as shipped
  const std::string dir = test::freshDir("whole_loop");
  const RunOutcome oc = runExperiment(loadConfig(test::shippedConfig("vision_arm_mug.yaml")), dir);
  ASSERT_TRUE(oc.ok) << oc.reason;
  EXPECT_GE(oc.metric("arm_rank"), 1) << oc.verdict;
  EXPECT_EQ(oc.metric("arm_dropped"), 0) << oc.verdict;
  EXPECT_EQ(oc.metric("arm_goals_reached"), 1) << oc.verdict;
  constexpr double kGoalTol_mm = 5;
  EXPECT_LT(oc.metric("arm_final_goal_error_mm"), kGoalTol_mm) << oc.verdict;
  // the arm executed the grasp relative to the estimate: its config holds X_WOest and the true pose
  const json pe = readJson(dir + "/pose_estimate.json");
  const std::string folder = pe["arm"].back()["folder"].get<std::string>();
  const YAML::Node ac = readConfigYaml(dir + "/" + folder + "/config.yaml");
  constexpr double kPoseTol_mm = 1e-9;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(ac["arm"]["object_estimate"]["position_mm"][i].as<double>(), pe["estimated_X_WO"]["position_mm"][i].get<double>(),
                kPoseTol_mm);
    EXPECT_NEAR(ac["objects"][0]["position_mm"][i].as<double>(), pe["true_X_WO"]["position_mm"][i].get<double>(), kPoseTol_mm);
  }
  // meta.json names the nested runs: the plan, then each arm run tried, each a run folder
  const json nested = readJson(dir + "/meta.json")["nested_runs"];
  ASSERT_GE(nested.size(), 2u);
  EXPECT_EQ(nested.front(), "plan");
  EXPECT_EQ(nested.back(), folder);
  for (const auto& f : nested) EXPECT_TRUE(std::filesystem::exists(dir + "/" + f.get<std::string>() + "/meta.json")) << f;
}
