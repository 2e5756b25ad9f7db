// Faults of the environment, injected: a write that fails with ENOSPC (the
// HANDSIM_TEST_FAIL_WRITE hook: the N-th write to a file of that name lands half
// its data, then fails, as a filling disk does), a run that throws inside a sweep,
// a stop signal. Checked: nothing incomplete under a final name, no temp file
// left, meta.json saying why, the exit code and message, --resume completing.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "experiments/atomic_file.h"
#include "experiments/config.h"
#include "experiments/runner.h"
#include "experiments/stop_signal.h"
#include "experiments/sweep_driver.h"
#include "tests/experiments_test_util.h"

using namespace handsim;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A falling planar finger sampled every 0.2 ms: ~5000 rows, several 64 KiB writes.
std::string fallingFinger(const std::string& dir, const std::string& extra = "") {
  return test::writeText(dir + "/falling.yaml", "hand:\n  urdf: " + test::urdf("planar_finger.urdf") +
                                                    "\ninitial:\n  q_deg: {j1: 10, j2: 20}\n"
                                                    "controller:\n  kind: none\n"
                                                    "integrator: {name: rk-merson, accuracy: 1.0e-6}\n"
                                                    "duration_s: 1\nsample_interval_s: 0.0002\n" + extra);
}

// Six short runs of a planar finger against a wall (cvode), one per stiffness.
std::string sweepConfig(const std::string& dir) {
  return test::writeText(dir + "/sweep.yaml", "hand:\n  urdf: " + test::urdf("planar_finger.urdf") + R"(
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
      log_range: {from: 1.0e3, to: 1.0e5, num: 6}
)");
}

// Every file name under `dir` (recursively) that is a temp name.
std::vector<std::string> tempFiles(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.find(".tmp.") != std::string::npos || n.find(".csv.partial") != std::string::npos) out.push_back(n);
  }
  return out;
}

json readJson(const std::string& path) { return json::parse(test::slurp(path)); }

// Disables the write-failure hook and the stop flag after each test.
class FaultInjection : public testing::Test {
 protected:
  void TearDown() override {
    setWriteFailureForTest("");
    setStopSignalForTest(0);
  }
};

}  // namespace

TEST_F(FaultInjection, FullDiskDuringTheTrajectoryKeepsAPrefixAsPartialAndMetaSaysWhy) {
  const std::string dir = test::freshDir("t");
  const std::string cfg = fallingFinger(dir);
  ASSERT_TRUE(runExperiment(loadConfig(cfg), dir + "/ref").ok);
  const std::string ref = test::slurp(dir + "/ref/trajectory.csv");
  ASSERT_GT(ref.size(), 3u << 16) << "the trajectory must take several writes";

  setWriteFailureForTest("trajectory.csv:2");
  const std::string out = dir + "/out";
  try {
    runExperiment(loadConfig(cfg), out);
    FAIL() << "no OutputError";
  } catch (const OutputError& e) {
    EXPECT_EQ(e.reasonInFolder(), "trajectory.csv: write failed (No space left on device)");
    EXPECT_EQ(e.err, ENOSPC);
  }
  EXPECT_FALSE(fs::exists(out + "/trajectory.csv"));
  EXPECT_TRUE(tempFiles(out).empty());
  // what landed (one whole write and half of the next) is a strict prefix of the real trajectory
  const std::string partial = test::slurp(out + "/trajectory.partial.csv");
  EXPECT_GT(partial.size(), 1u << 16);
  EXPECT_LT(partial.size(), ref.size());
  EXPECT_EQ(ref.compare(0, partial.size(), partial), 0);
  const json meta = readJson(out + "/meta.json");
  EXPECT_EQ(meta["status"], "failed");
  EXPECT_EQ(meta["reason"], "trajectory.csv: write failed (No space left on device)");
  EXPECT_EQ(meta["trajectory"], "trajectory.partial.csv");
  EXPECT_EQ(meta["trajectory_complete"], false);
  EXPECT_GT(meta["t_end_s"].get<double>(), 0.0);
  EXPECT_LT(meta["t_end_s"].get<double>(), 1.0);
  EXPECT_FALSE(fs::exists(out + "/config.yaml"));
}

