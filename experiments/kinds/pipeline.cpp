#include "experiments/kinds/pipeline.h"

#include <cmath>
#include <filesystem>
#include <optional>

#include "perception/pinhole_camera.h"
#include "perception/pose_estimation.h"
#include "control/simulated_annealing.h"
#include "experiments/config_schema.h"
#include "contact/contact_object.h"
#include "experiments/experiment.h"
#include "experiments/kinds/common.h"
#include "experiments/object_config.h"
#include "experiments/runner.h"
#include "experiments/vision.h"
#include "model/units.h"

using nlohmann::ordered_json;

namespace handsim {

namespace {


struct PipelineConfig : KindConfig {
  std::string plan_config;   ///< a kind plan config (object geometry, planner, plan.execute)
  std::string arm_config;    ///< a kind arm config: the executed grasps picked up and servoed by the arm (optional)
  long seed = 1;
  double pixel_noise_px = 0.5;
  Vec3d object_position_m{0, 0, 0}, object_rpy_rad{0, 0, 0};  ///< the true object pose in World
  CameraConfig camera;
};

Section<PipelineConfig> pipelineSection() {
  Section<PipelineConfig> s;
  s.file("plan_config", &PipelineConfig::plan_config, true)
      .file("arm_config", &PipelineConfig::arm_config, false)
      .integer("seed", &PipelineConfig::seed, 1, 0)
      .num("pixel_noise_px", &PipelineConfig::pixel_noise_px, 0.5, Check::NonNegative)
      .vec3("object_position_mm", &PipelineConfig::object_position_m, {0, 0, 0}, kMm)
      .vec3("object_rpy_deg", &PipelineConfig::object_rpy_rad, {0, 0, 0}, kDeg)
      .sub("camera", &PipelineConfig::camera, cameraSection());
  return s;
}

struct PipelineRun : ExperimentRun {
  const PipelineConfig* pc = nullptr;
  std::unique_ptr<HandModel> plant;
  SimTK::State s0;
  PinholeCamera camera;
  SimTK::Transform X_WO;                 // the true object pose
  std::vector<SimTK::Vec3> features_O;
  Config plan;                           // pipeline.plan_config, read once

