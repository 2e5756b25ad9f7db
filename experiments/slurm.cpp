#include "experiments/slurm.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <regex>
#include <stdexcept>

#include "experiments/atomic_file.h"
#include "experiments/child_process.h"

namespace fs = std::filesystem;

namespace handsim {

namespace {

constexpr int kDefaultMaxArraySize = 100;

// Slurm --time formats: M, M:S, H:M:S, D-H, D-H:M, D-H:M:S, or unlimited.
bool isSlurmTime(const std::string& t) {
  static const std::regex re(R"(^(\d+|\d+:\d+|\d+:\d+:\d+|\d+-\d+|\d+-\d+:\d+|\d+-\d+:\d+:\d+|UNLIMITED|INFINITE|unlimited|infinite)$)");
  return std::regex_match(t, re);
}

void validateSlurmOptions(const SlurmOptions& o) {
  if (o.array_size && *o.array_size < 1)
    throw std::invalid_argument("--array-size " + std::to_string(*o.array_size) + ": need at least 1 task");
  if (o.cpus_per_task < 1)
    throw std::invalid_argument("--cpus-per-task " + std::to_string(o.cpus_per_task) + ": need at least 1");
  if (!o.time_limit.empty() && !isSlurmTime(o.time_limit))
    throw std::invalid_argument("--time '" + o.time_limit +
                                "': expected a Slurm time (minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS)");
  static const std::regex part_re(R"(^[A-Za-z0-9_.,-]+$)");
  if (!o.partition.empty() && !std::regex_match(o.partition, part_re))
    throw std::invalid_argument("--partition '" + o.partition + "': expected a partition name (letters, digits, _.-, comma-separated)");
}

// #SBATCH lines and %-patterns cannot carry every path: refuse what they would garble.
void checkJobFilePath(const std::string& what, const std::string& p) {
  if (!fs::path(p).is_absolute()) throw std::invalid_argument(what + " '" + p + "': must be an absolute path");
  if (p.find_first_of(" \t\n'\"%\\$`") != std::string::npos)
    throw std::invalid_argument(what + " '" + p +
                                "': Slurm job files need a path without spaces, quotes, %, $, ` or backslashes");
}

std::string jobName(const std::string& config_abs) {
  std::string stem = fs::path(config_abs).stem().string();
  for (char& c : stem)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '_';
  return "handsim-" + stem;
}

// `sbatch --parsable ARGS FILE`: the job id (the part before ";cluster").
std::string sbatch(const std::string& sbatch_exe, const std::vector<std::string>& args, const std::string& file) {
  std::vector<std::string> argv = {sbatch_exe, "--parsable"};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.push_back(file);
  std::string out;
  const int rc = runCapture(argv, out);
  std::string id = out.substr(0, out.find_first_of(";\n"));
  if (rc != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw std::runtime_error("sbatch " + file + " failed (exit " + std::to_string(rc) + ", output '" + out + "')");
  return id;
}

}  // namespace

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string currentExecutablePath() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the handsim executable (/proc/self/exe: " + ec.message() + ")");
  return p.string();
}

std::string findOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  const std::string dirs = path;
  for (size_t start = 0; start <= dirs.size();) {
    const size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = end > start ? dirs.substr(start, end - start) : ".";
    const std::string candidate = dir + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate)) return candidate;
    start = end + 1;
  }
  return "";
}

int slurmArraySize(size_t total_runs, const SlurmOptions& o) {
  if (o.array_size && *o.array_size < 1)
    throw std::invalid_argument("--array-size " + std::to_string(*o.array_size) + ": need at least 1 task");
  const size_t runs = std::max<size_t>(total_runs, 1);
  // more tasks than runs would only queue empty tasks
  const size_t want = static_cast<size_t>(o.array_size.value_or(kDefaultMaxArraySize));
  return static_cast<int>(std::min(want, runs));
}

