// The experiment engine, for every kind (trajectory, grasp, teleop, tendon):
// `handsim sweep` of a shortened config gives summary.csv with the kind's metric
// columns and one row per run; the files are the same byte for byte with
// --jobs 1 and 2; an interrupted grasp sweep resumed, and its shards merged,
// give the uninterrupted summary.csv; a run's meta.json and config.yaml
// reproduce its trajectory.csv; an unknown kind, or a kind's section in another
// kind's config, is refused naming the kinds; the one default contact law is
// linear_clamped. Runs are short: the machinery is tested here, the physics of
// each kind in its own test.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "experiments/config.h"
#include "experiments/metrics.h"
#include "tests/experiments_test_util.h"

using namespace handsim;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::vector<std::string> kKinds{"trajectory", "grasp", "teleop", "tendon"};

std::string shippedFile(const std::string& kind) {
  if (kind == "trajectory") return "stiffness_sweep.yaml";
  if (kind == "grasp") return "barrett_grasp_cylinder.yaml";
  if (kind == "teleop") return "teleop_example.yaml";
  return "jamia_envelope_grasp.yaml";
}

YAML::Node values(std::initializer_list<double> v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (double x : v) n.push_back(x);
  return n;
}

YAML::Node parameter(const std::string& path, std::initializer_list<double> v) {
  YAML::Node p;
  p["path"] = path;
  p["values"] = values(v);
  return p;
}

// The shipped config of `kind`, shortened, its paths absolute (it is written
// elsewhere), contact_model.law left to its default, with a 2-4 run sweep.
YAML::Node sweepTree(const std::string& kind) {
  YAML::Node root = readConfigYaml(test::shippedConfig(shippedFile(kind)));
  root["hand"]["urdf"] = test::urdf(fs::path(root["hand"]["urdf"].as<std::string>()).filename().string());
  if (root["contact_model"]) root["contact_model"].remove("law");
  YAML::Node sweep;
  YAML::Node params(YAML::NodeType::Sequence);
  if (kind == "trajectory") {
    // the stiffness study (no `kind:`: the default kind), 4 of its runs over 0.1 s
    EXPECT_FALSE(root["kind"]);
    root["duration_s"] = 0.1;
    root["sample_interval_s"] = 1e-3;
    YAML::Node ke;
    ke["path"] = "objects.0.stiffness_N_per_m";
    ke["log_range"]["from"] = 1e3;
    ke["log_range"]["to"] = 1e5;
    ke["log_range"]["num"] = 2;
    params.push_back(ke);
    params.push_back(parameter("controller.omega_n_rad_per_s", {20, 40}));
  } else if (kind == "grasp") {
    root["duration_s"] = 0.3;
    root["sample_interval_s"] = 0.01;
    root["grasp"]["friction"] = "object";
    root["objects"][0]["mu"] = 0.8;
    params.push_back(parameter("objects.0.position_mm.1", {30, 25}));
    params.push_back(parameter("objects.0.mu", {0.5, 1.0}));
  } else if (kind == "teleop") {
    root["duration_s"] = 0.3;
    root["teleop"]["recording"] = std::string(HANDSIM_SOURCE_DIR) + "/experiments/data/human_grasp_example.csv";
    params.push_back(parameter("controller.omega_n_rad_per_s", {20, 40}));
  } else {
    root["duration_s"] = 0.2;
    params.push_back(parameter("tendon.tension_N.to", {10, 20}));
  }
  sweep["parameters"] = params;
  root["sweep"] = sweep;
  return root;
}

size_t runsOf(const std::string& kind) { return kind == "trajectory" || kind == "grasp" ? 4 : 2; }

std::vector<std::string> paramsOf(const std::string& kind) {
  if (kind == "trajectory") return {"objects.0.stiffness_N_per_m", "controller.omega_n_rad_per_s"};
  if (kind == "grasp") return {"objects.0.position_mm.1", "objects.0.mu"};
  if (kind == "teleop") return {"controller.omega_n_rad_per_s"};
  return {"tendon.tension_N.to"};
}