TEST_F(FaultInjection, FullDiskAtMetaJsonLeavesNoMetaJsonAndTheCliExits5) {
  const std::string dir = test::freshDir("m");
  const std::string cfg = fallingFinger(dir);
  // every meta.json write fails: the run's and the failure record's
  const test::CliResult r = test::runCli("run " + cfg + " --out " + dir + "/out", "HANDSIM_TEST_FAIL_WRITE=meta.json:1+");
  EXPECT_EQ(r.status, 5) << r.out;
  EXPECT_NE(r.out.find("/out/meta.json: write failed (No space left on device)"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir + "/out/meta.json"));
  EXPECT_TRUE(fs::exists(dir + "/out/meta.partial.json"));
  EXPECT_TRUE(tempFiles(dir + "/out").empty());
  // only the first meta.json write fails: the failure is recorded in the second
  const test::CliResult r2 = test::runCli("run " + cfg + " --out " + dir + "/out2", "HANDSIM_TEST_FAIL_WRITE=meta.json:1");
  EXPECT_EQ(r2.status, 5) << r2.out;
  const json meta = readJson(dir + "/out2/meta.json");
  EXPECT_EQ(meta["status"], "failed");
  EXPECT_EQ(meta["reason"], "meta.json: write failed (No space left on device)");
  EXPECT_EQ(meta["trajectory_complete"], true);
  // the trajectory was complete before meta.json, so it keeps its name: it is whole
  const std::string traj = test::slurp(dir + "/out2/trajectory.csv");
  EXPECT_EQ(static_cast<size_t>(std::count(traj.begin(), traj.end(), '\n')), meta["samples"].get<size_t>() + 1);
  EXPECT_GT(meta["samples"].get<size_t>(), 4000u);
  EXPECT_TRUE(test::slurp(dir + "/out/trajectory.csv") == traj);
}

TEST_F(FaultInjection, FullDiskThroughHandsimRunExits5WithTheFileNamed) {
  const std::string dir = test::freshDir("c");
  const test::CliResult r =
      test::runCli("run " + fallingFinger(dir) + " --out " + dir + "/out", "HANDSIM_TEST_FAIL_WRITE=trajectory.csv:3+");
  EXPECT_EQ(r.status, 5) << r.out;
  EXPECT_NE(r.out.find("handsim: error: " + dir + "/out/trajectory.csv: write failed (No space left on device)"),
            std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(dir + "/out/trajectory.csv"));
  EXPECT_TRUE(fs::exists(dir + "/out/trajectory.partial.csv"));
  EXPECT_EQ(readJson(dir + "/out/meta.json")["status"], "failed");
}

TEST_F(FaultInjection, FullDiskAtAGraspKindFileKeepsItAsPartial) {
  const std::string dir = test::freshDir("g");
  const std::string shipped = test::shippedConfig("barrett_grasp_cylinder.yaml");
  YAML::Node root = readConfigYaml(shipped);
  root["duration_s"] = 0.05;
  const Config cfg = parseConfig(root, shipped);
  ASSERT_TRUE(runExperiment(cfg, dir + "/ref").ok);
  const std::string ref = test::slurp(dir + "/ref/grasp.csv");
  ASSERT_FALSE(ref.empty());
  setWriteFailureForTest("grasp.csv:1");
  EXPECT_THROW(runExperiment(cfg, dir + "/out"), OutputError);
  EXPECT_FALSE(fs::exists(dir + "/out/grasp.csv"));
  const std::string partial = test::slurp(dir + "/out/grasp.partial.csv");
  EXPECT_EQ(partial.size(), ref.size() / 2);
  EXPECT_EQ(ref.compare(0, partial.size(), partial), 0);
  EXPECT_TRUE(tempFiles(dir + "/out").empty());
  const json meta = readJson(dir + "/out/meta.json");
  EXPECT_EQ(meta["status"], "failed");
  EXPECT_EQ(meta["kind"], "grasp");
  EXPECT_EQ(meta["reason"], "grasp.csv: write failed (No space left on device)");
}

