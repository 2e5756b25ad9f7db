// One experiment run: config -> hand model + controller + contacts -> simulate
// -> trajectory.csv + meta.json (written last, atomically).
#pragma once
#include <string>

#include "experiments/config.h"
#include "experiments/metrics.h"

namespace handsim {

struct RunOptions {
  /// Extra JSON object merged into meta.json under "sweep" (run id, parameters).
  std::string sweep_meta_json;
};

struct RunOutcome {
  bool ok = false;
  std::string status;     ///< "ok" | "failed"
  double t_end_s = 0;     ///< simulated time reached
  std::string reason;     ///< why it failed
  RunMetrics metrics;
  double wall_time_s = 0;
};

/// Builds the model from cfg, checks every name, target and contact against it
/// (throws ConfigError naming the key before anything is written), simulates,
/// and writes out_dir/trajectory.csv (trajectory.partial.csv if the run failed)
/// and out_dir/meta.json. A diverging run is not an exception: the outcome says
/// failed, with the time and the reason.
RunOutcome runExperiment(const Config& cfg, const std::string& out_dir, const RunOptions& options = {});

/// Only the checks of runExperiment (model built, names resolved), no output.
void validateExperiment(const Config& cfg);

}  // namespace handsim
