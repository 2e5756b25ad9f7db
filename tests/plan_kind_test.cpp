// Kind `plan` end to end: the same seed gives the same files byte for byte and
// another seed another search; the shipped configs find force-closure grasps
// of the mug (BarrettHand) and of the non-convex handset (parallel-jaw
// gripper), and the best grasp, rebuilt here from grasps.csv, does not
// interpenetrate the object or itself and touches it where grasps.csv says; bad
// eigengrasps, search spaces, objects and execute configs are refused naming the
// key; the top grasps run in the dynamics at the planned pose (kind grasp), the
// best one is held, and a frictionless execution is flagged as not held.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>

#include "contact/contact_object.h"
#include "contact/link_contact_points.h"
#include "experiments/config.h"
#include "experiments/kinds/common.h"
#include "experiments/kinds/plan.h"
#include "experiments/object_config.h"
#include "experiments/runner.h"
#include "tests/experiments_test_util.h"

using namespace handsim;

namespace {

constexpr double kLegalDepth_m = 0;     // the kind's legality tolerance: a point strictly inside is illegal
constexpr double kContact_m = 1e-3;     // the kind's contact distance

YAML::Node shipped(const std::string& file) { return readConfigYaml(test::shippedConfig(file)); }

RunOutcome run(const YAML::Node& root, const std::string& file, const std::string& out) {
  return runExperiment(parseConfig(root, test::shippedConfig(file)), out);
}

// rows of a CSV as column -> text

// The best grasp rebuilt from grasps.csv: pose X_OH = (R(u(θ, φ), α), t) and the
// closed joints; every box-face point of every link (all faces, the config's
// spacing) must lie outside the object (within the legality tolerance), and the
// inner-face points within kContact_m of it must be the row's num_contacts.
void checkBestGraspIsLegal(const std::string& file, const std::string& out) {
  const Config cfg = parseConfig(shipped(file), test::shippedConfig(file));
  const auto rows = test::csvRows(out + "/grasps.csv");
  ASSERT_FALSE(rows.empty());
  const auto& r = rows.front();
  auto num = [&](const std::string& c) { return std::stod(r.at(c)); };
  const SimTK::Vec3 u(std::sin(num("axis_theta_rad")) * std::cos(num("axis_phi_rad")),
                      std::sin(num("axis_theta_rad")) * std::sin(num("axis_phi_rad")), std::cos(num("axis_theta_rad")));
  const SimTK::Transform X_OH(SimTK::Rotation(num("angle_rad"), SimTK::UnitVec3(u)),
                              SimTK::Vec3(num("tx_m"), num("ty_m"), num("tz_m")));
  const auto desc = handDescription(cfg);
  HandModel model(*desc, ModelOptions{});
  model.finalize();
  SimTK::State s = model.makeState();
  const std::vector<std::string> names = actuatedNames(model);
  SimTK::Vector q(static_cast<int>(names.size()));
  for (size_t a = 0; a < names.size(); ++a) q[static_cast<int>(a)] = num(names[a] + "_closed_q");
  setActuatedQ(model, s, q);
  model.system().realize(s, SimTK::Stage::Position);
  const ContactObjectSpec obj = toContactObjectSpec(cfg.objects[0]);
  auto pointsInO = [&](const std::string& link, const std::vector<std::string>& faces) {
    LinkContactSampling sampling;
    sampling.spacing_m = cfg.contact_points.spacing_m;
    sampling.box_sphere_radius_m = cfg.contact_points.sphere_radius_m;
    sampling.box_faces = faces;
    std::vector<SimTK::Vec3> p_O;
    const LinkInfo& li = model.link(link);
    const SimTK::Transform X_HL = model.matter().getMobilizedBody(li.mobod).getBodyTransform(s) * li.X_BL;
    for (const ContactPointSpec& p : linkContactPoints(*desc, link, sampling)) p_O.push_back(X_OH * (X_HL * p.p_L));
    return p_O;
  };
  // the kind tests the face points, r (sphere radius) outside these sphere
  // centres: |sd(centre) - sd(face)| <= r bounds what it saw
  const double r_m = cfg.contact_points.sphere_radius_m;
  double deepest_m = 0;
  for (const auto& l : desc->links) {
    if (l.collisions.empty()) continue;
    for (const SimTK::Vec3& p : pointsInO(l.name, {"all"})) deepest_m = std::min(deepest_m, surfaceQuery(obj, p).signed_distance_m);
  }
  EXPECT_GE(deepest_m, -kLegalDepth_m - r_m) << file;
  // no point of a finger's boxes inside another finger's box (fingers: the link
  // name's prefix up to '_'; the palm is not a finger)
  auto finger = [](const std::string& link) { return link.substr(0, link.find('_')); };
  int inside = 0;
  for (const auto& la : desc->links)
    for (const auto& lb : desc->links) {
      if (la.collisions.empty() || finger(la.name) == finger(lb.name) || la.name == "palm" || lb.name == "palm") continue;
      for (const CollisionShape& c : lb.collisions) {
        if (c.kind != CollisionShape::Kind::Box) continue;
        const LinkInfo& li = model.link(lb.name);
        const SimTK::Transform X_OG = X_OH * model.matter().getMobilizedBody(li.mobod).getBodyTransform(s) * li.X_BL * c.X_LG;
        for (const SimTK::Vec3& p_O : pointsInO(la.name, {"all"})) {
          const SimTK::Vec3 p_G = ~X_OG * p_O;
          bool in = true;
          for (int i = 0; i < 3; ++i) in = in && std::abs(p_G[i]) < c.box_size_m[i] / 2 - kLegalDepth_m - r_m;
          inside += in ? 1 : 0;
        }
      }
    }
  EXPECT_EQ(inside, 0) << file << ": link points inside another finger's box";
  int surely = 0, maybe = 0;
  for (const std::string& l : cfg.contact_points.links)
    for (const SimTK::Vec3& p : pointsInO(l, cfg.contact_points.faces)) {
      const double sd = surfaceQuery(obj, p).signed_distance_m;
      surely += sd <= kContact_m - r_m ? 1 : 0;
      maybe += sd <= kContact_m + r_m ? 1 : 0;
    }
  const int touching = std::stoi(r.at("num_contacts"));
  EXPECT_LE(surely, touching) << file;
  EXPECT_GE(maybe, touching) << file;
  std::printf("%s: best grasp eps %s, %d contacts, deepest link point %.2e m\n", file.c_str(), r.at("epsilon").c_str(),
              touching, deepest_m);
}

// The executed run's hand pose in the object frame, X_OH = X_WO^-1 X_WH from its
// config.yaml (object position, roll-pitch-yaw; hand base), equals the planned
// row's (t, R(u(θ, φ), α)), backed off by executed_retreat_m along -z_H, to round-off.
void checkExecutedPose(const std::string& dir, const std::map<std::string, std::string>& r) {
  const Config ec = loadConfig(dir + "/config.yaml");
  auto num = [&](const std::string& c) { return std::stod(r.at(c)); };
  const SimTK::Vec3 u(std::sin(num("axis_theta_rad")) * std::cos(num("axis_phi_rad")),
                      std::sin(num("axis_theta_rad")) * std::sin(num("axis_phi_rad")), std::cos(num("axis_theta_rad")));
  const SimTK::Transform X_OH_planned =
      SimTK::Transform(SimTK::Rotation(num("angle_rad"), SimTK::UnitVec3(u)), SimTK::Vec3(num("tx_m"), num("ty_m"), num("tz_m"))) *
      SimTK::Transform(SimTK::Vec3(0, 0, -num("executed_retreat_m")));
  const SimTK::Transform X_WO = toContactObjectSpec(ec.objects[0]).X_WO;
  const SimTK::Transform X_WH = modelOptions(ec.hand).X_WRoot;
  const SimTK::Transform X_OH = ~X_WO * X_WH;
  // grasps.csv holds 17 significant digits; the pose passes through degrees and mm
  constexpr double kTol = 1e-9;
  EXPECT_LT((X_OH.p() - X_OH_planned.p()).norm(), kTol) << dir;
  EXPECT_LT((X_OH.R().asMat33() - X_OH_planned.R().asMat33()).norm(), kTol) << dir;
}

}  // namespace

