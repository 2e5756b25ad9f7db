// Hostile and careless input (regressions): names and paths never reach a shell, looping
// or oversized input is refused with its bound, --resume never keeps a stale result, a
// nested config's error is not swallowed, names survive every output, output folders are
// checked, and the command line says "did you mean" and exits 1 with the prefix.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "experiments/child_process.h"
#include "experiments/config.h"
#include "contact/convex_mesh.h"
#include "experiments/runner.h"
#include "experiments/sweep_driver.h"
#include "tests/experiments_test_util.h"

namespace fs = std::filesystem;
using namespace handsim;
using handsim::test::freshDir;
using handsim::test::slurp;
using handsim::test::writeText;

namespace {

struct Cli {
  int status;
  std::string out;  ///< stdout and stderr
};

// handsim with an argument vector (no shell: the hostile names are only arguments), in `cwd`.
Cli cli(const std::vector<std::string>& args, const std::string& cwd = "") {
  std::vector<std::string> argv{HANDSIM_CLI};
  argv.insert(argv.end(), args.begin(), args.end());
  const fs::path here = fs::current_path();
  if (!cwd.empty()) fs::current_path(cwd);
  std::string out;
  const int rc = runCapture(argv, out, true);
  fs::current_path(here);
  return {rc, out};
}

// A shipped config with absolute paths and the changes asked for ("key: old" -> "key: new").
std::string shippedWith(const std::string& file, const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string y = slurp(handsim::test::shippedConfig(file));
  y = std::regex_replace(y, std::regex("\\.\\./\\.\\./model/hands/"), std::string(HANDSIM_SOURCE_DIR) + "/model/hands/");
  for (const auto& [from, to] : edits) {
    const size_t at = y.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) y.replace(at, from.size(), to);
  }
  return y;
}

const std::vector<std::pair<std::string, std::string>> kShortJointRun = {{"duration_s: 2.0", "duration_s: 0.02"},
                                                                          {"sample_interval_s: 0.002", "sample_interval_s: 0.01"}};

}  // namespace

// 1. A config or folder name holding shell syntax is only a name: `--plot` and `view --png`
// run their children from an argument vector, so no PWNED file appears anywhere.
TEST(HostileInput, ShellSyntaxInNamesRunsNothing) {
  const std::string dir = freshDir("inject");
  fs::create_directories(dir);
  const std::string cfg = writeText(dir + "/wall$(touch PWNED).yaml", shippedWith("barrett_paper_joint.yaml", kShortJointRun));
  const Cli run = cli({"run", cfg, "--plot"}, dir);  // default folder out/<stem>, from the name
  EXPECT_TRUE(fs::exists(dir + "/out/wall$(touch PWNED)/meta.json")) << run.out;
  const Cli out = cli({"run", cfg, "--out", dir + "/o$(touch PWNED)", "--plot"}, dir);
  EXPECT_TRUE(fs::exists(dir + "/o$(touch PWNED)/meta.json")) << out.out;
  EXPECT_EQ(out.status, 0) << out.out;  // the plot script ran, from the argument vector
  EXPECT_TRUE(fs::exists(dir + "/o$(touch PWNED)/fig3_joint2.png")) << out.out;
  const std::string quoted = dir + "/DIR';touch PWNED;'";
  cli({"run", cfg, "--out", quoted}, dir);
  cli({"view", quoted, "--png", "0.01"}, dir);  // Chromium may be missing: only what it runs matters
  for (const std::string& where : {dir, fs::current_path().string(), quoted})
    EXPECT_FALSE(fs::exists(where + "/PWNED")) << where;
}