TEST_F(FaultInjection, FullDiskInASweepStopsItCleanlyAndResumeGivesTheSameSummary) {
  const std::string dir = test::freshDir("s");
  const std::string cfg = sweepConfig(dir);
  const test::CliResult ref = test::runCli("sweep " + cfg + " --out " + dir + "/ref --jobs 2");
  ASSERT_EQ(ref.status, 0) << ref.out;
  // the disk is full from the third trajectory on
  const test::CliResult full =
      test::runCli("sweep " + cfg + " --out " + dir + "/k --jobs 2", "HANDSIM_TEST_FAIL_WRITE=trajectory.csv:3+");
  EXPECT_EQ(full.status, 5) << full.out;
  EXPECT_EQ(full.out.find("terminate"), std::string::npos) << full.out;
  EXPECT_NE(full.out.find("handsim: error: sweep stopped: run "), std::string::npos) << full.out;
  EXPECT_NE(full.out.find(": trajectory.csv: write failed (No space left on device); "), std::string::npos) << full.out;
  EXPECT_NE(full.out.find("--resume` continues"), std::string::npos) << full.out;
  EXPECT_TRUE(tempFiles(dir + "/k").empty());
  // the runs done are complete and none of the abandoned ones is listed
  size_t done = 0;
  for (const auto& e : fs::directory_iterator(dir + "/k/runs")) {
    EXPECT_EQ(readJson(e.path().string() + "/meta.json")["status"], "ok") << e.path();
    ++done;
  }
  EXPECT_EQ(done, 2u);
  const std::string partial_summary = test::slurp(dir + "/k/summary.csv");
  EXPECT_EQ(std::count(partial_summary.begin(), partial_summary.end(), '\n'), 3);
  const test::CliResult resumed = test::runCli("sweep " + cfg + " --out " + dir + "/k --jobs 2 --resume");
  ASSERT_EQ(resumed.status, 0) << resumed.out;
  EXPECT_NE(resumed.out.find("4 ran, 2 skipped"), std::string::npos) << resumed.out;
  EXPECT_TRUE(test::slurp(dir + "/k/summary.csv") == test::slurp(dir + "/ref/summary.csv"));
}

