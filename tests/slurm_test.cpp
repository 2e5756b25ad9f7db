// Slurm job files of `handsim sweep --slurm`: contents (array range, shard spec,
// absolute paths, --resume), the bad-input errors through the CLI, and the
// generated array run without Slurm (every task at once, as on a cluster), whose
// merged summary must equal a local --jobs 2 sweep byte for byte.
// The real Slurm test is scripts/slurm_test.sh.
#include "experiments/slurm.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "experiments/atomic_file.h"

namespace fs = std::filesystem;
using namespace handsim;

namespace {

struct Cmd {
  int rc;
  std::string out;
};

// Runs a shell command line, stdout + stderr captured.
Cmd sh(const std::string& cmd) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

std::string cli() { return fs::canonical(HANDSIM_CLI).string(); }

// A fresh temp dir per test.
class SlurmCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("handsim_slurm_test_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  // The shipped stiffness sweep, shortened: `ke_num` stiffnesses x 3 gains.
  std::string tinyConfig(int ke_num = 2) {
    std::string y = readFile(std::string(HANDSIM_SOURCE_DIR) + "/experiments/configs/stiffness_sweep.yaml");
    const std::string urdf = std::string(HANDSIM_SOURCE_DIR) + "/model/hands/planar_finger.urdf";
    y = std::regex_replace(y, std::regex(R"(urdf: \S+)"), "urdf: " + urdf);
    y = std::regex_replace(y, std::regex(R"(duration_s: \S+)"), "duration_s: 0.02");
    y = std::regex_replace(y, std::regex(R"(sample_interval_s: \S+)"), "sample_interval_s: 1.0e-3");
    y = std::regex_replace(y, std::regex(R"(num: 5)"), "num: " + std::to_string(ke_num));
    const fs::path p = dir_ / "tiny_sweep.yaml";
    writeFileAtomic(p.string(), y);
    return p.string();
  }
  fs::path dir_;
};

constexpr size_t kTinyRuns = 6;  // 2 stiffnesses x 3 gains

}  // namespace

TEST(SlurmJobFiles, ArrayRangeShardSpecPathsAndResume) {
  SlurmOptions o;
  o.array_size = 4;
  o.cpus_per_task = 2;
  const SlurmJobFiles f = makeSlurmJobFiles("/opt/h/handsim", "/data/c/sweep.yaml", "/scratch/out", 15, o);
  EXPECT_EQ(f.array_size, 4);
  const std::string& s = f.sweep_sbatch;
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_NE(s.find("\n#SBATCH --array=0-3\n"), std::string::npos) << s;
  EXPECT_NE(s.find("\n#SBATCH --cpus-per-task=2\n"), std::string::npos) << s;
  EXPECT_NE(s.find("\n#SBATCH --output=/scratch/out/slurm/sweep-%A_%a.out\n"), std::string::npos) << s;
  EXPECT_NE(s.find("\nexec '/opt/h/handsim' sweep '/data/c/sweep.yaml' --out '/scratch/out' "
                   "--shard \"$SLURM_ARRAY_TASK_ID/4\" --resume --jobs 2\n"),
            std::string::npos)
      << s;
  EXPECT_EQ(s.find("--partition"), std::string::npos);  // only when given
  EXPECT_EQ(s.find("--time"), std::string::npos);
  EXPECT_EQ(s.find("--yes"), std::string::npos);
  // every #SBATCH line comes before the first command (sbatch stops reading there)
  EXPECT_LT(s.rfind("#SBATCH"), s.find("\nset -euo pipefail"));
  const std::string& m = f.merge_sbatch;
  EXPECT_NE(m.find("\nexec '/opt/h/handsim' merge '/scratch/out'\n"), std::string::npos) << m;
  EXPECT_NE(m.find("\n#SBATCH --output=/scratch/out/slurm/merge-%j.out\n"), std::string::npos) << m;
  EXPECT_EQ(m.find("--array"), std::string::npos);
}

TEST(SlurmJobFiles, PartitionTimeAndLargeSweepsArePassedOn) {
  SlurmOptions o;
  o.partition = "long";
  o.time_limit = "1-12:00:00";
  const SlurmJobFiles f = makeSlurmJobFiles("/h", "/c.yaml", "/o", 3, o, true);
  for (const std::string* t : {&f.sweep_sbatch, &f.merge_sbatch}) {
    EXPECT_NE(t->find("\n#SBATCH --partition=long\n"), std::string::npos) << *t;
    EXPECT_NE(t->find("\n#SBATCH --time=1-12:00:00\n"), std::string::npos) << *t;
  }
  EXPECT_NE(f.sweep_sbatch.find(" --resume --jobs 1 --yes\n"), std::string::npos) << f.sweep_sbatch;
}