// The metric columns of each kind, in order (experiments/kinds/*.h).
std::vector<std::string> metricsOf(const std::string& kind) {
  if (kind == "trajectory") return metricNames();
  if (kind == "grasp")
    return {"force_closure", "epsilon",          "volume",     "min_facet_margin",
            "num_contacts",  "links_in_contact", "breakaways", "first_breakaway_s"};
  if (kind == "teleop")
    return {"frames",
            "flagged_frames",
            "via_points",
            "max_tip_error_at_via_points_m",
            "rms_tip_error_at_via_points_m",
            "max_joint_error_rad",
            "max_feedback_force_N"};
  std::vector<std::string> m{"tension_N"};
  for (const char* f : {"index", "middle", "ring"})
    for (int i = 1; i <= 3; ++i)
      for (const char* c : {"_fn_N", "_r_m"}) m.push_back(std::string(f) + "_phalanx" + std::to_string(i) + c);
  for (const char* c : {"phalanges_in_contact", "max_torque_residual_Nm", "max_joint_speed_rad_per_s", "force_closure",
                        "epsilon", "force_closure_frictionless"})
    m.push_back(c);
  return m;
}

std::string dump(const YAML::Node& n) {
  YAML::Emitter e;
  e << n;
  return std::string(e.c_str()) + "\n";
}

// A folder of this process for files shared by the tests of one kind.
std::string sharedDir(const std::string& name) {
  return testing::TempDir() + "/handsim_engine_" + std::to_string(getpid()) + "/" + name;
}

// Written once per process (not "if absent": a folder left by an earlier process of the
// same pid, e.g. from another checkout, must not be reused).
std::string sweepConfigFile(const std::string& kind) {
  static std::set<std::string> written;
  const std::string path = sharedDir(kind + ".yaml");
  if (written.insert(path).second) test::writeText(path, dump(sweepTree(kind)));
  return path;
}

test::CliResult sweep(const std::string& kind, const std::string& out, const std::string& args,
                      const std::string& env = "") {
  return test::runCli("sweep " + sweepConfigFile(kind) + " --out " + out + " " + args, env);
}

// The uninterrupted sweep of `kind` with --jobs 1 (run once per process).
std::string referenceSweep(const std::string& kind) {
  static std::map<std::string, std::string> done;
  if (done.count(kind)) return done[kind];
  const std::string out = sharedDir(kind + "_j1");
  fs::remove_all(out);
  const test::CliResult r = sweep(kind, out, "--jobs 1");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find(std::to_string(runsOf(kind)) + " ran, 0 skipped (complete), 0 failed"), std::string::npos)
      << r.out;
  done[kind] = out;
  return out;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
  if (!line.empty() && line.back() == ',') f.push_back("");
  return f;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> l;
  std::stringstream ss(text);
  for (std::string s; std::getline(ss, s);) l.push_back(s);
  return l;
}

std::vector<std::string> runIds(const std::string& sweep_dir) {
  std::vector<std::string> ids;
  for (const auto& e : fs::directory_iterator(sweep_dir + "/runs")) ids.push_back(e.path().filename().string());
  std::sort(ids.begin(), ids.end());
  return ids;
}

nlohmann::ordered_json metaOf(const std::string& run_dir) { return nlohmann::ordered_json::parse(test::slurp(run_dir + "/meta.json")); }

