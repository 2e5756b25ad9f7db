#include "experiments/runner.h"

#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>

#include "sim/integrators.h"
#include "experiments/atomic_file.h"
#include "experiments/csv_writer.h"
#include "experiments/experiment.h"
#include "experiments/stop_signal.h"
#include "experiments/terminal_progress.h"

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace handsim {

double RunOutcome::metric(const std::string& name) const {
  const auto it = metrics.find(name);
  return it == metrics.end() || !it->is_number() ? NAN : it->get<double>();
}

std::string partialName(const std::string& file) {
  const fs::path p(file);
  return p.stem().string() + ".partial" + p.extension().string();
}

void validateExperiment(const Config& cfg) { cfg.experiment->build(cfg); }

namespace {

// The moving joints (a mobilizer of their own): the common trajectory.csv columns.
std::vector<int> movingJoints(const HandModel& model) {
  std::vector<int> moving;
  const auto& joints = model.joints();
  for (size_t j = 0; j < joints.size(); ++j)
    if (joints[j].type != JointType::Fixed) moving.push_back(static_cast<int>(j));
  return moving;
}

// A file name with no folder part ("." and ".." excluded): all a meta.json may make us remove.
bool isPlainFileName(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos && name.find('\0') == std::string::npos;
}

// A previous run's files in out_dir must never pass for this run's results.
void clearOutputs(const fs::path& dir, const ExperimentKind& kind) {
  fs::create_directories(dir);
  std::vector<std::string> names{"meta.json", "config.yaml", "trajectory.csv", "trajectory.csv.partial"};
  for (const auto& f : kind.extraFiles()) names.push_back(f);
  const size_t n = names.size();
  for (size_t i = 0; i < n; ++i) names.push_back(partialName(names[i]));
  // and what the folder's last run wrote (its meta.json's "files": plain names in this folder only)
  ordered_json old;
  try {
    std::error_code ec;
    if (fs::exists(dir / "meta.json", ec)) old = ordered_json::parse(readFile((dir / "meta.json").string()), nullptr, false);
  } catch (const std::runtime_error&) {
    // unreadable: nothing listed to remove
  }
  if (old.is_object() && old.contains("files") && old["files"].is_object())
    for (const auto& [name, written] : old["files"].items())
      for (const ordered_json& f : {ordered_json(name), written})
        if (f.is_string() && isPlainFileName(f.get<std::string>())) names.push_back(f.get<std::string>());
  for (const auto& f : names) fs::remove(dir / f);
}

// The last sampled state with finite q, u: meta.json's last_good_state if the run fails.
struct LastGood {
  double t = NAN;
  std::vector<double> q, u;
  void add(const SimTK::State& s, const HandModel& model, const std::vector<int>& moving) {
    for (int j : moving) {
      const int i = model.joints()[j].q_index;
      if (!std::isfinite(s.getQ()[i]) || !std::isfinite(s.getU()[i])) return;
    }
    t = s.getTime();
    q.clear();
    u.clear();
    for (int j : moving) q.push_back(s.getQ()[model.joints()[j].q_index]);
    for (int j : moving) u.push_back(s.getU()[model.joints()[j].q_index]);
  }
  ordered_json json(const HandModel& model, const std::vector<int>& moving) const {
    ordered_json lg;  // null if no sample was finite
    if (!std::isfinite(t)) return lg;
    lg["time_s"] = t;
    ordered_json qj, uj;
    for (size_t i = 0; i < moving.size(); ++i) {
      qj[model.joints()[moving[i]].name] = q[i];
      uj[model.joints()[moving[i]].name] = u[i];
    }
    lg["q_rad"] = qj;
    lg["u_rad_per_s"] = uj;
    return lg;
  }
};

ordered_json integratorJson(const Config& cfg, const IntegratorStats& st) {
  ordered_json j;
  j["name"] = cfg.integrator.name;
  j["accuracy"] = cfg.integrator.accuracy;
  j["steps"] = st.steps;
  j["rhs_evaluations"] = st.rhs_evaluations;
  j["jacobian_evaluations"] = st.jacobian_evaluations;
  j["error_test_failures"] = st.error_test_failures;
  j["convergence_failures"] = st.convergence_failures;
  j["projections"] = st.projections;
  j["root_events"] = st.root_events;
  j["extrema_located"] = st.monitor_roots;
  return j;
}

SimulationOptions simulationOptions(const Config& cfg, ExperimentRun& run) {
  SimulationOptions so;
  so.integrator = integratorFromName(cfg.integrator.name);
  so.accuracy = cfg.integrator.accuracy;
  so.abs_tolerance_scale = cfg.integrator.abs_tolerance_scale;
  so.t_final_s = run.finalTime(cfg);
  so.sample_dt_s = cfg.sample_interval_s;
  so.max_steps = cfg.integrator.max_steps;
  so.min_step_s = cfg.integrator.min_step_s;
  so.events = run.events();
  return so;
}

// meta.json's first entries: the sweep's run id and parameters, the toolkit version, the kind.
ordered_json metaHead(const Config& cfg, const RunOptions& options) {
  ordered_json meta;
  if (!options.sweep_meta_json.empty()) {
    const ordered_json sm = ordered_json::parse(options.sweep_meta_json);
    meta["run_index"] = sm["run_index"];
    meta["run_id"] = sm["run_id"];
    meta["sweep"] = sm;
  }
  meta["handsim_version"] = HANDSIM_VERSION;
  meta["git_revision"] = HANDSIM_GIT_REV;
  meta["kind"] = cfg.kind;
  std::error_code ec;
  const fs::path config_file = fs::weakly_canonical(fs::absolute(cfg.source, ec), ec);
  meta["config_file"] = cfg.source.empty() ? std::string() : ec ? cfg.source : config_file.string();
  return meta;
}

// meta.json: what ran, how it ended, what it wrote, the integrator's work, the metrics, the resolved config.
ordered_json metaJson(const Config& cfg, const RunOptions& options, const RunOutcome& out, const std::string& traj,
                      const ordered_json& files, size_t samples, const ordered_json& last_good,
                      const SimulationResult& sim, const RunResults& res,
                      const std::vector<std::string>& hand_warnings) {
  ordered_json meta = metaHead(cfg, options);
  meta["status"] = out.status;
  meta["t_end_s"] = out.t_end_s;
  meta["reason"] = out.reason;
  meta["trajectory"] = fs::path(traj).filename().string();
  meta["trajectory_complete"] = out.ok;
  meta["files"] = files;
  meta["samples"] = samples;
  if (!out.ok) meta["last_good_state"] = last_good;
  meta["integrator"] = integratorJson(cfg, sim.stats);
  meta["metrics"] = out.metrics;
  if (!res.verdict.empty()) meta["verdict"] = res.verdict;
  // what the URDF loader accepted with a change (repaired inertias, skipped meshes)
  if (!hand_warnings.empty()) meta["hand_warnings"] = hand_warnings;
  if (!out.warnings.empty()) meta["warnings"] = out.warnings;
  for (const auto& [k, v] : res.meta.items()) meta[k] = v;
  meta["config"] = ordered_json::parse(configToJson(cfg));
  meta["wall_time_s"] = out.wall_time_s;
  return meta;
}

// An integration is inaccurate when a run at a tenth of its accuracy moves a joint by
// more than this many times the accuracy (rad or m): the global error then exceeds
// the relative tolerance asked for by an order of magnitude on O(1) joint angles.
constexpr double kAccuracyCheckFactor = 10;

// integrator.check_accuracy: the same run at accuracy / 10, its moving joints compared
// with the run's at every sample: max |Δq| estimates the run's global error.
ordered_json accuracyCheck(const Config& cfg, const std::vector<std::vector<double>>& q_run, RunOutcome& out) {
  Config tight = cfg;
  tight.integrator.accuracy = cfg.integrator.accuracy / 10;
  std::unique_ptr<ExperimentRun> run = cfg.experiment->build(tight);
  const std::vector<int> moving = movingJoints(run->model());
  size_t k = 0;
  double max_dq = 0;
  const SimulationResult sim = simulate(run->model(), run->state(), simulationOptions(tight, *run), [&](const SimTK::State& s) {
    for (size_t j = 0; k < q_run.size() && j < moving.size(); ++j)
      max_dq = std::max(max_dq, std::abs(s.getQ()[run->model().joints()[moving[j]].q_index] - q_run[k][j]));
    ++k;
  });
  ordered_json j;
  j["accuracy"] = tight.integrator.accuracy;
  j["status"] = sim.status == RunStatus::Ok ? "ok" : "failed";
  j["max_joint_difference"] = max_dq;
  j["samples_compared"] = std::min(k, q_run.size());
  const bool inaccurate = sim.status != RunStatus::Ok || max_dq > kAccuracyCheckFactor * cfg.integrator.accuracy;
  j["verdict"] = inaccurate ? "inaccurate" : "consistent";
  if (inaccurate)
    out.warnings.push_back("integrator " + cfg.integrator.name + " at accuracy " + formatDouble(cfg.integrator.accuracy) +
                           ": a run at " + formatDouble(tight.integrator.accuracy) + " differs by " + formatDouble(max_dq) +
                           " (rad or m) in the joints: the trajectory is not accurate; tighten integrator.accuracy or use cvode");
  return j;
}

// A fault inside the sample callback, remembered as the cause (the integrators may
// turn a throw into a failed run): a stop signal or a failed write of trajectory.csv.
struct SampleFault {
  std::exception_ptr cause;
  double t_s = 0;  ///< time of the last sample taken
  // Throws Interrupted if a stop signal came.
  void checkStop(double t) {
    t_s = t;
    if (const int sig = stopSignal()) {
      cause = std::make_exception_ptr(Interrupted(sig, "interrupted by " + signalName(sig) + " at t = " + formatDouble(t) + " s"));
      std::rethrow_exception(cause);
    }
  }
  // Calls write(), remembering an OutputError it throws.
  template <class F>
  void write(F&& write) {
    try {
      write();
    } catch (const OutputError&) {
      cause = std::current_exception();
      throw;
    }
  }
};

// meta.json of a run cut short by a fault of the output folder or a stop signal:
// status failed (or interrupted), the reason, the trajectory as kept. Best effort:
// on a full disk it may itself fail (then meta.partial.json keeps what was written).
void writeAbortMeta(const fs::path& dir, const Config& cfg, const RunOptions& options, const std::string& status,
                    const std::string& reason, const std::string& traj, size_t samples, double t_s) {
  ordered_json meta = metaHead(cfg, options);
  meta["status"] = status;
  meta["t_end_s"] = t_s;
  meta["reason"] = reason;
  meta["trajectory"] = fs::path(traj).filename().string();
  meta["trajectory_complete"] = fs::path(traj).filename() == "trajectory.csv";
  meta["samples"] = samples;
  meta["metrics"] = ordered_json::object();
  meta["config"] = ordered_json::parse(configToJson(cfg));
  try {
    writeFileAtomic((dir / "meta.json").string(), meta.dump(2) + "\n", (dir / partialName("meta.json")).string());
  } catch (const OutputError&) {
  }
}

// Ends a run on `fault` (an OutputError or Interrupted): keeps the trajectory as
// trajectory.partial.csv (unless already complete), records why in meta.json, rethrows.
[[noreturn]] void abortRun(const fs::path& dir, CsvWriter& csv, const Config& cfg, const RunOptions& options,
                           const std::exception_ptr& fault, double t_s) {
  const std::string traj = csv.abandon();
  std::string status = "failed", reason;
  try {
    std::rethrow_exception(fault);
  } catch (const OutputError& e) {
    reason = e.reasonInFolder();
  } catch (const Interrupted& e) {
    status = "interrupted";
    reason = e.what();
  }
  writeAbortMeta(dir, cfg, options, status, reason, traj, csv.rows(), t_s);
  std::rethrow_exception(fault);
}

}  // namespace

RunOutcome runExperiment(const Config& cfg, const std::string& out_dir, const RunOptions& options) {
  const auto wall0 = std::chrono::steady_clock::now();
  const ExperimentKind& kind = *cfg.experiment;
  std::unique_ptr<ExperimentRun> run = kind.build(cfg);
  const HandModel& model = run->model();
  const std::vector<int> moving = movingJoints(model);

  // time; q, q̇ of every moving joint; then the kind's columns
  std::vector<std::string> header{"time_s"};
  // units by joint type: rad (revolute, continuous) or m (prismatic)
  auto prismatic = [&](int j) { return model.joints()[j].type == JointType::Prismatic; };
  for (int j : moving) header.push_back(model.joints()[j].name + (prismatic(j) ? "_q_m" : "_q_rad"));
  for (int j : moving) header.push_back(model.joints()[j].name + (prismatic(j) ? "_qdot_m_per_s" : "_qdot_rad_per_s"));
  const size_t common = header.size();
  for (const auto& c : run->columns()) header.push_back(c);

  const fs::path dir(out_dir);
  clearOutputs(dir, kind);
  CsvWriter csv((dir / "trajectory.csv").string(), header);
  std::vector<double> row(header.size());
  LastGood last_good;
  std::vector<std::vector<double>> q_samples;  // for integrator.check_accuracy
  SampleFault fault;  // a failed write or a stop signal in onSample: the run is abandoned
  TerminalProgress progress("run: " + cfg.kind);
  const double t_final_s = run->finalTime(cfg);
  auto onSample = [&](const SimTK::State& s) {
    fault.checkStop(s.getTime());
    progress.update(s.getTime(), t_final_s, "s simulated");
    last_good.add(s, model, moving);
    if (cfg.integrator.check_accuracy) {
      q_samples.emplace_back();
      for (int j : moving) q_samples.back().push_back(s.getQ()[model.joints()[j].q_index]);
    }
    size_t c = 0;
    row[c++] = s.getTime();
    for (int j : moving) row[c++] = s.getQ()[model.joints()[j].q_index];
    for (int j : moving) row[c++] = s.getU()[model.joints()[j].q_index];
    run->sample(s, row.data() + common);
    fault.write([&] { csv.row(row); });
  };
  SimulationResult sim;
  try {
    sim = simulate(model, run->state(), simulationOptions(cfg, *run), onSample);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(cfg.source + ": integrator: " + e.what());
  } catch (...) {
    if (!fault.cause) throw;
  }
  progress.done();
  if (fault.cause) abortRun(dir, csv, cfg, options, fault.cause, fault.t_s);

  RunOutcome out;
  out.ok = sim.status == RunStatus::Ok;
  out.status = out.ok ? "ok" : "failed";
  out.t_end_s = sim.t_end_s;
  out.reason = sim.reason;
  // a failed write from here on: the trajectory kept as partial, meta.json says why (abortRun rethrows)
  auto guarded = [&](auto&& write) {
    try {
      return write();
    } catch (const OutputError&) {
      abortRun(dir, csv, cfg, options, std::current_exception(), sim.t_end_s);
    }
  };
  const std::string traj = guarded([&] { return out.ok ? csv.finish() : csv.abandon(); });
  // the last state, unless it diverged beyond evaluation
  const SimTK::State* last = &run->state();
  try {
    model.system().realize(run->state(), SimTK::Stage::Velocity);
  } catch (const std::exception&) {
    last = nullptr;
  }
  RunResults res;
  run->output_dir = dir.string();
  try {
    run->finish(last, res);
  } catch (const Interrupted& e) {
    // a stop signal in the kind's own work (a search, a nested run): the trajectory stays, meta.json says why
    writeAbortMeta(dir, cfg, options, "interrupted", e.what(), traj, csv.rows(), sim.t_end_s);
    throw;
  } catch (const std::bad_alloc&) {
    const std::string why = "out of memory in the " + cfg.kind + " kind's work after the simulation (a count or size in " +
                            cfg.source + " too large for this machine?)";
    writeAbortMeta(dir, cfg, options, "failed", why, traj, csv.rows(), sim.t_end_s);
    throw std::runtime_error(why);
  }
  if (cfg.integrator.check_accuracy && out.ok) res.meta["accuracy_check"] = accuracyCheck(cfg, q_samples, out);
  out.metrics = res.metrics;
  out.verdict = res.verdict;
  out.warnings.insert(out.warnings.begin(), res.warnings.begin(), res.warnings.end());
  ordered_json files;
  files["trajectory.csv"] = fs::path(traj).filename().string();
  for (const auto& file : res.files) {
    // named copies, not structured bindings: C++17 lambdas cannot capture those (clang refuses)
    const std::string& name = file.first;
    const std::string& content = file.second;
    const std::string written = out.ok ? name : partialName(name);
    guarded([&] { writeFileAtomic((dir / written).string(), content, (dir / partialName(name)).string()); });
    files[name] = written;
  }
  guarded([&] { writeFileAtomic((dir / "config.yaml").string(), configToYaml(cfg), (dir / partialName("config.yaml")).string()); });
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  const ordered_json meta =
      metaJson(cfg, options, out, traj, files, csv.rows(), out.ok ? ordered_json() : last_good.json(model, moving), sim, res,
               model.description().warnings);
  guarded([&] { writeFileAtomic((dir / "meta.json").string(), meta.dump(2) + "\n", (dir / partialName("meta.json")).string()); });
  return out;
}

}  // namespace handsim