TEST(SlurmJobFiles, ArraySizeDefaultsToMinOfRunsAndHundred) {
  const SlurmOptions dflt;
  EXPECT_EQ(slurmArraySize(15, dflt), 15);
  EXPECT_EQ(slurmArraySize(100, dflt), 100);
  EXPECT_EQ(slurmArraySize(20000, dflt), 100);
  SlurmOptions o;
  o.array_size = 500;
  EXPECT_EQ(slurmArraySize(15, o), 15);  // no empty tasks
  EXPECT_NE(makeSlurmJobFiles("/h", "/c", "/o", 20000, dflt).sweep_sbatch.find("#SBATCH --array=0-99\n"),
            std::string::npos);
}

TEST(SlurmJobFiles, BadOptionsNameTheOption) {
  auto expectThrowNaming = [](const SlurmOptions& o, const std::string& name, const std::string& out = "/o") {
    try {
      makeSlurmJobFiles("/h", "/c", out, 10, o);
      FAIL() << name;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  SlurmOptions o;
  o.array_size = 0;
  expectThrowNaming(o, "--array-size");
  o.array_size = -3;
  expectThrowNaming(o, "--array-size");
  o = SlurmOptions();
  o.cpus_per_task = 0;
  expectThrowNaming(o, "--cpus-per-task");
  o = SlurmOptions();
  o.time_limit = "1 hour";
  expectThrowNaming(o, "--time");
  o = SlurmOptions();
  o.partition = "a b";
  expectThrowNaming(o, "--partition");
  expectThrowNaming(SlurmOptions(), "relative/out", "relative/out");
  expectThrowNaming(SlurmOptions(), "/with space", "/with space");
}

TEST(SlurmJobFiles, ShellQuote) {
  EXPECT_EQ(shellQuote("/a b/c"), "'/a b/c'");
  EXPECT_EQ(shellQuote("it's"), "'it'\\''s'");
}

TEST_F(SlurmCli, WritesJobFilesWithAbsolutePathsAndRunsNothing) {
  const std::string cfg = tinyConfig();
  // relative CONFIG and --out, from the test dir
  const Cmd c = sh("cd " + dir_.string() + " && " + cli() +
                   " sweep tiny_sweep.yaml --out rel_out --slurm --array-size 4 --cpus-per-task 2");
  ASSERT_EQ(c.rc, 0) << c.out;
  EXPECT_NE(c.out.find(std::to_string(kTinyRuns) + " runs as an array of 4 tasks"), std::string::npos) << c.out;
  const fs::path out = dir_ / "rel_out";
  const std::string s = readFile((out / "sweep.sbatch").string());
  EXPECT_NE(s.find("exec " + shellQuote(cli()) + " sweep " + shellQuote(fs::canonical(cfg).string()) + " --out " +
                   shellQuote(fs::canonical(out).string()) + " --shard \"$SLURM_ARRAY_TASK_ID/4\" --resume --jobs 2"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("#SBATCH --array=0-3\n"), std::string::npos) << s;
  EXPECT_NE(readFile((out / "merge.sbatch").string()).find(shellQuote(cli()) + " merge "), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "sweep.json"));
  EXPECT_TRUE(fs::is_directory(out / "slurm"));
  EXPECT_TRUE(fs::is_empty(out / "runs"));  // nothing ran
  EXPECT_FALSE(fs::exists(out / "summary.csv"));
}

TEST_F(SlurmCli, SubmitWithoutSbatchIsAClearErrorAndTheFilesAreWritten) {
  const std::string cfg = tinyConfig();
  const fs::path out = dir_ / "o";
  const Cmd c = sh("PATH=/nonexistent " + cli() + " sweep " + cfg + " --out " + out.string() + " --slurm --submit");
  EXPECT_EQ(c.rc, 1) << c.out;
  EXPECT_NE(c.out.find("sbatch not found on PATH"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find((out / "sweep.sbatch").string()), std::string::npos) << c.out;
  EXPECT_TRUE(fs::exists(out / "sweep.sbatch"));
  EXPECT_TRUE(fs::exists(out / "merge.sbatch"));
}

TEST_F(SlurmCli, BadInputWritesNothing) {
  const std::string cfg = tinyConfig();
  const fs::path out = dir_ / "o";
  Cmd c = sh(cli() + " sweep " + cfg + " --out " + out.string() + " --slurm --array-size 0");
  EXPECT_EQ(c.rc, 1) << c.out;
  EXPECT_NE(c.out.find("--array-size 0"), std::string::npos) << c.out;
  c = sh(cli() + " sweep " + cfg + " --out " + out.string() + " --slurm --time soon");
  EXPECT_EQ(c.rc, 1) << c.out;
  EXPECT_NE(c.out.find("--time 'soon'"), std::string::npos) << c.out;
  // a run of the sweep whose config is invalid: found before anything is written
  std::string y = readFile(cfg);
  y = std::regex_replace(y, std::regex(R"(values: \[10, 20, 40\])"), "values: [10, -20, 40]");
  writeFileAtomic(cfg, y);
  c = sh(cli() + " sweep " + cfg + " --out " + out.string() + " --slurm");
  EXPECT_EQ(c.rc, 1) << c.out;
  EXPECT_NE(c.out.find("sweep run"), std::string::npos) << c.out;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(SlurmCli, SlurmOptionsNeedSlurmAndExcludeShard) {
  const std::string cfg = tinyConfig();
  const std::string base = cli() + " sweep " + cfg + " --out " + (dir_ / "o").string();
  Cmd c = sh(base + " --array-size 4");
  EXPECT_NE(c.rc, 0);
  EXPECT_NE(c.out.find("--slurm"), std::string::npos) << c.out;
  c = sh(base + " --slurm --shard 0/2");
  EXPECT_NE(c.rc, 0);
  EXPECT_NE(c.out.find("--shard"), std::string::npos) << c.out;
  EXPECT_FALSE(fs::exists(dir_ / "o"));
}

TEST_F(SlurmCli, ShardOutOfRangeIsAnError) {
  const std::string cfg = tinyConfig();
  for (const char* bad : {"4/4", "-1/4", "0/0", "x"}) {
    const Cmd c = sh(cli() + " sweep " + cfg + " --out " + (dir_ / "o").string() + " --shard=" + bad);
    EXPECT_EQ(c.rc, 1) << bad << ": " << c.out;
    EXPECT_NE(c.out.find(std::string("--shard '") + bad + "'"), std::string::npos) << c.out;
  }
  EXPECT_FALSE(fs::exists(dir_ / "o" / "runs"));
}

// The generated array run by hand, all tasks at once in one DIR (as on a
// cluster: concurrent sweep.json creation, summary.csv rewrites, temp dirs),
// then merge.sbatch: the summary equals a local --jobs 2 sweep byte for byte.
TEST_F(SlurmCli, ConcurrentArrayTasksMergeToTheLocalSummary) {
  const std::string cfg = tinyConfig();
  const fs::path local = dir_ / "local", cluster = dir_ / "cluster";
  Cmd c = sh(cli() + " sweep " + cfg + " --out " + local.string() + " --jobs 2");
  ASSERT_EQ(c.rc, 0) << c.out;
  c = sh(cli() + " sweep " + cfg + " --out " + cluster.string() + " --slurm --array-size 3");
  ASSERT_EQ(c.rc, 0) << c.out;
  fs::remove(cluster / "sweep.json");  // let the tasks race to create it
  const std::string job = (cluster / "sweep.sbatch").string();
  c = sh("for i in 0 1 2; do SLURM_ARRAY_TASK_ID=$i bash " + job + " > " + cluster.string() +
         "/slurm/task$i.out 2>&1 & done; wait");
  ASSERT_EQ(c.rc, 0) << c.out;
  // a finished task re-run (a requeue) duplicates nothing
  c = sh("SLURM_ARRAY_TASK_ID=1 bash " + job);
  EXPECT_EQ(c.rc, 0) << c.out;
  EXPECT_NE(c.out.find("2 of 6 runs selected, 0 ran, 2 skipped (complete)"), std::string::npos) << c.out;
  c = sh("bash " + (cluster / "merge.sbatch").string());
  ASSERT_EQ(c.rc, 0) << c.out;
  EXPECT_EQ(readFile((cluster / "summary.csv").string()), readFile((local / "summary.csv").string()));
  size_t finished = 0;
  for (const auto& e : fs::directory_iterator(cluster / "runs")) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
    ++finished;
  }
  EXPECT_EQ(finished, kTinyRuns);
}

// A task killed mid-way leaves a temp dir of a dead pid of this host: the re-run
// removes it and finishes without duplicates; another host's temp dir is kept.
TEST_F(SlurmCli, KilledTaskResumesAndCleansOnlyItsHostsDeadTempDirs) {
  const std::string cfg = tinyConfig();
  const fs::path out = dir_ / "o";
  const std::string base = cli() + " sweep " + cfg + " --out " + out.string() + " --shard 0/1 --resume --jobs 1";
  Cmd c = sh("HANDSIM_TEST_EXIT_AFTER_RUNS=2 " + base);
  EXPECT_EQ(c.rc, 75) << c.out;
  const std::string tag = hostPidTag();
  const std::string host = tag.substr(0, tag.rfind('.'));
  // a dead pid of this host (pid_max is below 2^22 by default) and a foreign host
  const fs::path dead = out / "runs" / ("0123456789abcdef.tmp." + host + ".4194303");
  const fs::path foreign = out / "runs" / ("0123456789abcdef.tmp.othernode.example.org.1");
  const fs::path live = out / "runs" / ("0123456789abcdef.tmp." + host + "." + std::to_string(getpid()));
  for (const auto& d : {dead, foreign, live}) fs::create_directories(d);
  c = sh(base);
  ASSERT_EQ(c.rc, 0) << c.out;
  EXPECT_NE(c.out.find(std::to_string(kTinyRuns - 2) + " ran, 2 skipped"), std::string::npos) << c.out;
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(foreign));
  EXPECT_TRUE(fs::exists(live));
}