// Every file a run wrote (meta.json's "files": trajectory.csv and the kind's) is the same in both run folders.
void expectSameRunFiles(const std::string& a, const std::string& b, const std::string& what) {
  const auto ma = metaOf(a);
  ASSERT_TRUE(ma["files"].is_object()) << a;
  EXPECT_FALSE(ma["files"].empty());
  for (const auto& [name, written] : ma["files"].items()) {
    const std::string f = written.get<std::string>();
    ASSERT_TRUE(fs::exists(b + "/" + f)) << what << ": " << b << "/" << f;
    EXPECT_TRUE(test::slurp(a + "/" + f) == test::slurp(b + "/" + f)) << what << ": " << f << " differs (" << a << ", "
                                                                       << b << ")";
  }
}

class KindSweep : public testing::TestWithParam<std::string> {};

TEST_P(KindSweep, SummaryHasTheKindsMetricColumnsAndOneRowPerRun) {
  const std::string kind = GetParam();
  const std::string dir = referenceSweep(kind);
  const std::vector<std::string> l = lines(test::slurp(dir + "/summary.csv"));
  ASSERT_EQ(l.size(), runsOf(kind) + 1) << test::slurp(dir + "/summary.csv");
  std::vector<std::string> expect{"run_index", "run_id"};
  for (const auto& p : paramsOf(kind)) expect.push_back(p);
  expect.push_back("status");
  expect.push_back("t_end_s");
  for (const auto& m : metricsOf(kind)) expect.push_back(m);
  expect.push_back("reason");
  EXPECT_EQ(split(l[0]), expect) << l[0];
  const size_t status_col = 2 + paramsOf(kind).size();
  std::set<std::string> ids;
  for (size_t i = 1; i < l.size(); ++i) {
    const std::vector<std::string> row = split(l[i]);
    ASSERT_EQ(row.size(), expect.size()) << l[i];
    EXPECT_EQ(row[0], std::to_string(i - 1));
    EXPECT_EQ(row[status_col], "ok") << l[i];
    EXPECT_EQ(row.back(), "") << l[i];
    ids.insert(row[1]);
    const auto meta = metaOf(dir + "/runs/" + row[1]);
    EXPECT_EQ(meta["kind"], kind);
    EXPECT_EQ(meta["status"], "ok");
    // the run's metrics are the kind's, in order
    std::vector<std::string> names;
    for (const auto& [k, v] : meta["metrics"].items()) names.push_back(k);
    EXPECT_EQ(names, metricsOf(kind));
    if (kind == "tendon") {
      // the swept tension reached its own section: T(0.2 s) = to × 0.2 / 0.5 on the 0.5 s ramp
      const double to = std::stod(row[2]);
      EXPECT_DOUBLE_EQ(meta["metrics"]["tension_N"].get<double>(), to * 0.2 / 0.5) << l[i];
      EXPECT_DOUBLE_EQ(meta["config"]["tendon"]["tension_N"]["to"].get<double>(), to);
    }
  }
  EXPECT_EQ(ids.size(), runsOf(kind));
  EXPECT_EQ(runIds(dir).size(), runsOf(kind));
  std::cout << "[ engine ] " << kind << " summary.csv:\n" << test::slurp(dir + "/summary.csv");
}

TEST_P(KindSweep, SameFilesWithOneOrTwoJobs) {
  const std::string kind = GetParam();
  const std::string j1 = referenceSweep(kind);
  const std::string j2 = test::freshDir(kind + "_j2");
  const test::CliResult r = sweep(kind, j2, "--jobs 2");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(test::slurp(j1 + "/summary.csv") == test::slurp(j2 + "/summary.csv"))
      << test::slurp(j1 + "/summary.csv") << "vs\n"
      << test::slurp(j2 + "/summary.csv");
  EXPECT_EQ(test::slurp(j1 + "/sweep.json"), test::slurp(j2 + "/sweep.json"));
  ASSERT_EQ(runIds(j1), runIds(j2));
  for (const std::string& id : runIds(j1)) {
    EXPECT_TRUE(test::slurp(j1 + "/runs/" + id + "/trajectory.csv") == test::slurp(j2 + "/runs/" + id + "/trajectory.csv"))
        << id;
    expectSameRunFiles(j1 + "/runs/" + id, j2 + "/runs/" + id, "--jobs 1 vs 2");
    auto a = metaOf(j1 + "/runs/" + id), b = metaOf(j2 + "/runs/" + id);
    a.erase("wall_time_s");
    b.erase("wall_time_s");
    EXPECT_EQ(a, b) << id;
  }
}