// 3. --resume re-runs a finished run whose resolved config changed (duration, a damping),
// and skips it when nothing changed.
TEST(HostileInput, ResumeRerunsRunsWhoseConfigChanged) {
  const std::string dir = freshDir("resume");
  const std::string sweep = "sweep:\n  parameters:\n    - path: controller.zeta\n      values: [0.9, 1.0]\n";
  const std::string cfg = writeText(dir + "/cfg/s.yaml", shippedWith("barrett_paper_joint.yaml", kShortJointRun) + sweep);
  SweepOptions opt;
  opt.out_dir = dir + "/out";
  opt.jobs = 1;
  EXPECT_EQ(runSweep(cfg, opt).ran, 2u);
  opt.resume = true;
  const SweepReport same = runSweep(cfg, opt);
  EXPECT_EQ(same.ran, 0u);
  EXPECT_EQ(same.skipped, 2u);
  writeText(cfg, shippedWith("barrett_paper_joint.yaml", {{"duration_s: 2.0", "duration_s: 0.03"},
                                                          {"sample_interval_s: 0.002", "sample_interval_s: 0.01"}}) + sweep);
  const SweepReport changed = runSweep(cfg, opt);
  EXPECT_EQ(changed.ran, 2u);
  EXPECT_EQ(changed.stale, 2u);
  EXPECT_EQ(changed.skipped, 0u);
  // the kept results are the new config's: the last row of every run is at 0.03 s
  for (const auto& e : fs::directory_iterator(opt.out_dir + "/runs")) {
    const auto rows = handsim::test::csvRows(e.path().string() + "/trajectory.csv");
    ASSERT_FALSE(rows.empty());
    EXPECT_EQ(std::stod(rows.back().at("time_s")), 0.03) << e.path();
  }
  const Cli resumed = cli({"sweep", cfg, "--out", opt.out_dir, "--resume"});
  EXPECT_EQ(resumed.status, 0) << resumed.out;
  EXPECT_NE(resumed.out.find("2 skipped"), std::string::npos) << resumed.out;
}

// 4. pipeline.arm_config with a typo, pointing at the pipeline itself, or at another kind:
// refused before the first sample, naming the nested file and key.
TEST(HostileInput, NestedConfigErrorsAreNotSwallowed) {
  const std::string dir = freshDir("nested");
  const std::string configs = std::string(HANDSIM_SOURCE_DIR) + "/experiments/configs/";
  const std::string arm = slurp(configs + "arm_grasp_mug.yaml");
  const std::string typo = writeText(dir + "/arm_typo.yaml",
                                     std::regex_replace(arm, std::regex("\\.\\./\\.\\./model/hands/"), std::string(HANDSIM_SOURCE_DIR) +
                                                        "/model/hands/") + "arm_extra_typo_key: 1\n");
  auto pipeline = [&](const std::string& name, const std::string& arm_config) {
    std::string y = slurp(configs + "vision_arm_mug.yaml");
    y = std::regex_replace(y, std::regex("plan_config: barrett_plan_mug.yaml"), "plan_config: " + configs + "barrett_plan_mug.yaml");
    y = std::regex_replace(y, std::regex("arm_config: arm_grasp_mug.yaml"), "arm_config: " + arm_config);
    return writeText(dir + "/" + name, y);
  };
  const std::string self = dir + "/self.yaml";
  for (const auto& [cfg, expect] : {std::pair{pipeline("typo.yaml", typo), std::string("arm_extra_typo_key")},
                                    {pipeline("self.yaml", self), "expected kind arm"},
                                    {pipeline("other.yaml", configs + "barrett_paper_joint.yaml"), "expected kind arm"}}) {
    const Cli r = cli({"run", cfg, "--out", dir + "/out_" + fs::path(cfg).stem().string()});
    EXPECT_EQ(r.status, 1) << r.out;
    EXPECT_NE(r.out.find("pipeline.arm_config"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(expect), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir + "/out_" + fs::path(cfg).stem().string() + "/meta.json"));
  }
}

// 5. A key given twice (top level and nested) is refused with both lines.
TEST(HostileInput, DuplicateKeysAreRefusedWithBothLines) {
  const std::string dir = freshDir("dup");
  const std::string top = writeText(dir + "/top.yaml", shippedWith("barrett_paper_joint.yaml", kShortJointRun) + "duration_s: 5\n");
  try {
    loadConfig(top);
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'duration_s' given twice (first at line 25)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("top.yaml:27:"), std::string::npos) << e.what();
  }
  const std::string nested = writeText(dir + "/nested.yaml", shippedWith("barrett_paper_joint.yaml", {{"  zeta: 1.0", "  zeta: 1.0\n  zeta: 0.5"}}));
  try {
    loadConfig(nested);
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'zeta' given twice"), std::string::npos) << e.what();
  }
  // the same key in two different maps is fine
  EXPECT_NO_THROW(loadConfig(handsim::test::shippedConfig("barrett_paper_contact.yaml")));
}

