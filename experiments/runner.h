// The one runner of every experiment kind: config -> the kind's run (hand,
// contacts, controller) -> simulate -> DIR/trajectory.csv (common columns
// time_s, <joint>_q_rad, <joint>_qdot_rad_per_s, then the kind's), the kind's
// files, DIR/config.yaml (the resolved config: `handsim run` on it reproduces
// the run) and DIR/meta.json, written last and atomically.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "experiments/config.h"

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
  nlohmann::ordered_json metrics = nlohmann::ordered_json::object();  ///< the kind's metrics (null: not defined)
  double wall_time_s = 0;
  std::string verdict;    ///< the kind's one-line verdict (RunResults::verdict), "" if none
  std::vector<std::string> warnings;  ///< e.g. the accuracy check found the run inaccurate (meta.json "warnings")
  /// Metric `name` (NaN when null or absent).
  double metric(const std::string& name) const;
};

/// Builds the kind's run from cfg, checks every name, target and contact
/// against the model (throws ConfigError naming the key before anything is
/// written), simulates, and writes out_dir/trajectory.csv (trajectory.partial.csv
/// if the run failed), the kind's files (<stem>.partial.<ext> if it failed),
/// config.yaml and meta.json. Files of an earlier run in out_dir are removed
/// first. A diverging run is not an exception: the outcome says failed, with
/// the time and the reason. Throws ConfigError on bad integrator options.
RunOutcome runExperiment(const Config& cfg, const std::string& out_dir, const RunOptions& options = {});

/// Only the checks of runExperiment (the run built, names resolved), no output.
void validateExperiment(const Config& cfg);

/// "grasp.csv" -> "grasp.partial.csv": the name a file keeps when its run failed.
std::string partialName(const std::string& file);

}  // namespace handsim