TEST_P(KindSweep, MetaJsonAndConfigYamlReproduceTheRun) {
  const std::string kind = GetParam();
  const std::string j1 = referenceSweep(kind);
  const std::string run = j1 + "/runs/" + runIds(j1).back();
  for (const char* from : {"meta.json", "config.yaml"}) {
    const std::string out = test::freshDir(std::string(from));
    const test::CliResult r = test::runCli("run " + run + "/" + from + " --out " + out);
    ASSERT_EQ(r.status, 0) << from << ": " << r.out;
    EXPECT_NE(r.out.find("run: " + kind + " ok"), std::string::npos) << r.out;
    EXPECT_TRUE(test::slurp(run + "/trajectory.csv") == test::slurp(out + "/trajectory.csv")) << from;
    expectSameRunFiles(run, out, from);
    // the resolved config is a fixed point
    EXPECT_EQ(metaOf(out)["config"], metaOf(run)["config"]) << from;
    EXPECT_EQ(metaOf(out)["metrics"], metaOf(run)["metrics"]) << from;
  }
}

TEST_P(KindSweep, TheOneDefaultContactLawIsLinearClamped) {
  const std::string kind = GetParam();
  const std::string j1 = referenceSweep(kind);
  for (const std::string& id : runIds(j1)) {
    const auto meta = metaOf(j1 + "/runs/" + id);
    ASSERT_TRUE(meta["config"].contains("contact_model")) << kind << " " << id;
    EXPECT_EQ(meta["config"]["contact_model"]["law"], "linear_clamped") << kind << " " << id;
  }
  // and from a config that never mentions the contact model
  YAML::Node root = readConfigYaml(test::shippedConfig(shippedFile(kind)));
  root.remove("contact_model");
  root.remove("sweep");
  const Config cfg = parseConfig(root, test::shippedConfig(shippedFile(kind)));
  EXPECT_EQ(cfg.contact_model.law, "linear_clamped");
  EXPECT_EQ(cfg.record["contact_model"]["law"].as<std::string>(), "linear_clamped");
}

INSTANTIATE_TEST_SUITE_P(EveryKind, KindSweep, testing::ValuesIn(kKinds),
                         [](const testing::TestParamInfo<std::string>& i) { return i.param; });

TEST(GraspSweep, InterruptedAndResumedGivesTheUninterruptedSummary) {
  const std::string full = referenceSweep("grasp");
  const std::string dir = test::freshDir("k");
  // the test hook ends the process abruptly after 1 finished run, as a kill would
  const test::CliResult killed = sweep("grasp", dir, "--jobs 1", "HANDSIM_TEST_EXIT_AFTER_RUNS=1");
  EXPECT_EQ(killed.status, 75) << killed.out;
  EXPECT_FALSE(fs::exists(dir + "/summary.csv"));
  size_t finished = 0;
  for (const auto& e : fs::directory_iterator(dir + "/runs"))
    if (fs::exists(e.path() / "meta.json")) ++finished;
  EXPECT_EQ(finished, 1u);
  const test::CliResult resumed = sweep("grasp", dir, "--jobs 2 --resume");
  ASSERT_EQ(resumed.status, 0) << resumed.out;
  EXPECT_NE(resumed.out.find("3 ran, 1 skipped"), std::string::npos) << resumed.out;
  EXPECT_TRUE(test::slurp(dir + "/summary.csv") == test::slurp(full + "/summary.csv"))
      << test::slurp(dir + "/summary.csv") << "vs\n"
      << test::slurp(full + "/summary.csv");
  for (const std::string& id : runIds(full)) expectSameRunFiles(full + "/runs/" + id, dir + "/runs/" + id, "resumed");
  EXPECT_EQ(runIds(dir), runIds(full));  // no temp dir left
}