SlurmJobFiles makeSlurmJobFiles(const std::string& handsim_exe, const std::string& config_abs,
                                const std::string& out_abs, size_t total_runs, const SlurmOptions& o,
                                bool allow_large) {
  validateSlurmOptions(o);
  checkJobFilePath("handsim executable", handsim_exe);
  checkJobFilePath("CONFIG", config_abs);
  checkJobFilePath("--out", out_abs);
  SlurmJobFiles f;
  f.array_size = slurmArraySize(total_runs, o);
  const std::string n = std::to_string(f.array_size);
  const std::string c = std::to_string(o.cpus_per_task);
  const std::string log_dir = (fs::path(out_abs) / "slurm").string();
  auto common = [&](std::string& s) {
    if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
    if (!o.time_limit.empty()) s += "#SBATCH --time=" + o.time_limit + "\n";
  };

  std::string& s = f.sweep_sbatch;
  s += "#!/bin/bash\n";
  s += "# Generated by `handsim sweep --slurm`: " + std::to_string(total_runs) + " runs of\n";
  s += "#   " + config_abs + "\n";
  s += "# as an array of " + n + " tasks. Task I runs shard I/" + n + " (the runs with index % " + n + " == I)\n";
  s += "# with --resume: a task re-run after a failure, requeue or scancel skips the\n";
  s += "# runs it already finished. Results: " + out_abs + "/runs/<id>/;\n";
  s += "# merge.sbatch writes " + out_abs + "/summary.csv.\n";
  s += "#SBATCH --job-name=" + jobName(config_abs) + "\n";
  s += "#SBATCH --array=0-" + std::to_string(f.array_size - 1) + "\n";
  s += "#SBATCH --ntasks=1\n";
  s += "#SBATCH --cpus-per-task=" + c + "\n";
  common(s);
  s += "#SBATCH --requeue\n";
  s += "#SBATCH --output=" + log_dir + "/sweep-%A_%a.out\n";
  s += "set -euo pipefail\n";
  s += "exec " + shellQuote(handsim_exe) + " sweep " + shellQuote(config_abs) + " --out " + shellQuote(out_abs) +
       " --shard \"$SLURM_ARRAY_TASK_ID/" + n + "\" --resume --jobs " + c + (allow_large ? " --yes" : "") + "\n";

  std::string& m = f.merge_sbatch;
  m += "#!/bin/bash\n";
  m += "# Generated by `handsim sweep --slurm`: joins the finished runs of the array\n";
  m += "# (sweep.sbatch) into " + out_abs + "/summary.csv. Exit 4 if runs are missing.\n";
  m += "#SBATCH --job-name=" + jobName(config_abs) + "-merge\n";
  m += "#SBATCH --ntasks=1\n";
  m += "#SBATCH --cpus-per-task=1\n";
  common(m);
  m += "#SBATCH --output=" + log_dir + "/merge-%j.out\n";
  m += "set -euo pipefail\n";
  m += "exec " + shellQuote(handsim_exe) + " merge " + shellQuote(out_abs) + "\n";
  return f;
}

SlurmSubmission writeSlurmSweep(const std::string& config_path, const SweepOptions& sweep_options,
                                const SlurmOptions& o) {
  validateSlurmOptions(o);
  const std::string exe = currentExecutablePath();
  const std::string config_abs = fs::weakly_canonical(config_path).string();
  const std::string out_abs = fs::absolute(sweep_options.out_dir).lexically_normal().string();
  const std::string out_clean = out_abs.size() > 1 && out_abs.back() == '/' ? out_abs.substr(0, out_abs.size() - 1) : out_abs;
  checkJobFilePath("--out", out_clean);
  checkJobFilePath("CONFIG", config_abs);
  checkJobFilePath("handsim executable", exe);
  SweepOptions so = sweep_options;
  so.out_dir = out_clean;
  // validates the config and every run before anything is written
  const size_t total = prepareSweepDir(config_abs, so);
  const SlurmJobFiles files = makeSlurmJobFiles(exe, config_abs, out_clean, total, o, sweep_options.yes);
  fs::create_directories(fs::path(out_clean) / "slurm");
  SlurmSubmission sub;
  sub.total_runs = total;
  sub.array_size = files.array_size;
  sub.sweep_sbatch_path = (fs::path(out_clean) / "sweep.sbatch").string();
  sub.merge_sbatch_path = (fs::path(out_clean) / "merge.sbatch").string();
  writeFileAtomic(sub.sweep_sbatch_path, files.sweep_sbatch);
  writeFileAtomic(sub.merge_sbatch_path, files.merge_sbatch);
  fs::permissions(sub.sweep_sbatch_path, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  fs::permissions(sub.merge_sbatch_path, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  if (!o.submit) return sub;

  const std::string sbatch_exe = findOnPath("sbatch");
  if (sbatch_exe.empty())
    throw std::runtime_error("--submit: sbatch not found on PATH; the job files are written: submit them with\n  id=$(sbatch --parsable " +
                             sub.sweep_sbatch_path + ") && sbatch --dependency=afterok:$id " + sub.merge_sbatch_path);
  sub.array_job_id = sbatch(sbatch_exe, {}, sub.sweep_sbatch_path);
  sub.merge_job_id = sbatch(sbatch_exe, {"--dependency=afterok:" + sub.array_job_id}, sub.merge_sbatch_path);
  return sub;
}

}  // namespace handsim
