// Helpers for the experiment end-to-end tests: temp dirs, file text, CLI runs.
#pragma once
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/config.h"
#include "experiments/runner.h"

namespace handsim::test {

inline std::string freshDir(const std::string& name) {
  const std::string d = testing::TempDir() + "/" + testing::UnitTest::GetInstance()->current_test_info()->name() +
                        "_" + name;
  std::filesystem::remove_all(d);
  return d;
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::string writeText(const std::string& path, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path) << text;
  return path;
}

struct CliResult {
  int status;
  std::string out;
};

inline CliResult runCli(const std::string& args, const std::string& env = "") {
  const std::string cmd = env + " " + std::string(HANDSIM_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int st = pclose(p);
  return {WEXITSTATUS(st), out};
}

/// The rows of a CSV file (no quoted commas) as column name -> text.
inline std::vector<std::map<std::string, std::string>> csvRows(const std::string& path) {
  std::stringstream in(slurp(path));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string f; std::getline(hs, f, ',');) names.push_back(f);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::map<std::string, std::string> r;
    size_t k = 0;
    for (std::string f; std::getline(ls, f, ',') && k < names.size(); ++k) r[names[k]] = f;
    rows.push_back(r);
  }
  return rows;
}

inline std::string urdf(const std::string& file) { return std::string(HANDSIM_SOURCE_DIR) + "/model/hands/" + file; }
inline std::string shippedConfig(const std::string& file) {
  return std::string(HANDSIM_SOURCE_DIR) + "/experiments/configs/" + file;
}

/// The resolved config is valid input with absolute paths: run `a`'s config.yaml
/// into `b` and its meta.json into `c`; `files` and the metrics are byte for byte
/// `a`'s, and config.yaml is a fixed point (from meta.json only the number spelling
/// of config.yaml may differ: JSON numbers).
inline void expectRunReproducedByItsRecord(const RunOutcome& ref_run, const std::string& a, const std::string& b,
                                           const std::string& c, const std::vector<std::string>& files) {
  const RunOutcome from_yaml = runExperiment(loadConfig(a + "/config.yaml"), b);
  const RunOutcome from_meta = runExperiment(loadConfig(a + "/meta.json"), c);
  ASSERT_TRUE(from_yaml.ok) << from_yaml.reason;
  ASSERT_TRUE(from_meta.ok) << from_meta.reason;
  for (const std::string& f : files) {
    const std::string ref = slurp(a + "/" + f);
    ASSERT_FALSE(ref.empty()) << f;
    EXPECT_TRUE(slurp(b + "/" + f) == ref) << f << " from config.yaml";
    EXPECT_TRUE(slurp(c + "/" + f) == ref) << f << " from meta.json";
  }
  EXPECT_TRUE(slurp(b + "/config.yaml") == slurp(a + "/config.yaml"));
  EXPECT_EQ(from_yaml.metrics, ref_run.metrics);
  EXPECT_EQ(from_meta.metrics, ref_run.metrics);
}

}  // namespace handsim::test