TEST(GraspSweep, ShardsMergedGiveTheUnshardedSummary) {
  const std::string full = referenceSweep("grasp");
  const std::string dir = test::freshDir("s");
  for (int i = 0; i < 2; ++i) {
    const test::CliResult r = sweep("grasp", dir + "/shard" + std::to_string(i), "--jobs 1 --shard " + std::to_string(i) + "/2");
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("2 of 4 runs selected, 2 ran"), std::string::npos) << r.out;
  }
  const test::CliResult m = test::runCli("merge " + dir + "/shard0 " + dir + "/shard1 --out " + dir + "/merged");
  ASSERT_EQ(m.status, 0) << m.out;
  EXPECT_TRUE(test::slurp(dir + "/merged/summary.csv") == test::slurp(full + "/summary.csv"))
      << test::slurp(dir + "/merged/summary.csv") << "vs\n"
      << test::slurp(full + "/summary.csv");
  // one shard alone is incomplete: merge says so (exit 4)
  const test::CliResult one = test::runCli("merge " + dir + "/shard0 --out " + dir + "/one");
  EXPECT_EQ(one.status, 4) << one.out;
  EXPECT_NE(one.out.find("2 runs missing"), std::string::npos) << one.out;
}

TEST(ExperimentEngineConfig, UnknownKindIsRefusedListingTheKinds) {
  const std::string dir = test::freshDir("u");
  const std::string cfg = test::writeText(dir + "/gripper.yaml", "kind: gripper\nhand:\n  urdf: " +
                                                                     test::urdf("planar_finger.urdf") + "\n");
  const std::string expect = "gripper.yaml:1: kind: 'gripper' is not one of: trajectory, grasp, teleop, tendon";
  const test::CliResult r = test::runCli("run " + cfg + " --out " + dir + "/out");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find(expect), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir + "/out"));
  test::writeText(cfg, test::slurp(cfg) + "sweep:\n  parameters:\n    - path: duration_s\n      values: [0.1, 0.2]\n");
  const test::CliResult s = test::runCli("sweep " + cfg + " --out " + dir + "/sweep_out");
  EXPECT_EQ(s.status, 1) << s.out;
  EXPECT_NE(s.out.find(expect), std::string::npos) << s.out;
  EXPECT_FALSE(fs::exists(dir + "/sweep_out"));
}

TEST(ExperimentEngineConfig, AKindsSectionInAnotherKindsConfigIsRefusedNamingTheKind) {
  for (const std::string& kind : kKinds) {
    const std::string file = test::shippedConfig(shippedFile(kind));
    for (const std::string& other : kKinds) {
      if (other == kind) continue;
      YAML::Node root = readConfigYaml(file);
      root[other] = YAML::Node(YAML::NodeType::Map);
      std::string e = "no error";
      try {
        parseConfig(root, file);
      } catch (const ConfigError& x) {
        e = x.what();
      }
      EXPECT_NE(e.find(other + ": not used by kind '" + kind + "'"), std::string::npos) << kind << " + " << other << ": " << e;
    }
  }
  // through the CLI, naming file:line
  const std::string dir = test::freshDir("x");
  const std::string text = test::slurp(test::shippedConfig("barrett_grasp_cylinder.yaml"));
  const size_t line = lines(text).size() + 1;
  const std::string cfg = test::writeText(dir + "/grasp_with_tendon.yaml", text + "tendon:\n  fingers: [index]\n");
  const test::CliResult r = test::runCli("run " + cfg + " --out " + dir + "/out");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("grasp_with_tendon.yaml:" + std::to_string(line) + ": tendon: not used by kind 'grasp'"),
            std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

}  // namespace