// 6. Counts are bounded with the bound in the message; no bad_alloc reaches the user.
TEST(HostileInput, CountsAreBoundedWithTheBoundInTheMessage) {
  const std::string dir = freshDir("bounds");
  std::string plan = slurp(handsim::test::shippedConfig("barrett_plan_mug.yaml"));
  plan = std::regex_replace(plan, std::regex("steps: [0-9]+"), "steps: 1e9");
  // the plan config's relative paths resolve against its folder: parse it as if read from there
  try {
    parseConfig(YAML::Load(plan), handsim::test::shippedConfig("barrett_plan_mug.yaml"));
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("plan.steps"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("20000000"), std::string::npos) << e.what();
  }
  const std::string sweep = writeText(dir + "/big.yaml", shippedWith("barrett_paper_joint.yaml", kShortJointRun) +
                                                           "sweep:\n  parameters:\n    - path: controller.zeta\n      range: {from: 0.5, to: 1.0, num: 50000000}\n");
  const Cli r = cli({"sweep", sweep, "--yes", "--out", dir + "/out"});
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("at most 100000"), std::string::npos) << r.out;
}

// 7. Joint, contact and object names with a comma, a quote or "<!--<script>" survive
// every output: trajectory.csv reads back (handsim view reads the run's own output) and
// the page embeds no '<' in its data. A newline in a name is refused.
TEST(HostileInput, HostileNamesSurviveEveryOutput) {
  const std::string dir = freshDir("names");
  const std::string cfg = writeText(dir + "/names.yaml",
                                    shippedWith("barrett_paper_contact.yaml", {{"- name: wall", "- name: 'w<!--<script>a,l\"l'"},
                                                                               {"- name: tip", "- name: 'ti,p\"x'"},
                                                                               {"duration_s: 0.5", "duration_s: 0.01"},
                                                                               {"sample_interval_s: 2.0e-5", "sample_interval_s: 1.0e-3"}}));
  const Cli run = cli({"run", cfg, "--out", dir + "/out"});
  ASSERT_EQ(run.status, 0) << run.out;
  const std::string header = slurp(dir + "/out/trajectory.csv").substr(0, slurp(dir + "/out/trajectory.csv").find('\n'));
  EXPECT_NE(header.find("\"ti,p\"\"x"), std::string::npos) << header;  // RFC 4180 quoting
  const Cli view = cli({"view", dir + "/out"});
  ASSERT_EQ(view.status, 0) << view.out;
  const std::string html = slurp(dir + "/out/view.html");
  EXPECT_EQ(html.find("<!--<script>"), std::string::npos);
  EXPECT_NE(html.find("w\\u003c!--\\u003cscript>a,l"), std::string::npos);
  const std::string nl = writeText(dir + "/nl.yaml", shippedWith("barrett_paper_contact.yaml", {{"- name: tip", "- name: \"t\\nip\""}}));
  const Cli refused = cli({"run", nl, "--out", dir + "/nl"});
  EXPECT_EQ(refused.status, 1) << refused.out;
  EXPECT_NE(refused.out.find("control character"), std::string::npos) << refused.out;
}

// 8. --out refuses / and the home folder, a folder of another config's run or of other
// files (unless --force), and a run clears the files its folder's last run listed.
TEST(HostileInput, OutputFoldersAreChecked) {
  const std::string dir = freshDir("outdir");
  const std::string cfg = writeText(dir + "/a.yaml", shippedWith("barrett_paper_joint.yaml", kShortJointRun));
  const std::string other = writeText(dir + "/b.yaml", shippedWith("barrett_paper_joint.yaml", kShortJointRun));
  for (const std::string& bad : {std::string("/"), std::string(std::getenv("HOME") ? std::getenv("HOME") : "/root")}) {
    const Cli r = cli({"run", cfg, "--out", bad, "--force"});
    EXPECT_EQ(r.status, 1) << r.out;
    EXPECT_NE(r.out.find("handsim: error: output folder"), std::string::npos) << r.out;
  }
  EXPECT_FALSE(fs::exists("/trajectory.csv"));
  ASSERT_EQ(cli({"run", cfg, "--out", dir + "/o"}).status, 0);
  EXPECT_EQ(cli({"run", cfg, "--out", dir + "/o"}).status, 0);  // the same config again: replaced
  const Cli b = cli({"run", other, "--out", dir + "/o"});
  EXPECT_EQ(b.status, 1) << b.out;
  EXPECT_NE(b.out.find("another config"), std::string::npos) << b.out;
  writeText(dir + "/notes/thesis.tex", "x");
  const Cli notes = cli({"run", cfg, "--out", dir + "/notes"});
  EXPECT_EQ(notes.status, 1) << notes.out;
  EXPECT_NE(notes.out.find("thesis.tex"), std::string::npos) << notes.out;
  EXPECT_EQ(cli({"run", cfg, "--out", dir + "/notes", "--force"}).status, 0);
  // a grasp run's folder, then a trajectory run there with --force: the grasp files are gone
  const std::string g = writeText(dir + "/g.yaml", shippedWith("barrett_grasp_cylinder.yaml", {{"duration_s: 1.5", "duration_s: 0.05"}}));
  ASSERT_EQ(cli({"run", g, "--out", dir + "/k"}).status, 0);
  ASSERT_TRUE(fs::exists(dir + "/k/grasp.csv"));
  EXPECT_EQ(cli({"run", cfg, "--out", dir + "/k"}).status, 1);  // another kind
  EXPECT_EQ(cli({"run", cfg, "--out", dir + "/k", "--force"}).status, 0);
  EXPECT_FALSE(fs::exists(dir + "/k/grasp.csv"));
  EXPECT_FALSE(fs::exists(dir + "/k/contacts.csv"));
}