TEST(PlanKind, SameSeedSameFilesOtherSeedOtherSearch) {
  YAML::Node root = shipped("barrett_plan_mug.yaml");
  root["plan"]["steps"] = 300;
  root["plan"]["restarts"] = 2;
  root["plan"]["execute"]["grasps"] = 1;
  const std::string a = test::freshDir("a"), b = test::freshDir("b"), c = test::freshDir("c");
  ASSERT_TRUE(run(root, "barrett_plan_mug.yaml", a).ok);
  ASSERT_TRUE(run(root, "barrett_plan_mug.yaml", b).ok);
  root["plan"]["seed"] = 7;
  ASSERT_TRUE(run(root, "barrett_plan_mug.yaml", c).ok);
  EXPECT_EQ(test::slurp(a + "/execute/rank_1/trajectory.csv"), test::slurp(b + "/execute/rank_1/trajectory.csv"));
  for (const char* f : {"grasps.csv", "plan.csv"}) {
    EXPECT_EQ(test::slurp(a + "/" + f), test::slurp(b + "/" + f)) << f;
    EXPECT_NE(test::slurp(a + "/" + f), test::slurp(c + "/" + f)) << f;
  }
  // plan.csv: one row per step and restart
  EXPECT_EQ(test::csvRows(a + "/plan.csv").size(), 600u);
}

