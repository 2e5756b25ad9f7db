// `handsim sweep` / `merge`: determinism across --jobs, kill + --resume, shards
// merged equal the unsharded summary, failed runs listed, huge sweeps refused, a bad
// last run refused before the first runs, sweep.json as the whole-tree dump.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "experiments/sweep_driver.h"
#include "tests/experiments_test_util.h"

using namespace handsim;
namespace fs = std::filesystem;

namespace {

// 3 stiffnesses x 2 gravities (one absurd: that run fails) = 6 short contact runs.
std::string sweepConfig(const std::string& dir, const std::string& extra_values = "") {
  return test::writeText(dir + "/sweep.yaml", "hand:\n  urdf: " + test::urdf("planar_finger.urdf") + R"(
  gravity_m_per_s2: [0, 0, -9.80665]
initial:
  q_deg: {j1: 45, j2: 60}
controller:
  kind: joint_ct
  omega_n_rad_per_s: 40
  time_constant_s: 0.02
  targets_deg: {j1: 15, j2: 30}
objects:
  - name: wall
    position_mm: [62, 0, 0]
    normal: [-1, 0, 0]
    stiffness_N_per_m: 1.0e5
    damping_N_s_per_m: 20
contacts:
  - link: tip
integrator: {name: cvode, accuracy: 1.0e-5}
duration_s: 0.08
sample_interval_s: 0.001
sweep:
  parameters:
    - path: objects.0.stiffness_N_per_m
      log_range: {from: 1.0e3, to: 1.0e5, num: 3)" + extra_values + R"(}
    - path: hand.gravity_m_per_s2.2
      values: [-9.80665, -1.0e300]
)");
}

std::string summaryOf(const std::string& dir) { return test::slurp(dir + "/summary.csv"); }

size_t lines(const std::string& s) { return std::count(s.begin(), s.end(), '\n'); }

}  // namespace

TEST(ExperimentsSweep, SameFilesWhateverTheNumberOfJobs) {
  const std::string dir = test::freshDir("w");
  const std::string cfg = sweepConfig(dir);
  SweepOptions o1, o2;
  o1.out_dir = dir + "/j1";
  o1.jobs = 1;
  o2.out_dir = dir + "/j2";
  o2.jobs = 2;
  const SweepReport r1 = runSweep(cfg, o1);
  runSweep(cfg, o2);
  EXPECT_EQ(r1.total, 6u);
  EXPECT_EQ(r1.failed, 3u);  // the absurd-gravity runs, listed, not fatal
  const std::string s1 = summaryOf(o1.out_dir);
  EXPECT_EQ(s1, summaryOf(o2.out_dir));
  EXPECT_EQ(lines(s1), 7u);
  EXPECT_NE(s1.find(",failed,"), std::string::npos);
  EXPECT_NE(s1.find(",ok,"), std::string::npos);
  EXPECT_EQ(test::slurp(o1.out_dir + "/sweep.json"), test::slurp(o2.out_dir + "/sweep.json"));
  for (const auto& e : fs::directory_iterator(o1.out_dir + "/runs")) {
    const std::string id = e.path().filename().string();
    for (const char* f : {"trajectory.csv", "trajectory.partial.csv"}) {
      const fs::path a = e.path() / f, b = fs::path(o2.out_dir) / "runs" / id / f;
      EXPECT_EQ(fs::exists(a), fs::exists(b)) << id << "/" << f;
      if (fs::exists(a)) {
        EXPECT_EQ(test::slurp(a.string()), test::slurp(b.string())) << id << "/" << f;
      }
    }
    // meta.json differs only in wall_time_s
    auto ma = nlohmann::json::parse(test::slurp((e.path() / "meta.json").string()));
    auto mb = nlohmann::json::parse(test::slurp(o2.out_dir + "/runs/" + id + "/meta.json"));
    ma.erase("wall_time_s");
    mb.erase("wall_time_s");
    EXPECT_EQ(ma, mb) << id;
  }
}

TEST(ExperimentsSweep, KilledSweepResumesToTheSameSummary) {
  const std::string dir = test::freshDir("k");
  const std::string cfg = sweepConfig(dir);
  SweepOptions full;
  full.out_dir = dir + "/full";
  full.jobs = 2;
  runSweep(cfg, full);
  // the test hook ends the process abruptly after 2 finished runs, as a kill would
  const test::CliResult killed =
      test::runCli("sweep " + cfg + " --out " + dir + "/k --jobs 1", "HANDSIM_TEST_EXIT_AFTER_RUNS=2");
  EXPECT_EQ(killed.status, 75) << killed.out;
  EXPECT_FALSE(fs::exists(dir + "/k/summary.csv"));
  size_t finished = 0;
  for (const auto& e : fs::directory_iterator(dir + "/k/runs"))
    if (fs::exists(e.path() / "meta.json")) ++finished;
  EXPECT_EQ(finished, 2u);
  const test::CliResult resumed = test::runCli("sweep " + cfg + " --out " + dir + "/k --jobs 2 --resume");
  ASSERT_EQ(resumed.status, 0) << resumed.out;
  EXPECT_NE(resumed.out.find("4 ran, 2 skipped"), std::string::npos) << resumed.out;
  EXPECT_EQ(summaryOf(dir + "/k"), summaryOf(full.out_dir));
}

