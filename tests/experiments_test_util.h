// Helpers for the experiment end-to-end tests: temp dirs, file text, CLI runs.
#pragma once
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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

inline std::string urdf(const std::string& file) { return std::string(HANDSIM_SOURCE_DIR) + "/model/hands/" + file; }
inline std::string shippedConfig(const std::string& file) {
  return std::string(HANDSIM_SOURCE_DIR) + "/experiments/configs/" + file;
}

}  // namespace handsim::test