TEST(PlanKind, ShippedConfigsFindForceClosureGraspsOfTheMugAndTheHandset) {
  for (const char* file : {"barrett_plan_mug.yaml", "gripper_plan_phone.yaml"}) {
    const std::string out = test::freshDir(file);
    const RunOutcome oc = run(shipped(file), file, out);
    ASSERT_TRUE(oc.ok) << file << ": " << oc.reason;
    EXPECT_GE(oc.metric("force_closure_grasps"), 1) << file;
    EXPECT_GT(oc.metric("best_epsilon"), 0) << file;
    const auto rows = test::csvRows(out + "/grasps.csv");
    ASSERT_FALSE(rows.empty());
    EXPECT_EQ(rows.front().at("force_closure"), "1") << file;
    checkBestGraspIsLegal(file, out);
    // the dynamics holds the best planned grasp, run at the planned pose
    EXPECT_EQ(oc.metric("executed_grasps"), 3) << file;
    EXPECT_EQ(rows.front().at("executed_status"), "ok") << file;
    EXPECT_EQ(rows.front().at("held"), "1") << file;
    EXPECT_GT(oc.metric("best_executed_epsilon"), 0) << file;
    checkExecutedPose(out + "/execute/rank_1", rows.front());
    std::printf("%s: rank 1 planned eps %s (%s contacts), executed eps %s (%s contacts)\n", file,
                rows.front().at("epsilon").c_str(), rows.front().at("num_contacts").c_str(),
                rows.front().at("executed_epsilon").c_str(), rows.front().at("executed_contacts").c_str());
  }
}

// The shipped mug grasp as an execute config (absolute URDF path), edited, written to
// dir/exec.yaml; returns its path.
static std::string writeExecConfig(const std::string& dir, const std::function<void(YAML::Node&)>& edit) {
  YAML::Node exec = readConfigYaml(test::shippedConfig("barrett_grasp_cylinder.yaml"));
  exec["hand"]["urdf"] = test::urdf("barrett_bh8.urdf");
  edit(exec);
  YAML::Emitter em;
  em << exec;
  return test::writeText(dir + "/exec.yaml", em.c_str());
}

TEST(PlanKind, AFrictionlessExecutionOfAMugGraspIsFlaggedNotHeld) {
  // a frictionless grasp of a cylinder is never force closure: every normal
  // meets the axis, so no contact resists a torque about it
  const std::string dir = test::freshDir("frictionless");
  const std::string exec_file = writeExecConfig(dir, [](YAML::Node& e) { e["grasp"]["friction"] = "object"; });
  YAML::Node root = shipped("barrett_plan_mug.yaml");
  root["plan"]["steps"] = 300;
  root["plan"]["restarts"] = 1;
  root["plan"]["mu"] = 1.0;          // the plan's virtual contacts
  root["objects"][0]["mu"] = 0.0;    // the execution (grasp.friction: object)
  root["plan"]["execute"]["grasps"] = 1;
  root["plan"]["execute"]["config"] = exec_file;
  const RunOutcome oc = run(root, "barrett_plan_mug.yaml", dir + "/plan");
  ASSERT_TRUE(oc.ok) << oc.reason;
  const auto rows = test::csvRows(dir + "/plan/grasps.csv");
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.front().at("executed_status"), "ok");
  EXPECT_EQ(rows.front().at("executed_force_closure"), "0");
  EXPECT_EQ(rows.front().at("held"), "0");
  EXPECT_EQ(oc.metric("held_grasps"), 0);
  EXPECT_NE(oc.verdict.find("holds 0 of the top 1"), std::string::npos) << oc.verdict;
  EXPECT_EQ(rows.at(1).at("executed_status"), "not_executed");
  // the figures script reads this folder, and names a missing one
  const std::string py = "/usr/bin/python3 " + std::string(HANDSIM_SOURCE_DIR) + "/plots/plan_figures.py ";
  ASSERT_EQ(std::system((py + dir + "/plan > /dev/null").c_str()), 0);
  for (const char* f : {"plan_energy.png", "plan_grasps.png"}) EXPECT_TRUE(std::filesystem::exists(dir + "/plan/" + f)) << f;
  EXPECT_NE(std::system((py + dir + "/no_such_plan 2> /dev/null").c_str()), 0);
}

