// `handsim sweep` and `handsim merge`: parallel, resumable, shardable sweeps.
//
// Layout of DIR: sweep.json (the expanded sweep), runs/<id>/{trajectory.csv,
// meta.json} per finished run, summary.csv. A run is built in
// runs/<id>.tmp.<host>.<pid>/ and renamed to runs/<id>/ when complete, so a killed
// sweep leaves no directory that looks finished; --resume skips finished runs.
// Several shard processes (on one or many nodes) may share DIR: sweep.json is
// created once (link-based) and compared by the others; summary.csv is replaced
// atomically by each shard (whole files only; `handsim merge` writes the final
// one); a sweep removes only the temp dirs of dead processes of its own host.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "experiments/sweep.h"

namespace handsim {

struct SweepOptions {
  std::string out_dir = "sweep_out";
  int jobs = 0;                  ///< 0: all cores
  std::optional<Shard> shard;
  bool resume = false;
  bool yes = false;              ///< allow sweeps above max_runs_without_yes
  size_t max_runs_without_yes = 10000;
};

struct SweepReport {
  size_t total = 0;     ///< runs in the whole sweep
  size_t selected = 0;  ///< runs in this shard
  size_t ran = 0, skipped = 0, failed = 0;
  size_t stale = 0;             ///< finished runs done again by --resume: their resolved config changed
  size_t errors = 0;            ///< failed runs that raised an exception (not a numerical failure)
  size_t not_done = 0;          ///< runs of this shard left undone because the sweep stopped
  int stop_signal = 0;          ///< SIGINT / SIGTERM if a signal stopped the sweep
  std::string stop_reason;      ///< why the sweep stopped early ("" if it did not)
  bool summary_written = true;  ///< false if summary.csv could not be written
};

/// Runs (this shard of) the sweep in `config_path`. Every run's config is
/// validated before anything is written (throws ConfigError), and none is kept: a
/// run's config is resolved again when it starts, so the memory is that of the runs
/// in progress plus the text of sweep.json and summary.csv, whatever the number of
/// runs (bench/sweep_memory.sh). Failed runs (also
/// runs that raise an exception) do not stop the others; they are listed in
/// summary.csv with their reason. A stop signal or a fault of the output folder
/// (full disk) stops the sweep after abandoning the current runs (their temp dirs
/// removed): the report says why (stop_signal, stop_reason); --resume continues.
SweepReport runSweep(const std::string& config_path, const SweepOptions& options);

/// Validates the config and every run of the sweep as runSweep does (throws
/// ConfigError), then creates out_dir/runs and out_dir/sweep.json (or checks that
/// the existing sweep.json lists the same runs). Returns the number of runs.
size_t prepareSweepDir(const std::string& config_path, const SweepOptions& options);

/// Rebuilds summary.csv in out_dir from the finished runs found in `dirs`
/// (shards of one sweep). Returns the number of runs missing (0: complete).
/// Throws std::runtime_error if the dirs hold different sweeps.
size_t mergeSweeps(const std::vector<std::string>& dirs, const std::string& out_dir);

}  // namespace handsim
