// `handsim sweep CONFIG --out DIR --slurm`: a sweep as a Slurm job array.
//
// DIR/sweep.sbatch is an array of N tasks; task I runs
//   handsim sweep CONFIG --out DIR --shard I/N --resume --jobs C
// (runs with index % N == I), so a task re-run after a failure, a requeue or
// an scancel skips the runs it already finished. DIR/merge.sbatch runs
// `handsim merge DIR` (the final summary.csv); --submit chains it to the array
// with --dependency=afterok. All paths in the job files are absolute: DIR and
// the handsim binary must be on a filesystem every node sees.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "experiments/sweep_driver.h"

namespace handsim {

struct SlurmOptions {
  std::optional<int> array_size;  ///< tasks in the array (>= 1); unset: min(runs, 100)
  std::string partition;          ///< #SBATCH --partition (empty: the cluster's default)
  std::string time_limit;         ///< #SBATCH --time per task (empty: the partition's default)
  int cpus_per_task = 1;          ///< #SBATCH --cpus-per-task, and each task's --jobs
  bool submit = false;            ///< run sbatch on the written files
};

/// The text of the two job files.
struct SlurmJobFiles {
  int array_size = 0;
  std::string sweep_sbatch;  ///< DIR/sweep.sbatch
  std::string merge_sbatch;  ///< DIR/merge.sbatch
};

/// Tasks actually used: min(options.array_size or 100, total_runs) (more tasks
/// than runs would only queue empty tasks). Throws std::invalid_argument naming
/// --array-size if it is set and < 1.
int slurmArraySize(size_t total_runs, const SlurmOptions& options);

/// Job file text for a sweep of `total_runs` runs. `handsim_exe`, `config_abs`
/// and `out_abs` must be absolute paths. Throws std::invalid_argument naming the
/// option (--array-size, --cpus-per-task, --time, --partition) for bad values
/// and naming the path if one is relative.
SlurmJobFiles makeSlurmJobFiles(const std::string& handsim_exe, const std::string& config_abs,
                                const std::string& out_abs, size_t total_runs, const SlurmOptions& options,
                                bool allow_large = false);

/// Result of `handsim sweep --slurm`.
struct SlurmSubmission {
  std::string sweep_sbatch_path, merge_sbatch_path;
  int array_size = 0;
  size_t total_runs = 0;
  std::string array_job_id, merge_job_id;  ///< empty unless submitted
};

/// Validates the config and every run of the sweep (as runSweep does), creates
/// DIR, DIR/sweep.json and DIR/slurm/, writes DIR/sweep.sbatch and
/// DIR/merge.sbatch, and with options.submit runs `sbatch --parsable` on the
/// array, then on merge.sbatch with --dependency=afterok:<array id>.
/// Throws ConfigError for a bad config; std::invalid_argument for bad options;
/// std::runtime_error if sbatch is not on PATH or fails (the files are written
/// before, and the message names them).
SlurmSubmission writeSlurmSweep(const std::string& config_path, const SweepOptions& sweep_options,
                                const SlurmOptions& options);

/// Absolute path of the running executable (/proc/self/exe).
std::string currentExecutablePath();

/// First `name` found in the directories of $PATH, or "" if none (executables only).
std::string findOnPath(const std::string& name);

/// `s` quoted for a POSIX shell (single quotes; ' becomes '\'').
std::string shellQuote(const std::string& s);

}  // namespace handsim
