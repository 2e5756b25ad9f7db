#include "experiments/kinds/pipeline.h"

#include <cmath>
#include <filesystem>

#include "control/pinhole_camera.h"
#include "control/pose_estimation.h"
#include "control/simulated_annealing.h"
#include "experiments/config_schema.h"
#include "experiments/experiment.h"
#include "experiments/kinds/common.h"
#include "experiments/object_config.h"
#include "experiments/runner.h"

using nlohmann::ordered_json;

namespace handsim {

namespace {

constexpr double kMm = 1e-3;
constexpr double kDeg = M_PI / 180;
constexpr size_t kMinFeatures = 4;  // POSIT's minimum

struct CameraConfig {
  double fx_px = 2500, fy_px = 2500, cx_px = 320, cy_px = 240;  ///< 25 mm lens, 10 µm pixels
  long width_px = 640, height_px = 480;
  Vec3d position_m{2, 0, 0.5}, target_m{0, 0, 0}, up{0, 0, 1};   ///< about 2 m from the workcell
};

struct PipelineConfig : KindConfig {
  std::string plan_config;   ///< a kind plan config (object geometry, planner, plan.execute)
  long seed = 1;
  double pixel_noise_px = 0.5;
  Vec3d object_position_m{0, 0, 0}, object_rpy_rad{0, 0, 0};  ///< the true object pose in World
  CameraConfig camera;
};

Section<PipelineConfig> pipelineSection() {
  Section<CameraConfig> c;
  c.num("fx_px", &CameraConfig::fx_px, 2500, Check::Positive)
      .num("fy_px", &CameraConfig::fy_px, 2500, Check::Positive)
      .num("cx_px", &CameraConfig::cx_px, 320)
      .num("cy_px", &CameraConfig::cy_px, 240)
      .integer("width_px", &CameraConfig::width_px, 640, 1)
      .integer("height_px", &CameraConfig::height_px, 480, 1)
      .vec3("position_mm", &CameraConfig::position_m, {2000, 0, 500}, kMm)
      .vec3("target_mm", &CameraConfig::target_m, {0, 0, 0}, kMm)
      .vec3("up", &CameraConfig::up, {0, 0, 1});
  Section<PipelineConfig> s;
  s.file("plan_config", &PipelineConfig::plan_config, true)
      .integer("seed", &PipelineConfig::seed, 1, 0)
      .num("pixel_noise_px", &PipelineConfig::pixel_noise_px, 0.5, Check::NonNegative)
      .vec3("object_position_mm", &PipelineConfig::object_position_m, {0, 0, 0}, kMm)
      .vec3("object_rpy_deg", &PipelineConfig::object_rpy_rad, {0, 0, 0}, kDeg)
      .sub("camera", &PipelineConfig::camera, c);
  return s;
}

// Model features of one solid in its own frame: box corners, cylinder rims (4 per rim).
void shapeFeatures(const std::string& shape, const Vec3d& size_m, double radius_m, double length_m,
                   const SimTK::Transform& X_OP, std::vector<SimTK::Vec3>& out) {
  if (shape == "box") {
    for (double x : {-0.5, 0.5})
      for (double y : {-0.5, 0.5})
        for (double z : {-0.5, 0.5}) out.push_back(X_OP * SimTK::Vec3(x * size_m[0], y * size_m[1], z * size_m[2]));
  } else if (shape == "cylinder") {
    for (double z : {-0.5, 0.5})
      for (int k = 0; k < 4; ++k)
        out.push_back(X_OP * SimTK::Vec3(radius_m * std::cos(k * M_PI / 2), radius_m * std::sin(k * M_PI / 2), z * length_m));
  }
}

// The object's model feature points in O; throws ConfigError for a shape without features.
std::vector<SimTK::Vec3> modelFeatures(const Config& plan, const Config& cfg) {
  const ObjectConfig& o = plan.objects.at(0);
  std::vector<SimTK::Vec3> p_O;
  shapeFeatures(o.shape, o.size_m, o.radius_m, o.length_m, SimTK::Transform(), p_O);
  for (const ObjectPartConfig& part : o.parts) {
    shapeFeatures(part.shape, part.size_m, part.radius_m, part.length_m, poseOf(part.position_m, part.rpy_rad), p_O);
    for (const auto& m : part.meshes) p_O.insert(p_O.end(), m->vertices_O.begin(), m->vertices_O.end());
  }
  if (o.mesh) p_O.insert(p_O.end(), o.mesh->vertices_O.begin(), o.mesh->vertices_O.end());
  if (p_O.size() < kMinFeatures)
    configFail(cfg, "pipeline.plan_config", plan.source + ": objects.0 (" + o.shape +
                                                ") has no feature points to see (a box, cylinder, mesh or union is needed)");
  return p_O;
}

struct PipelineRun : ExperimentRun {
  const PipelineConfig* pc = nullptr;
  const Config* cfg = nullptr;
  std::unique_ptr<HandModel> plant;
  SimTK::State s0;
  PinholeCamera camera;
  SimTK::Transform X_WO;                 // the true object pose
  std::vector<SimTK::Vec3> features_O;