TEST(ExperimentsSweep, ShardsMergedEqualTheUnshardedSummary) {
  const std::string dir = test::freshDir("s");
  const std::string cfg = sweepConfig(dir);
  SweepOptions full;
  full.out_dir = dir + "/full";
  runSweep(cfg, full);
  for (int i = 0; i < 3; ++i) {
    SweepOptions o;
    o.out_dir = dir + "/shard" + std::to_string(i);
    o.shard = Shard{i, 3};
    const SweepReport r = runSweep(cfg, o);
    EXPECT_EQ(r.selected, 2u);
  }
  EXPECT_EQ(mergeSweeps({dir + "/shard0", dir + "/shard1", dir + "/shard2"}, dir + "/merged"), 0u);
  EXPECT_EQ(summaryOf(dir + "/merged"), summaryOf(full.out_dir));
  // an incomplete set reports what is missing
  EXPECT_EQ(mergeSweeps({dir + "/shard0"}, dir + "/partial"), 4u);
  // another sweep is not mixed into an existing sweep's folder
  const std::string other = test::freshDir("other");
  std::string text = test::slurp(cfg);
  text.replace(text.find("num: 3"), 6, "num: 2");
  SweepOptions oo;
  oo.out_dir = dir + "/shard0";
  EXPECT_THROW(runSweep(test::writeText(other + "/sweep.yaml", text), oo), ConfigError);
}

TEST(ExperimentsSweep, BadSweepInputIsRefusedBeforeWriting) {
  const std::string dir = test::freshDir("b");
  // a typo inside a range spec
  SweepOptions typo;
  typo.out_dir = dir + "/out";
  EXPECT_THROW(runSweep(sweepConfig(dir, ", nmu: 2"), typo), ConfigError);
  EXPECT_FALSE(fs::exists(dir + "/out"));
  // a million-run sweep needs --yes; the message gives the estimated output size
  const std::string big = test::writeText(dir + "/big.yaml", "hand:\n  urdf: " + test::urdf("planar_finger.urdf") +
                                                                 "\nsweep:\n  parameters:\n    - path: duration_s\n"
                                                                 "      range: {from: 1, to: 2, num: 1000000}\n");
  try {
    SweepOptions o;
    o.out_dir = dir + "/big_out";
    runSweep(big, o);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--yes"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("GB"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir + "/big_out"));
  const test::CliResult shard = test::runCli("sweep " + sweepConfig(dir) + " --out " + dir + "/o --shard 3/3");
  EXPECT_EQ(shard.status, 1);
  EXPECT_NE(shard.out.find("3/3"), std::string::npos) << shard.out;
}

// Every run is validated before the first starts, though no run's config is kept: a bad
// last run is refused (naming it) before anything is written.
TEST(ExperimentsSweep, BadLastRunIsRefusedBeforeTheFirstRuns) {
  const std::string dir = test::freshDir("last");
  std::string text = test::slurp(sweepConfig(dir));
  text = text.substr(0, text.find("sweep:")) +
         "sweep:\n  parameters:\n    - path: integrator.accuracy\n      values: [1.0e-5, 1.0e-6, -1]\n";
  const std::string cfg = test::writeText(dir + "/last.yaml", text);
  SweepOptions o;
  o.out_dir = dir + "/out";
  try {
    runSweep(cfg, o);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("(in sweep run 2)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("integrator.accuracy"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(o.out_dir));
}

// sweep.json, written one run at a time, is byte for byte ordered_json::dump(2) of the
// whole sweep; a sweep.json listing the same runs from another config path (a shard
// on another node's mount) is accepted, one listing other runs is not.
TEST(ExperimentsSweep, SweepJsonIsTheWholeDumpAndIsComparedByItsRuns) {
  const std::string dir = test::freshDir("json");
  const std::string cfg = sweepConfig(dir);
  SweepOptions o;
  o.out_dir = dir + "/out";
  o.shard = Shard{0, 6};  // one run is enough: sweep.json lists all six
  runSweep(cfg, o);
  nlohmann::ordered_json expected;
  expected["config"] = fs::weakly_canonical(cfg).string();
  expected["mode"] = "product";
  expected["parameters"] = {"objects.0.stiffness_N_per_m", "hand.gravity_m_per_s2.2"};
  expected["total_runs"] = 6;
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  const std::vector<std::string> stiffness = {"1000", "10000", "100000"}, gravity = {"-9.80665", "-1.0e300"};
  for (int k = 0; k < 6; ++k) {
    const std::vector<std::pair<std::string, std::string>> params = {
        {"objects.0.stiffness_N_per_m", stiffness[k / 2]}, {"hand.gravity_m_per_s2.2", gravity[k % 2]}};
    nlohmann::ordered_json run;
    run["index"] = k;
    run["id"] = runId(params);
    run["values"] = {params[0].second, params[1].second};
    runs.push_back(run);
  }
  expected["runs"] = runs;
  const std::string written = test::slurp(o.out_dir + "/sweep.json");
  EXPECT_EQ(written, expected.dump(2) + "\n");
  // the same runs under another config path: accepted (shard 1 runs into the same folder)
  std::string moved = written;
  moved.replace(moved.find(expected["config"].get<std::string>()), expected["config"].get<std::string>().size(), "/elsewhere/sweep.yaml");
  test::writeText(o.out_dir + "/sweep.json", moved);
  o.shard = Shard{1, 6};
  EXPECT_EQ(runSweep(cfg, o).ran, 1u);
  // a run missing, or one value changed: another sweep
  for (const std::string& edit : {std::string("drop"), std::string("value")}) {
    nlohmann::ordered_json other = expected;
    if (edit == "drop") other["runs"].erase(other["runs"].size() - 1);
    else other["runs"][3]["values"][0] = "10001";
    test::writeText(o.out_dir + "/sweep.json", other.dump(2) + "\n");
    EXPECT_THROW(runSweep(cfg, o), ConfigError) << edit;
  }
}
