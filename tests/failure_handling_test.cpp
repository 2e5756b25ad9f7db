// Numerical failures end a run, not the program: status "failed", the simulated
// time, the reason and the last good state in meta.json, the CSV so far kept as
// trajectory.partial.csv; a sweep goes on with its other runs.
//
// Triggers (both deterministic):
//  - gravity 1e300: the first trial step overflows (Simbody throws on a NaN in the
//    articulated inertias at t ~ 3e-15 s): the run fails before its second sample;
//  - integrator.max_steps: rk-merson on a falling planar finger takes hundreds of
//    steps per simulated second (error control), so max_steps: 40 stops it mid-run.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "experiments/config.h"
#include "experiments/runner.h"
#include "experiments/sweep_driver.h"
#include "tests/experiments_test_util.h"

using namespace handsim;
namespace fs = std::filesystem;

namespace {

constexpr double kCsvTol = 1e-15;  // relative: CSV numbers are written with 17 digits

std::string fallingFinger(const std::string& dir, const std::string& gravity_z, const std::string& integrator,
                          const std::string& extra = "") {
  return test::writeText(dir + "/falling.yaml", "hand:\n  urdf: " + test::urdf("planar_finger.urdf") +
                                                    "\n  gravity_m_per_s2: [0, 0, " + gravity_z + "]\n" +
                                                    "initial:\n  q_deg: {j1: 10, j2: 20}\n"
                                                    "controller:\n  kind: none\nintegrator: " + integrator +
                                                    "\nduration_s: 1\nsample_interval_s: 0.01\n" + extra);
}

// The data rows of a CSV (header dropped), as numbers.
std::vector<std::vector<double>> rows(const std::string& path, std::vector<std::string>* header) {
  std::istringstream in(test::slurp(path));
  std::string line;
  std::getline(in, line);
  std::istringstream h(line);
  for (std::string c; std::getline(h, c, ',');) header->push_back(c);
  std::vector<std::vector<double>> out;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::vector<double> r;
    for (std::string c; std::getline(ls, c, ',');) r.push_back(std::stod(c));
    out.push_back(r);
  }
  return out;
}

}  // namespace

TEST(FailureHandling, AbsurdGravityFailsAtOnceWithTheInitialStateAsLastGood) {
  const std::string dir = test::freshDir("cfg");
  const std::string cfg = fallingFinger(dir, "-1.0e300", "{name: rk-merson}");
  const RunOutcome oc = runExperiment(loadConfig(cfg), dir + "/out");
  EXPECT_EQ(oc.status, "failed");
  EXPECT_LT(oc.t_end_s, 0.01);
  EXPECT_NE(oc.reason.find("NaN"), std::string::npos) << oc.reason;
  const auto meta = nlohmann::json::parse(test::slurp(dir + "/out/meta.json"));
  EXPECT_EQ(meta["status"], "failed");
  EXPECT_EQ(meta["t_end_s"].get<double>(), oc.t_end_s);
  EXPECT_EQ(meta["reason"], oc.reason);
  EXPECT_EQ(meta["trajectory_complete"], false);
  // the last good state is the initial one, by joint name
  const auto& lg = meta["last_good_state"];
  EXPECT_EQ(lg["time_s"], 0.0);
  EXPECT_NEAR(lg["q_rad"]["j1"].get<double>(), 10 * M_PI / 180, 1e-15);
  EXPECT_NEAR(lg["q_rad"]["j2"].get<double>(), 20 * M_PI / 180, 1e-15);
  EXPECT_EQ(lg["u_rad_per_s"]["j1"], 0.0);
  EXPECT_TRUE(fs::exists(dir + "/out/trajectory.partial.csv"));
  EXPECT_FALSE(fs::exists(dir + "/out/trajectory.csv"));
}