  const HandModel& model() const override { return *plant; }
  SimTK::State& state() override { return s0; }
  double finalTime(const Config&) override { return s0.getTime(); }  // no dynamics of its own
  std::vector<std::string> columns() const override { return {}; }
  void sample(const SimTK::State&, double*) override {}
  void finish(const SimTK::State* final_state, RunResults& out) override;
};

std::unique_ptr<PipelineRun> buildRun(const Config& cfg) {
  auto run = std::make_unique<PipelineRun>();
  run->cfg = &cfg;
  run->pc = &cfg.ownAs<PipelineConfig>();
  Config plan;
  try {
    plan = loadConfig(run->pc->plan_config);
  } catch (const ConfigError& e) {
    configFail(cfg, "pipeline.plan_config", std::string("cannot use it: ") + e.what());
  }
  if (plan.kind != "plan") configFail(cfg, "pipeline.plan_config", plan.source + " is kind '" + plan.kind + "', expected kind plan");
  run->features_O = modelFeatures(plan, cfg);
  run->plant = std::make_unique<HandModel>(*handDescription(plan), modelOptions(plan.hand));
  run->plant->finalize();
  run->s0 = run->plant->makeState();
  run->plant->system().realize(run->s0, SimTK::Stage::Velocity);
  const CameraConfig& c = run->pc->camera;
  run->camera = {c.fx_px, c.fy_px, c.cx_px, c.cy_px, static_cast<int>(c.width_px), static_cast<int>(c.height_px), {}};
  try {
    run->camera.X_WC = lookAt(toVec3(c.position_m), toVec3(c.target_m), toVec3(c.up));
  } catch (const std::invalid_argument& e) {
    configFail(cfg, "pipeline.camera", e.what());
  }
  run->X_WO = poseOf(run->pc->object_position_m, run->pc->object_rpy_rad);
  return run;
}

// A standard normal draw from two seeded uniforms (Box-Muller; portable, unlike std::normal_distribution).
double gaussian(std::mt19937_64& rng) {
  const double u1 = 1 - unitUniform(rng), u2 = unitUniform(rng);
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

ordered_json poseJson(const SimTK::Transform& X) {
  const Vec3d rpy = rpyOf(X.R());
  return {{"position_mm", {X.p()[0] / kMm, X.p()[1] / kMm, X.p()[2] / kMm}},
          {"rpy_deg", {rpy[0] / kDeg, rpy[1] / kDeg, rpy[2] / kDeg}}};
}

// The nested plan run with the estimate's error: plan.execute.pose_error = X_OtrueOest.
RunOutcome runPlan(const PipelineRun& run, const SimTK::Transform& X_OtrueOest) {
  YAML::Node tree = readConfigYaml(run.pc->plan_config);
  const Vec3d rpy = rpyOf(X_OtrueOest.R());
  for (int i = 0; i < 3; ++i) {
    tree["plan"]["execute"]["pose_error_position_mm"][i] = X_OtrueOest.p()[i] / kMm;
    tree["plan"]["execute"]["pose_error_rpy_deg"][i] = rpy[i] / kDeg;
  }
  return runExperiment(parseConfig(tree, run.pc->plan_config), (std::filesystem::path(run.output_dir) / "plan").string());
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
    const Eigen::Vector2d noisy = ip.uv_px + pc->pixel_noise_px * Eigen::Vector2d(gaussian(rng), gaussian(rng));
    const SimTK::Vec3& p = features_O[i];
    rows.rowText({std::to_string(i), formatDouble(p[0]), formatDouble(p[1]), formatDouble(p[2]), ip.visible ? "1" : "0",
                  formatDouble(ip.uv_px[0]), formatDouble(ip.uv_px[1]), formatDouble(noisy[0]), formatDouble(noisy[1])});
    if (!ip.visible) continue;
    seen_O.push_back(p);
    seen_xy.push_back(normalisedFromPixel(camera, noisy));
  }
  out.files.emplace_back("features.csv", rows.text());
  out.metrics = {{"visible_features", seen_O.size()}};
  if (seen_O.size() < kMinFeatures) {
    out.verdict = "lost track: " + std::to_string(seen_O.size()) + " of " + std::to_string(features_O.size()) +
                  " features in the image (POSIT needs 4); check pipeline.camera and the object pose";
    return;
  }
  // estimate: POSIT, then Levenberg-Marquardt on the reprojection error
  const PoseEstimate coarse = posit(seen_O, seen_xy);
  const PoseEstimate fine = refinePose(seen_O, seen_xy, coarse.X_CO);
  const SimTK::Transform X_WOest = camera.X_WC * fine.X_CO, X_OtrueOest = ~X_WO * X_WOest;
  const double err_mm = X_OtrueOest.p().norm() / kMm;
  const double err_deg = std::abs(X_OtrueOest.R().convertRotationToAngleAxis()[0]) / kDeg;
  // plan in the object frame, execute relative to the estimate
  const RunOutcome plan = runPlan(*this, X_OtrueOest);
  out.metrics["reprojection_rms_px"] = fine.rms_reprojection * camera.fx_px;
  out.metrics["pose_error_mm"] = err_mm;
  out.metrics["pose_error_deg"] = err_deg;
  for (const char* m : {"best_epsilon", "executed_grasps", "held_grasps", "best_executed_epsilon"})
    out.metrics[std::string(m) == "best_epsilon" ? "planned_epsilon" : m] = numberOrNull(plan.metric(m));
  ordered_json pj;
  pj["true_X_WO"] = poseJson(X_WO);
  pj["estimated_X_WO"] = poseJson(X_WOest);
  pj["error_X_OtrueOest"] = poseJson(X_OtrueOest);
  pj["camera_X_WC"] = poseJson(camera.X_WC);
  pj["posit_iterations"] = coarse.iterations;
  pj["refinement_iterations"] = fine.iterations;
  pj["plan_status"] = plan.status;
  pj["plan_verdict"] = plan.verdict;
  out.files.emplace_back("pose_estimate.json", pj.dump(2) + "\n");
  out.verdict = "pose error " + formatDouble(std::round(err_mm * 1e3) / 1e3) + " mm, " +
                formatDouble(std::round(err_deg * 1e3) / 1e3) + " deg from " + std::to_string(seen_O.size()) +
                " features; plan: " + plan.verdict;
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
  std::string plotCommand(const std::string&) const override { return ""; }
};

}  // namespace

const ExperimentKind& pipelineKind() {
  static const PipelineKind kind;
  return kind;
}

}  // namespace handsim