TEST(PlanKind, BadEigengraspsAreRefusedNamingTheKey) {
  YAML::Node root = shipped("barrett_plan_mug.yaml");
  root["plan"]["eigengrasps"][0]["direction"] = YAML::Load("{no_such_joint: 1}");
  try {
    run(root, "barrett_plan_mug.yaml", test::freshDir("bad"));
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("plan.eigengrasps.0.direction"), std::string::npos) << e.what();
  }
  root = shipped("barrett_plan_mug.yaml");
  root["plan"]["eigengrasps"][1]["lo"] = 3;
  try {
    run(root, "barrett_plan_mug.yaml", test::freshDir("bad2"));
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("plan.eigengrasps.1.lo"), std::string::npos) << e.what();
  }
}

namespace {

// The ConfigError of running `root`, or "" when it ran.
std::string refusal(const YAML::Node& root) {
  try {
    run(root, "barrett_plan_mug.yaml", test::freshDir("refused"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(PlanKind, BadSearchSpaceObjectsAndExecuteConfigsAreRefusedNamingTheKey) {
  struct Case {
    const char* what;
    std::function<void(YAML::Node&)> edit;
    const char* key;
  };
  const std::string grasp_cfg = test::shippedConfig("barrett_grasp_cylinder.yaml");
  const std::string traj_cfg = test::shippedConfig("barrett_paper_joint.yaml");
  const std::string gripper_cfg = test::shippedConfig("gripper_grasp_phone.yaml");
  const std::vector<Case> cases{
      {"lo above hi", [](YAML::Node& r) { r["plan"]["position_lo_mm"][1] = 200; }, "plan.position_lo_mm"},
      {"no eigengrasp", [](YAML::Node& r) { r["plan"]["eigengrasps"] = YAML::Load("[]"); }, "plan.eigengrasps"},
      {"a half space", [](YAML::Node& r) { r["objects"][0] = YAML::Load("{name: wall, shape: half_space, normal: [1, 0, 0]}"); },
       "objects.0.shape"},
      {"two objects",
       [](YAML::Node& r) {
         YAML::Node o = YAML::Clone(r["objects"][0]);
         o["name"] = "second_mug";
         r["objects"].push_back(o);
       },
       "objects: kind plan: exactly one object"},
      {"an unknown link", [](YAML::Node& r) { r["contact_points"]["links"] = YAML::Load("[no_such_link]"); },
       "contact_points: contact points: no link 'no_such_link'"},
      {"execute without config", [](YAML::Node& r) { r["plan"]["execute"] = YAML::Load("{grasps: 2}"); }, "plan.execute.config"},
      {"execute a trajectory config", [&](YAML::Node& r) { r["plan"]["execute"]["config"] = traj_cfg; }, "plan.execute.config"},
      {"execute another hand", [&](YAML::Node& r) { r["plan"]["execute"]["config"] = gripper_cfg; }, "plan.execute.config"},
      {"execute a missing file", [&](YAML::Node& r) { r["plan"]["execute"]["config"] = grasp_cfg + ".missing"; },
       "plan.execute.config"},
  };
  for (const Case& c : cases) {
    YAML::Node root = shipped("barrett_plan_mug.yaml");
    root["plan"]["steps"] = 10;
    c.edit(root);
    const std::string msg = refusal(root);
    EXPECT_NE(msg.find(c.key), std::string::npos) << c.what << ": " << msg;
    std::printf("%s: %s\n", c.what, msg.c_str());
  }
}

namespace {

// The shipped LEAP plan (the hand-hand contact_model it carries is the execution's,
// not the planner's) with a reduced budget and no executions.
YAML::Node leapPlan(long steps) {
  YAML::Node root = shipped("leap_plan_mug.yaml");
  root.remove("contact_model");
  root["plan"]["steps"] = steps;
  root["plan"]["restarts"] = 1;
  return root;
}

Config parsed(const YAML::Node& root, const std::string& file) { return parseConfig(root, test::shippedConfig(file)); }

}  // namespace

// The planner's pruned paths (per-link bounding spheres against the object's part bounds
// and the links' boxes, the near contacts only, the closing's moved links only, the
// not-force-closure certificate) give the reference's legality, energy and closed grasps,
// the same bits, on random states of the LEAP hand at the decomposed mug and of the
// BarrettHand at its cylinder mug.
TEST(PlanKind, PrunedLegalityEnergyAndClosingEqualTheReference) {
  struct Case {
    std::string file;
    YAML::Node root;
    int states, closings;
  };
  const std::vector<Case> cases{{"leap_plan_mug.yaml", leapPlan(10), 200, 1},
                                {"barrett_plan_mug.yaml", shipped("barrett_plan_mug.yaml"), 400, 3}};
  for (const Case& c : cases) {
    YAML::Node root = YAML::Clone(c.root);
    root["plan"]["execute"]["grasps"] = 0;
    const plan_testing::FastPathComparison r = plan_testing::compareFastPaths(parsed(root, c.file), c.states, 7, c.closings);
    EXPECT_EQ(r.states, c.states) << c.file;
    EXPECT_GT(r.legal_states, 0) << c.file;
    EXPECT_LT(r.legal_states, r.states) << c.file << ": some states must be illegal";
    EXPECT_EQ(r.legality_mismatches, 0) << c.file;
    EXPECT_EQ(r.energy_mismatches, 0) << c.file;
    EXPECT_LE(r.max_energy_difference, 1e-12) << c.file;
    EXPECT_EQ(r.max_energy_difference, 0) << c.file << ": the same bits";
    EXPECT_EQ(r.closed, c.closings) << c.file;
    EXPECT_EQ(r.closing_mismatches, 0) << c.file;
    std::printf("%s: %d states, %d legal, %d closed\n", c.file.c_str(), r.states, r.legal_states, r.closed);
  }
}

// A pre-grasp is backed off against the hand's approach direction: +x_H for LEAP
// (plan.approach_direction, the palm normal), +z_H by default (the BarrettHand); after
// it no contact sphere of the execute config starts inside the mug.
TEST(PlanKind, PreGraspsBackOffAgainstTheApproachDirectionOutOfTheObject) {
  struct Case {
    std::string file;
    YAML::Node root;
    SimTK::Vec3 back_H;
  };
  const std::vector<Case> cases{{"leap_plan_mug.yaml", leapPlan(300), SimTK::Vec3(-1, 0, 0)},
                                {"barrett_plan_mug.yaml", shipped("barrett_plan_mug.yaml"), SimTK::Vec3(0, 0, -1)}};
  for (const Case& c : cases) {
    YAML::Node plan_only = YAML::Clone(c.root);
    plan_only["plan"]["execute"]["grasps"] = 0;
    if (c.file == "barrett_plan_mug.yaml") plan_only["plan"]["steps"] = 1000;
    const std::string out = test::freshDir("pregrasp_" + c.file);
    ASSERT_TRUE(runExperiment(parsed(plan_only, c.file), out).ok) << c.file;
    std::vector<std::vector<double>> states;
    for (const auto& row : test::csvRows(out + "/grasps.csv")) {
      std::vector<double> x;
      for (const char* v : {"tx_m", "ty_m", "tz_m", "axis_theta_rad", "axis_phi_rad", "angle_rad"}) x.push_back(std::stod(row.at(v)));
      states.push_back(x);
    }
    // the amplitudes in the trace's column order (after the six pose variables)
    const auto rows = test::csvRows(out + "/grasps.csv");
    const Config cfg = parsed(c.root, c.file);  // plan.execute: the execute config's contact spheres
    std::vector<std::string> amp;
    for (const YAML::Node& e : cfg.record["plan"]["eigengrasps"]) amp.push_back(e["name"].as<std::string>() + "_amplitude");
    for (size_t i = 0; i < states.size(); ++i)
      for (const std::string& a : amp) states[i].push_back(std::stod(rows[i].at(a)));
    ASSERT_FALSE(states.empty()) << c.file;
    int backed_off = 0;
    for (const plan_testing::PreGrasp& p : plan_testing::preGrasps(cfg, states)) {
      EXPECT_LT((p.displacement_H - p.retreat_m * c.back_H).norm(), 1e-12) << c.file;
      if (p.penetration_before_m > 0) {
        ++backed_off;
        EXPECT_GT(p.retreat_m, 0) << c.file;
      }
      // within the 5 mm retreat every sphere ends outside the mug
      if (p.retreat_m < 5e-3 - 1e-12) EXPECT_LE(p.penetration_after_m, 0) << c.file << ": retreat " << p.retreat_m;
    }
    std::printf("%s: %zu kept states, %d backed off\n", c.file.c_str(), states.size(), backed_off);
    if (c.file == "leap_plan_mug.yaml") EXPECT_GT(backed_off, 0) << "no LEAP pre-grasp needed a retreat: the test shows nothing";
  }
}

namespace handsim {
namespace {

// plan.execute with a grasp config that validates (grasp.validate): each executed grasp
// runs the success test; grasps.csv's `validated` column is each execution's own
// meta.json `success`, validated_grasps counts them and success_rate is that over the
// executed; the search's grasps.partial.csv is gone once grasps.csv is written.
TEST(PlanKind, ExecutedGraspsAreValidatedInTheDynamics) {
  const std::string dir = test::freshDir("validated_plan");
  const std::string exec_file = writeExecConfig(dir, [](YAML::Node& e) {
    e["objects"][0]["mass_kg"] = 0.3;
    e["grasp"]["validate"]["hold_s"] = 0.2;
  });
  YAML::Node root = shipped("barrett_plan_mug.yaml");
  root["plan"]["steps"] = 400;
  root["plan"]["restarts"] = 1;
  root["plan"]["execute"]["grasps"] = 2;
  root["plan"]["execute"]["config"] = exec_file;
  root["objects"][0]["mass_kg"] = 0.3;  // the executions grasp the plan's object
  const RunOutcome oc = run(root, "barrett_plan_mug.yaml", dir + "/plan");
  ASSERT_TRUE(oc.ok) << oc.reason;
  const auto rows = test::csvRows(dir + "/plan/grasps.csv");
  int validated = 0, executed = 0;
  for (size_t r = 0; r < rows.size() && r < 2; ++r) {
    if (rows[r].at("executed_status") != "ok") continue;
    ++executed;
    const auto meta = nlohmann::json::parse(test::slurp(dir + "/plan/execute/rank_" + std::to_string(r + 1) + "/meta.json"));
    const int success = meta["metrics"]["success"].get<int>();
    EXPECT_EQ(std::stoi(rows[r].at("validated")), success) << "rank " << r + 1;
    validated += success;
    EXPECT_TRUE(std::filesystem::exists(dir + "/plan/execute/rank_" + std::to_string(r + 1) + "/validation.csv"));
  }
  ASSERT_GT(executed, 0);
  EXPECT_EQ(oc.metric("validated_grasps"), validated);
  EXPECT_DOUBLE_EQ(oc.metric("success_rate"), static_cast<double>(validated) / oc.metric("executed_grasps"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/plan/grasps.partial.csv"));
  // without grasp.validate in the execute config: no column, no metrics (shipped plans unchanged)
  YAML::Node plain = shipped("barrett_plan_mug.yaml");
  plain["plan"]["steps"] = 100;
  plain["plan"]["restarts"] = 1;
  plain["plan"]["execute"]["grasps"] = 0;
  const RunOutcome op = run(plain, "barrett_plan_mug.yaml", dir + "/plain");
  ASSERT_TRUE(op.ok);
  EXPECT_TRUE(std::isnan(op.metric("validated_grasps")));
  EXPECT_EQ(test::slurp(dir + "/plain/grasps.csv").find("validated"), std::string::npos);
}

}  // namespace
}  // namespace handsim
