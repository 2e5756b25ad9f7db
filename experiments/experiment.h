// One experiment engine: every kind of experiment (trajectory, grasp, teleop,
// tendon, ...) is an ExperimentKind in one file of experiments/kinds/. A kind
// holds only what is its own: its section of the config, how it builds the
// hand, contacts and controller of one run, its trajectory.csv columns beyond
// the common ones, its extra files and its metrics. The runner
// (experiments/runner.h) owns everything else: the output folder, the CSV
// writer, simulate(), partial and complete files, meta.json, status and exit
// codes; the sweep (experiments/sweep_driver.h) runs any kind unchanged.
// A new kind is one file plus one line in experiments/kinds.cpp.
#pragma once
#include <yaml-cpp/yaml.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/integrators.h"
#include "experiments/config.h"
#include "experiments/csv_writer.h"
#include "model/hand_model.h"

namespace handsim {

class ConfigReader;

/// What a run leaves beyond trajectory.csv and meta.json.
struct RunResults {
  nlohmann::ordered_json metrics = nlohmann::ordered_json::object();  ///< name -> number (summary.csv columns)
  nlohmann::ordered_json meta = nlohmann::ordered_json::object();     ///< extra meta.json entries of the kind
  std::vector<std::pair<std::string, std::string>> files;            ///< (file name, content), written by the runner
  std::string verdict;  ///< one line for the user (e.g. why a grasp is not force closure); meta.json "verdict"
  std::vector<std::string> warnings;  ///< printed by handsim run, meta.json "warnings"
};

/// One run of a kind: built from a Config (checked against the model), then
/// simulated by the runner. Owns its model, state and scratch.
class ExperimentRun {
 public:
  virtual ~ExperimentRun() = default;
  /// The finalized hand (plant) and the initial state (t0 = state().getTime()).
  virtual const HandModel& model() const = 0;
  virtual SimTK::State& state() = 0;
  /// Simulated end time (default: t0 + duration_s).
  virtual double finalTime(const Config& cfg) { return state().getTime() + cfg.duration_s; }
  /// Switching functions for root finding (contacts, clutches ...).
  virtual EventFunctions events() const { return {}; }
  /// trajectory.csv columns after the common ones (time_s, <joint>_q_rad, <joint>_qdot_rad_per_s).
  virtual std::vector<std::string> columns() const = 0;
  /// Fills those columns for one sample (row has columns().size() entries).
  virtual void sample(const SimTK::State& s, double* row) = 0;
  /// After the run (ok or failed): metrics, extra meta entries, extra files.
  /// `final_state` is the last state reached, realized to Velocity, or nullptr
  /// when it cannot be evaluated (a run that diverged to NaN).
  virtual void finish(const SimTK::State* final_state, RunResults& out) = 0;
  /// The run's output folder (set by the runner before finish), for a kind that
  /// runs nested experiments into its subfolders (kind plan: execute/rank_N).
  std::string output_dir;
};

class ExperimentKind {
 public:
  virtual ~ExperimentKind() = default;
  /// The value of `kind:` (and the name of the kind's own section, if any).
  virtual std::string name() const = 0;
  /// The shared top-level sections the kind reads; any other given is refused
  /// ("controller: not used by kind 'grasp'").
  virtual std::vector<std::string> sharedSections() const = 0;
  /// Keys inside shared sections that the kind does not use (dotted, e.g.
  /// "controller.targets_deg"): refused naming the kind.
  virtual std::vector<std::string> unusedKeys() const { return {}; }
  /// Parses the kind's own section `section` (undefined when absent) at path
  /// name(); returns its config and fills `record` (its resolved record).
  /// Kinds without a section return nullptr and refuse a given one.
  virtual std::shared_ptr<const KindConfig> parseOwn(const ConfigReader& r, const YAML::Node& section,
                                                     YAML::Node& record) const = 0;
  /// Cross-section checks after parsing (before any model is built): throws
  /// ConfigError "file:line: key: what".
  virtual void check(const ConfigReader&, const YAML::Node& /*root*/, const Config&) const {}
  /// Names of the kind's output files beyond trajectory.csv and meta.json.
  virtual std::vector<std::string> extraFiles() const { return {}; }
  /// Builds one run, checking every name and value against the model. Throws
  /// ConfigError naming the key before anything is written.
  virtual std::unique_ptr<ExperimentRun> build(const Config& cfg) const = 0;
  /// The plots/ script and its arguments for `--plot` on a run folder (empty for none);
  /// run as an argument vector, never through a shell.
  virtual std::vector<std::string> plotCommand(const std::string& run_dir) const = 0;
};

}  // namespace handsim