// 9. The command line: a typo gets "did you mean", every error exits 1 with the prefix,
// a folder as CONFIG names the file, a non-finite --png time is refused.
TEST(HostileInput, CommandLineErrorsExitOneWithAHint) {
  const Cli swep = cli({"swep", "x.yaml"});
  EXPECT_EQ(swep.status, 1);
  EXPECT_NE(swep.out.find("handsim: error: unknown command 'swep' (did you mean 'sweep'?)"), std::string::npos) << swep.out;
  const Cli flag = cli({"run", "x.yaml", "--plto"});
  EXPECT_EQ(flag.status, 1);
  EXPECT_NE(flag.out.find("did you mean '--plot'?"), std::string::npos) << flag.out;
  const Cli none = cli({});
  EXPECT_EQ(none.status, 1);
  EXPECT_NE(none.out.find("handsim: error:"), std::string::npos) << none.out;
  const Cli missing = cli({"run"});
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.out.find("handsim: error:"), std::string::npos) << missing.out;
  const std::string dir = freshDir("cli");
  fs::create_directories(dir);
  const Cli folder = cli({"run", dir});
  EXPECT_EQ(folder.status, 1);
  EXPECT_NE(folder.out.find(dir + ": is a folder"), std::string::npos) << folder.out;
  const Cli nan = cli({"view", dir, "--png", "nan"});
  EXPECT_EQ(nan.status, 1);
  EXPECT_NE(nan.out.find("finite"), std::string::npos) << nan.out;
  EXPECT_EQ(cli({"--help"}).status, 0);
}

// 9 (the rest). Values that were accepted and are refused now, naming the key or line:
// a negative tendon tension, a zero eigengrasp direction, an OBJ group with fewer than 4
// vertices, and a contact-point spacing that would make billions of pairs.
TEST(HostileInput, ImpossibleValuesAreRefused) {
  const std::string configs = std::string(HANDSIM_SOURCE_DIR) + "/experiments/configs/";
  auto refusal = [&](const std::string& file, const std::string& from, const std::string& to, bool validate) {
    std::string y = slurp(configs + file);
    const size_t at = y.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) y.replace(at, from.size(), to);
    try {
      const Config c = parseConfig(YAML::Load(y), configs + file);  // as if read from there: its relative paths
      if (validate) validateExperiment(c);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string tension = refusal("jamia_envelope_grasp.yaml", "{from: 0, to: 20", "{from: 0, to: -20", false);
  EXPECT_NE(tension.find("tendon.tension_N.to"), std::string::npos) << tension;
  const std::string zero = refusal("barrett_plan_mug.yaml", "direction: {f1_spread: 1}", "direction: {f1_spread: 0}", true);
  EXPECT_NE(zero.find("plan.eigengrasps.0.direction"), std::string::npos) << zero;
  EXPECT_NE(zero.find("non-zero"), std::string::npos) << zero;
  const std::string dir = freshDir("values");
  const std::string obj = writeText(dir + "/g.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\no tet\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n"
                                                    "o speck\nf 1 1 1\n");
  try {
    readObjGroups(obj, 1.0);
    ADD_FAILURE() << "a one-vertex group accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("g.obj:10"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("group 'speck' has 1 vertices"), std::string::npos) << e.what();
  }
  const std::string spacing = refusal("barrett_grasp_cylinder.yaml", "spacing_mm: ", "spacing_mm: 1.0e-9 #", false);
  EXPECT_NE(spacing.find("spacing_mm"), std::string::npos) << spacing;
  EXPECT_NE(spacing.find(">= 0.1"), std::string::npos) << spacing;
}