TEST(FailureHandling, StepLimitFailsMidRunAndLastGoodStateIsTheLastCsvRow) {
  const std::string dir = test::freshDir("cfg");
  const std::string cfg = fallingFinger(dir, "-9.80665", "{name: rk-merson, accuracy: 1.0e-8, max_steps: 40}");
  const RunOutcome oc = runExperiment(loadConfig(cfg), dir + "/out");
  EXPECT_EQ(oc.status, "failed");
  EXPECT_GT(oc.t_end_s, 0.02);  // a few samples were written before the limit
  EXPECT_LT(oc.t_end_s, 1.0);
  EXPECT_NE(oc.reason.find("max_steps"), std::string::npos) << oc.reason;
  const auto meta = nlohmann::json::parse(test::slurp(dir + "/out/meta.json"));
  EXPECT_EQ(meta["trajectory"], "trajectory.partial.csv");
  EXPECT_GT(meta["integrator"]["steps"].get<long>(), 40);  // checked after each stepTo
  std::vector<std::string> header;
  const auto data = rows(dir + "/out/trajectory.partial.csv", &header);
  ASSERT_GE(data.size(), 3u);
  EXPECT_EQ(meta["samples"].get<size_t>(), data.size());
  // every row complete (no truncated line), the last one is the last good state
  for (const auto& r : data) ASSERT_EQ(r.size(), header.size());
  const auto& last = data.back();
  const auto& lg = meta["last_good_state"];
  EXPECT_EQ(lg["time_s"].get<double>(), last[0]);
  EXPECT_LE(lg["time_s"].get<double>(), oc.t_end_s);
  for (size_t c = 0; c < header.size(); ++c) {
    for (const char* j : {"j1", "j2"}) {
      if (header[c] == std::string(j) + "_q_rad") {
        EXPECT_NEAR(lg["q_rad"][j].get<double>(), last[c], kCsvTol * std::abs(last[c]));
      }
      if (header[c] == std::string(j) + "_qdot_rad_per_s") {
        EXPECT_NEAR(lg["u_rad_per_s"][j].get<double>(), last[c], kCsvTol * std::abs(last[c]));
      }
    }
  }
  // the finger fell: the state moved away from the initial one
  EXPECT_NE(lg["u_rad_per_s"]["j1"].get<double>(), 0.0);
}

TEST(FailureHandling, StepSizeCollapseFails) {
  // min_step_s above what the error control needs: the integrator cannot take a step
  const std::string dir = test::freshDir("cfg");
  const std::string cfg = fallingFinger(dir, "-9.80665", "{name: rk-merson, accuracy: 1.0e-10, min_step_s: 0.005}");
  const RunOutcome oc = runExperiment(loadConfig(cfg), dir + "/out");
  EXPECT_EQ(oc.status, "failed") << oc.reason;
  EXPECT_LT(oc.t_end_s, 1.0);
  EXPECT_NE(oc.reason.find("rk-merson failed"), std::string::npos) << oc.reason;
  const auto meta = nlohmann::json::parse(test::slurp(dir + "/out/meta.json"));
  EXPECT_TRUE(meta["last_good_state"].contains("q_rad"));
}

TEST(FailureHandling, BadIntegratorLimitsAreRefusedNamingTheKey) {
  const std::string dir = test::freshDir("cfg");
  for (const char* ig : {"{max_steps: 2.5}", "{max_steps: -1}", "{min_step_s: 0}"}) {
    try {
      loadConfig(fallingFinger(dir, "-9.8", ig));
      ADD_FAILURE() << ig << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("integrator."), std::string::npos) << e.what();
    }
  }
}

TEST(FailureHandling, SweepGoesOnAfterAFailedRun) {
  const std::string dir = test::freshDir("cfg");
  const std::string cfg = fallingFinger(dir, "-9.80665", "{name: rk-merson, accuracy: 1.0e-8}",
                                        "sweep:\n  parameters:\n    - path: integrator.max_steps\n"
                                        "      values: [1000000, 40, 1000000]\n");
  SweepOptions so;
  so.out_dir = dir + "/sweep";
  so.jobs = 1;
  const SweepReport r = runSweep(cfg, so);
  EXPECT_EQ(r.ran, 3u);
  EXPECT_EQ(r.failed, 1u);
  const std::string summary = test::slurp(so.out_dir + "/summary.csv");
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 4);
  EXPECT_NE(summary.find(",failed,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("max_steps"), std::string::npos) << summary;
  size_t ok = 0;
  for (size_t p = summary.find(",ok,"); p != std::string::npos; p = summary.find(",ok,", p + 1)) ++ok;
  EXPECT_EQ(ok, 2u);
}