  const HandModel& model() const override { return *plant; }
  SimTK::State& state() override { return s0; }
  double finalTime(const Config&) override { return s0.getTime(); }  // no dynamics of its own
  std::vector<std::string> columns() const override { return {}; }
  void sample(const SimTK::State&, double*) override {}
  void finish(const SimTK::State* final_state, RunResults& out) override;
};

// A nested config (`key`, of kind `kind`), read and checked whole before the first sample:
// its schema, its model-level checks (names, limits) and its own nested configs, its
// errors under the key that names it.
Config loadNested(const Config& cfg, const std::string& key, const std::string& path, const std::string& kind) {
  auto underKey = [&](auto&& step) {
    try {
      step();
    } catch (const ConfigError& e) {
      configFail(cfg, key, std::string("cannot use it: ") + e.what());
    }
  };
  Config nested;
  underKey([&] { nested = loadConfig(path); });
  if (nested.kind != kind) configFail(cfg, key, nested.source + " is kind '" + nested.kind + "', expected kind " + kind);
  underKey([&] { validateExperiment(nested); });
  return nested;
}

std::unique_ptr<PipelineRun> buildRun(const Config& cfg) {
  auto run = std::make_unique<PipelineRun>();
  run->pc = &cfg.ownAs<PipelineConfig>();
  const Config& plan = run->plan = loadNested(cfg, "pipeline.plan_config", run->pc->plan_config, "plan");
  if (!run->pc->arm_config.empty()) loadNested(cfg, "pipeline.arm_config", run->pc->arm_config, "arm");
  run->features_O = objectFeatures(plan.objects.at(0), cfg, "pipeline.plan_config");
  run->plant = std::make_unique<HandModel>(*handDescription(plan), modelOptions(plan.hand));
  run->plant->finalize();
  run->s0 = run->plant->makeState();
  run->plant->system().realize(run->s0, SimTK::Stage::Velocity);
  run->camera = makeCamera(cfg, "pipeline.camera", run->pc->camera);
  run->X_WO = poseOf(run->pc->object_position_m, run->pc->object_rpy_rad);
  return run;
}

// The nested plan run with the estimate's error: plan.execute.pose_error = X_OtrueOest.
RunOutcome runPlan(const PipelineRun& run, const SimTK::Transform& X_OtrueOest) {
  YAML::Node tree = YAML::Clone(run.plan.input);
  const Vec3d rpy = rpyOf(X_OtrueOest.R());
  for (int i = 0; i < 3; ++i) {
    tree["plan"]["execute"]["pose_error_position_mm"][i] = X_OtrueOest.p()[i] / kMm;
    tree["plan"]["execute"]["pose_error_rpy_deg"][i] = rpy[i] / kDeg;
  }
  return runExperiment(parseConfig(tree, run.pc->plan_config), (std::filesystem::path(run.output_dir) / "plan").string());
}

void setPose(YAML::Node n, const SimTK::Transform& X) {
  const Vec3d rpy = rpyOf(X.R());
  n["position_mm"] = std::vector<double>{X.p()[0] / kMm, X.p()[1] / kMm, X.p()[2] / kMm};
  n["rpy_deg"] = std::vector<double>{rpy[0] / kDeg, rpy[1] / kDeg, rpy[2] / kDeg};
}

// The arm's config for the plan's executed grasp in `rank_dir`: pipeline.arm_config with the true
// object pose, the camera, the estimate X_WOest, the planned grasp X_OestH and its pre-grasp posture.
// The grasp run placed the hand at X_WH and the true mug at X_WOexec, so
// X_OestH = X_OestW X_WOtrue X_OexecW X_WH (the plan's X_OH, backed off as executed).
YAML::Node armTree(const PipelineRun& run, const SimTK::Transform& X_WOest, const std::string& rank_dir) {
  const std::string rank_cfg = rank_dir + "/config.yaml";
  const Config ec = loadConfig(rank_cfg);
  const SimTK::Transform X_OestH = ~X_WOest * run.X_WO * ~toContactObjectSpec(ec.objects.at(0)).X_WO * modelOptions(ec.hand).X_WRoot;
  YAML::Node tree = readConfigYaml(run.pc->arm_config);
  setPose(tree["objects"][0], run.X_WO);
  setPose(tree["arm"]["grasp"], X_OestH);
  setPose(tree["arm"]["object_estimate"], X_WOest);
  const CameraConfig& c = run.pc->camera;
  YAML::Node cam = tree["arm"]["camera"];
  for (const auto& [key, v] : {std::pair{"fx_px", c.fx_px}, {"fy_px", c.fy_px}, {"cx_px", c.cx_px}, {"cy_px", c.cy_px}})
    cam[key] = v;
  cam["width_px"] = c.width_px;
  cam["height_px"] = c.height_px;
  for (const auto& [key, v] : {std::pair{"position_mm", c.position_m}, {"target_mm", c.target_m}})
    cam[key] = std::vector<double>{v[0] / kMm, v[1] / kMm, v[2] / kMm};
  cam["up"] = std::vector<double>{c.up[0], c.up[1], c.up[2]};
  for (const auto& kv : ec.input["initial"]["q_deg"]) tree["initial"]["q_deg"][kv.first.Scalar()] = kv.second;
  return tree;
}

// Steps 4-5: the executed grasps in rank order are picked up and servoed by the arm (kind arm, into
// arm/rank_N) until one is held; a grasp out of the arm's reach or through the table is refused, a
// dropped one hands over to the next (the monitor's verdict). Returns the held run, else the last run.
std::optional<RunOutcome> runArm(const PipelineRun& run, const SimTK::Transform& X_WOest, ordered_json& tried, long& arm_rank) {
  namespace fs = std::filesystem;
  const long executed = run.plan.input["plan"]["execute"]["grasps"].as<long>(0);
  std::optional<RunOutcome> last;
  for (long rank = 1; rank <= executed; ++rank) {
    const std::string name = "rank_" + std::to_string(rank);
    const fs::path rank_dir = fs::path(run.output_dir) / "plan/execute" / name;
    if (!fs::exists(rank_dir / "config.yaml")) {
      tried.push_back({{"rank", rank}, {"status", "not executed"}, {"verdict", "the plan did not execute this grasp"}});
      continue;
    }
    try {
      const Config cfg = parseConfig(armTree(run, X_WOest, rank_dir.string()), run.pc->arm_config);
      last = runExperiment(cfg, (fs::path(run.output_dir) / "arm" / name).string());
      arm_rank = rank;
      tried.push_back({{"rank", rank}, {"folder", "arm/" + name}, {"status", last->status}, {"verdict", last->verdict}});
      if (last->ok && last->metric("dropped") == 0) return last;
    } catch (const ConfigError& e) {
      tried.push_back({{"rank", rank}, {"status", "refused"}, {"verdict", e.what()}});
    }
  }
  return last;
}

void PipelineRun::finish(const SimTK::State*, RunResults& out) {
  // see: project the features at the true pose, add pixel noise, keep the visible ones
  std::mt19937_64 rng(static_cast<std::uint64_t>(pc->seed));
  CsvTable rows;
  rows.header = {"feature", "px_O_m", "py_O_m", "pz_O_m", "visible", "u_true_px", "v_true_px", "u_measured_px", "v_measured_px"};
  std::vector<SimTK::Vec3> seen_O;
  std::vector<Eigen::Vector2d> seen_xy;
  for (size_t i = 0; i < features_O.size(); ++i) {
    const ImagePoint ip = projectPoint(camera, X_WO * features_O[i]);
    const Eigen::Vector2d noisy = ip.uv_px + pc->pixel_noise_px * Eigen::Vector2d(standardNormal(rng), standardNormal(rng));
    const SimTK::Vec3& p = features_O[i];
    rows.rowText({std::to_string(i), formatDouble(p[0]), formatDouble(p[1]), formatDouble(p[2]), ip.visible ? "1" : "0",
                  formatDouble(ip.uv_px[0]), formatDouble(ip.uv_px[1]), formatDouble(noisy[0]), formatDouble(noisy[1])});
    if (!ip.visible) continue;
    seen_O.push_back(p);
    seen_xy.push_back(normalisedFromPixel(camera, noisy));
  }
  out.files.emplace_back("features.csv", rows.text());
  out.metrics = {{"visible_features", seen_O.size()}};
  if (seen_O.size() < static_cast<size_t>(kPositMinPoints)) {
    out.verdict = "lost track: " + std::to_string(seen_O.size()) + " of " + std::to_string(features_O.size()) +
                  " features in the image (POSIT needs " + std::to_string(kPositMinPoints) +
                  "); check pipeline.camera and the object pose";
    return;
  }
  // estimate: POSIT, then Levenberg-Marquardt on the reprojection error
  const PoseEstimate coarse = posit(seen_O, seen_xy);
  const PoseEstimate fine = refinePose(seen_O, seen_xy, coarse.X_CO);
  const SimTK::Transform X_WOest = camera.X_WC * fine.X_CO, X_OtrueOest = ~X_WO * X_WOest;
  const double err_mm = X_OtrueOest.p().norm() / kMm;
  const double err_deg = std::abs(X_OtrueOest.R().convertRotationToAngleAxis()[0]) / kDeg;
  // plan in the object frame, execute relative to the estimate
  const RunOutcome planned = runPlan(*this, X_OtrueOest);
  out.metrics["reprojection_rms_px"] = fine.rms_reprojection * camera.fx_px;
  out.metrics["pose_error_mm"] = err_mm;
  out.metrics["pose_error_deg"] = err_deg;
  // the plan's metrics, as (plan's name, pipeline's name)
  for (const auto& [from, to] : {std::pair{"best_epsilon", "planned_epsilon"}, {"executed_grasps", "executed_grasps"},
                                 {"held_grasps", "held_grasps"}, {"best_executed_epsilon", "best_executed_epsilon"}})
    out.metrics[to] = numberOrNull(planned.metric(from));
  ordered_json pj;
  pj["true_X_WO"] = poseJson(X_WO);
  pj["estimated_X_WO"] = poseJson(X_WOest);
  pj["error_X_OtrueOest"] = poseJson(X_OtrueOest);
  pj["camera_X_WC"] = poseJson(camera.X_WC);
  pj["camera"] = cameraJson(camera);
  pj["posit_iterations"] = coarse.iterations;
  pj["refinement_iterations"] = fine.iterations;
  pj["plan_status"] = planned.status;
  pj["plan_verdict"] = planned.verdict;
  std::string arm_verdict;
  // the nested runs' folders (each with its own meta.json), for a reader of this one
  out.meta["nested_runs"] = ordered_json::array({"plan"});
  if (!pc->arm_config.empty()) {
    ordered_json tried = ordered_json::array();
    long arm_rank = 0;
    const std::optional<RunOutcome> arm = runArm(*this, X_WOest, tried, arm_rank);
    pj["arm"] = tried;
    for (const auto& t : tried)
      if (t.contains("folder")) out.meta["nested_runs"].push_back(t["folder"]);
    arm_verdict = arm ? "; arm (" + std::to_string(arm_rank) + "): " + arm->verdict
                      : "; arm: no executed grasp is within the arm's reach and above the table";
    out.metrics["arm_rank"] = arm ? ordered_json(arm_rank) : ordered_json(nullptr);
    for (const char* m : {"dropped", "max_slip_mm", "goals_reached", "final_goal_error_mm", "epsilon_closed", "final_epsilon"})
      out.metrics[std::string("arm_") + m] = numberOrNull(arm ? arm->metric(m) : NAN);
  }
  out.files.emplace_back("pose_estimate.json", pj.dump(2) + "\n");
  out.verdict = "pose error " + formatDouble(std::round(err_mm * 1e3) / 1e3) + " mm, " +
                formatDouble(std::round(err_deg * 1e3) / 1e3) + " deg from " + std::to_string(seen_O.size()) +
                " features; plan: " + planned.verdict + arm_verdict;
}

class PipelineKind : public ExperimentKind {
 public:
  std::string name() const override { return "pipeline"; }
  std::vector<std::string> sharedSections() const override { return {"duration_s", "sample_interval_s", "output"}; }
  std::shared_ptr<const KindConfig> parseOwn(const ConfigReader& r, const YAML::Node& section,
                                             YAML::Node& record) const override {
    if (!section) r.fail(YAML::Node(), "pipeline", "required section for kind 'pipeline' (pipeline.plan_config)");
    auto c = std::make_shared<PipelineConfig>();
    record = pipelineSection().parse(r, section, "pipeline", *c);
    return c;
  }
  std::vector<std::string> extraFiles() const override { return {"features.csv", "pose_estimate.json"}; }
  std::unique_ptr<ExperimentRun> build(const Config& cfg) const override { return buildRun(cfg); }
  std::vector<std::string> plotCommand(const std::string& dir) const override { return {"vision_figures.py", dir}; }
};

}  // namespace

const ExperimentKind& pipelineKind() {
  static const PipelineKind kind;
  return kind;
}

}  // namespace handsim
