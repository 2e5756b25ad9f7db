// `handsim model FILE`: JSON summary on success, non-zero exit and a message on a bad file.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

namespace {

struct Result {
  int status;
  std::string out;
};

Result run(const std::string& args) {
  const std::string cmd = std::string(HANDSIM_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int st = pclose(p);
  return {WEXITSTATUS(st), out};
}

}  // namespace

TEST(CliModel, PrintsBarrettSummary) {
  const Result r = run(std::string(HANDSIM_SOURCE_DIR) + "/model/hands/barrett_bh8.urdf");
  const Result m = run("model " + std::string(HANDSIM_SOURCE_DIR) + "/model/hands/barrett_bh8.urdf");
  EXPECT_NE(r.status, 0);  // no subcommand
  ASSERT_EQ(m.status, 0) << m.out;
  EXPECT_NE(m.out.find("\"dofs\": 4"), std::string::npos) << m.out;
  EXPECT_NE(m.out.find("\"total_mass_kg\""), std::string::npos);
  EXPECT_NE(m.out.find("\"couplings\""), std::string::npos);
}

TEST(CliModel, BadFileExitsNonZeroWithMessage) {
  const std::string path = testing::TempDir() + "/bad_mass.urdf";
  std::ofstream(path) << R"(<robot name="b"><link name="base"/>
    <joint name="j" type="continuous"><parent link="base"/><child link="l"/><axis xyz="0 0 1"/></joint>
    <link name="l"><inertial><mass value="-1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
    </robot>)";
  const Result r = run("model " + path);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("bad_mass.urdf"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("link 'l'"), std::string::npos) << r.out;
  const Result missing = run("model /no/such.urdf");
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.out.find("/no/such.urdf"), std::string::npos);
}