TEST_F(FaultInjection, ARunThatThrowsInASweepIsListedFailedAndTheOthersGoOn) {
  const std::string dir = test::freshDir("x");
  const std::string cfg = sweepConfig(dir);
  const test::CliResult r = test::runCli("sweep " + cfg + " --out " + dir + "/o --jobs 2", "HANDSIM_TEST_THROW_IN_RUN=2");
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_EQ(r.out.find("terminate"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("6 ran, 0 skipped (complete), 1 failed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("handsim: error: 1 runs raised an error"), std::string::npos) << r.out;
  std::istringstream summary(test::slurp(dir + "/o/summary.csv"));
  std::string line;
  std::getline(summary, line);
  size_t ok = 0, failed = 0;
  while (std::getline(summary, line)) {
    if (line.rfind("2,", 0) == 0) {
      EXPECT_NE(line.find(",failed,"), std::string::npos) << line;
      EXPECT_NE(line.find("injected exception in run 2"), std::string::npos) << line;
      ++failed;
    } else {
      EXPECT_NE(line.find(",ok,"), std::string::npos) << line;
      ++ok;
    }
  }
  EXPECT_EQ(ok, 5u);
  EXPECT_EQ(failed, 1u);
  EXPECT_TRUE(tempFiles(dir + "/o").empty());
}

TEST_F(FaultInjection, AStopSignalAbandonsTheRunAsInterrupted) {
  const std::string dir = test::freshDir("i");
  setStopSignalForTest(SIGTERM);
  try {
    runExperiment(loadConfig(fallingFinger(dir)), dir + "/out");
    FAIL() << "no Interrupted";
  } catch (const Interrupted& e) {
    EXPECT_EQ(e.signal, SIGTERM);
    EXPECT_EQ(std::string(e.what()), "interrupted by SIGTERM at t = 0 s");
  }
  EXPECT_FALSE(fs::exists(dir + "/out/trajectory.csv"));
  EXPECT_TRUE(tempFiles(dir + "/out").empty());
  const json meta = readJson(dir + "/out/meta.json");
  EXPECT_EQ(meta["status"], "interrupted");
  EXPECT_EQ(meta["trajectory"], "trajectory.partial.csv");
  EXPECT_EQ(meta["samples"], 0);
}

TEST_F(FaultInjection, AStopSignalDuringThePlannersSearchEndsItAsInterrupted) {
  // regression: the annealing ran all its restarts before a signal was seen
  const std::string dir = test::freshDir("ip");
  setStopSignalForTest(SIGINT, 1);  // after the run's one sample: in the search
  try {
    runExperiment(loadConfig(test::shippedConfig("barrett_plan_mug.yaml")), dir + "/out");
    FAIL() << "no Interrupted";
  } catch (const Interrupted& e) {
    EXPECT_EQ(e.signal, SIGINT);
    EXPECT_EQ(std::string(e.what()), "interrupted by SIGINT in the planner's annealing (restart 0)");
  }
  const json meta = readJson(dir + "/out/meta.json");
  EXPECT_EQ(meta["status"], "interrupted");
  EXPECT_EQ(meta["reason"], "interrupted by SIGINT in the planner's annealing (restart 0)");
  EXPECT_EQ(meta["trajectory"], "trajectory.csv");  // the one sample was written whole
  for (const char* f : {"grasps.csv", "plan.csv", "grasps.partial.csv", "execute"}) EXPECT_FALSE(fs::exists(dir + "/out/" + f)) << f;
  EXPECT_TRUE(tempFiles(dir + "/out").empty());
}

TEST_F(FaultInjection, AStopSignalDuringGraspValidationEndsItAsInterrupted) {
  // regression: the six hold tests of grasp.validate ran to their end before a signal was seen
  const std::string dir = test::freshDir("iv");
  YAML::Node root = readConfigYaml(test::shippedConfig("barrett_grasp_cylinder.yaml"));
  root["duration_s"] = 0.05;  // 6 samples of the close, then the hold tests' samples
  root["objects"][0]["mass_kg"] = 0.3;
  root["grasp"]["validate"]["hold_s"] = 0.3;
  setStopSignalForTest(SIGTERM, 20);  // past the close's polls: inside the first hold test
  try {
    runExperiment(parseConfig(root, test::shippedConfig("barrett_grasp_cylinder.yaml")), dir + "/out");
    FAIL() << "no Interrupted";
  } catch (const Interrupted& e) {
    EXPECT_EQ(e.signal, SIGTERM);
    EXPECT_NE(std::string(e.what()).find("grasp.validate"), std::string::npos) << e.what();
  }
  const json meta = readJson(dir + "/out/meta.json");
  EXPECT_EQ(meta["status"], "interrupted");
  EXPECT_FALSE(fs::exists(dir + "/out/validation.csv"));
  EXPECT_TRUE(tempFiles(dir + "/out").empty());
}

TEST_F(FaultInjection, AStopSignalInANestedRunMarksTheOuterRunInterrupted) {
  // the pipeline's nested plan run is interrupted at its first sample: both meta.json say so
  const std::string dir = test::freshDir("in");
  setStopSignalForTest(SIGTERM, 1);  // after the pipeline's one sample
  EXPECT_THROW(runExperiment(loadConfig(test::shippedConfig("vision_mug.yaml")), dir + "/out"), Interrupted);
  const json outer = readJson(dir + "/out/meta.json"), nested = readJson(dir + "/out/plan/meta.json");
  EXPECT_EQ(outer["status"], "interrupted");
  EXPECT_EQ(nested["status"], "interrupted");
  EXPECT_EQ(outer["reason"], "interrupted by SIGTERM at t = 0 s");
  EXPECT_FALSE(fs::exists(dir + "/out/pose_estimate.json"));
  EXPECT_TRUE(tempFiles(dir + "/out").empty());
}

TEST_F(FaultInjection, AStopSignalInASweepLeavesNoTempDirAndNoRunListed) {
  const std::string dir = test::freshDir("is");
  SweepOptions so;
  so.out_dir = dir + "/o";
  so.jobs = 2;
  setStopSignalForTest(SIGINT);
  const SweepReport r = runSweep(sweepConfig(dir), so);
  EXPECT_EQ(r.stop_signal, SIGINT);
  EXPECT_EQ(r.ran, 0u);
  EXPECT_EQ(r.not_done, 6u);
  EXPECT_TRUE(fs::is_empty(so.out_dir + "/runs"));
  const std::string summary = test::slurp(so.out_dir + "/summary.csv");
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 1);
}
