#include "experiments/sweep_driver.h"

#include <signal.h>
#include <cerrno>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <cstdlib>
#include <map>
#include <new>
#include <stdexcept>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "experiments/atomic_file.h"
#include "experiments/csv_writer.h"
#include "experiments/runner.h"
#include "experiments/stop_signal.h"

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace handsim {

namespace {

std::string jsonNumberText(const ordered_json& v) {
  if (v.is_null()) return "nan";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) return formatDouble(v.get<double>());
  return csvField(v.is_string() ? v.get<std::string>() : v.dump());
}

// Finished run meta.json, or null json if absent/unreadable.
ordered_json readMeta(const fs::path& dir) {
  std::error_code ec;
  const fs::path p = dir / "meta.json";
  if (!fs::exists(p, ec)) return nullptr;
  try {
    ordered_json j = ordered_json::parse(readFile(p.string()));
    if (!j.contains("status") || !j.contains("run_id")) return nullptr;
    return j;
  } catch (const std::exception&) {
    return nullptr;
  }
}

// summary.csv from the finished runs, in sweep order.
void writeSummary(const ordered_json& sweep, const std::map<int, ordered_json>& metas, const fs::path& out) {
  std::string s = "run_index,run_id";
  for (const auto& p : sweep["parameters"]) s += "," + csvField(p.get<std::string>());
  s += ",status,t_end_s";
  // the kind's metrics: every name any run reported, in order of first appearance (sweep order)
  std::vector<std::string> names;
  for (const auto& [index, meta] : metas)
    if (meta.contains("metrics") && meta["metrics"].is_object())
      for (const auto& kv : meta["metrics"].items())
        if (std::find(names.begin(), names.end(), kv.key()) == names.end()) names.push_back(kv.key());
  for (const auto& m : names) s += "," + m;
  s += ",reason\n";
  for (const auto& [index, meta] : metas) {
    s += std::to_string(index) + "," + meta["run_id"].get<std::string>();
    for (const auto& v : meta["sweep"]["values"]) s += "," + csvField(v.get<std::string>());
    s += "," + meta["status"].get<std::string>() + "," + jsonNumberText(meta["t_end_s"]);
    for (const auto& m : names) s += "," + jsonNumberText(meta["metrics"].value(m, ordered_json()));
    s += "," + csvField(meta.value("reason", "")) + "\n";
  }
  writeFileAtomic((out / "summary.csv").string(), s, (out / "summary.partial.csv").string());
}

ordered_json sweepJson(const std::string& config_path, const SweepConfig& sc, const std::vector<SweepRun>& runs) {
  ordered_json j;
  j["config"] = fs::weakly_canonical(config_path).string();
  j["mode"] = sc.mode;
  ordered_json params = ordered_json::array();
  for (const auto& p : sc.parameters) params.push_back(p.path);
  j["parameters"] = params;
  j["total_runs"] = runs.size();
  ordered_json list = ordered_json::array();
  for (const auto& r : runs) {
    ordered_json values = ordered_json::array();
    for (const auto& kv : r.params) values.push_back(kv.second);
    list.push_back({{"index", r.index}, {"id", r.id}, {"values", values}});
  }
  j["runs"] = list;
  return j;
}

class Progress {
 public:
  Progress(size_t total) : total_(total), tty_(isatty(STDERR_FILENO)), start_(std::chrono::steady_clock::now()) {}
  void tick(size_t done) {
    std::lock_guard<std::mutex> lock(mu_);
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = el > 0 ? done / el : 0;
    const double eta = rate > 0 ? (total_ - done) / rate : 0;
    // on a terminal only (logs and CI stay quiet), at most 4 updates a second and the last
    if (!tty_ || (done != total_ && el - last_print_s_ < 0.25)) return;
    last_print_s_ = el;
    std::fprintf(stderr, "\rsweep: %zu/%zu runs, %.2f runs/s, ETA %.0f s   ", done, total_, rate, eta);
    if (done == total_) std::fprintf(stderr, "\n");
  }

 private:
  size_t total_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mu_;
  double last_print_s_ = -1;
};

// Test hook: HANDSIM_TEST_EXIT_AFTER_RUNS=N ends the process abruptly after N
// finished runs, as a kill would (no cleanup, no summary).
long exitAfterRuns() {
  const char* v = std::getenv("HANDSIM_TEST_EXIT_AFTER_RUNS");
  return v ? std::atol(v) : -1;
}

// The validated sweep: every run's config parsed before anything is written.
struct PreparedSweep {
  std::vector<SweepRun> runs;
  std::vector<Config> configs;
  ordered_json sweep;  ///< sweep.json
};

PreparedSweep prepareSweep(const std::string& config_path, const SweepOptions& opt) {
  const YAML::Node root = readConfigYaml(config_path);
  const Config base = parseConfig(root, config_path);
  if (!base.sweep.present) throw ConfigError(config_path + ": no 'sweep:' section (use `handsim run` for one run)");
  const size_t n = sweepSize(base.sweep);
  if (n > opt.max_runs_without_yes && !opt.yes) {
    // ~ rows × columns × 20 bytes per run
    const double rows = base.duration_s / base.sample_interval_s + 1;
    const double est_bytes = n * rows * 40 * 20.0;
    throw ConfigError(config_path + ": sweep has " + std::to_string(n) + " runs (estimated output " +
                      std::to_string(static_cast<long long>(est_bytes / 1e9)) +
                      " GB); pass --yes to run more than " + std::to_string(opt.max_runs_without_yes));
  }
  // every run's config is parsed and held before the first run (tens of kB each): a hard bound
  constexpr size_t kMaxSweepRuns = 100000;
  if (n > kMaxSweepRuns)
    throw ConfigError(config_path + ": sweep has " + std::to_string(n) + " runs: at most " + std::to_string(kMaxSweepRuns) +
                      " in one sweep, even with --yes (split it into several configs)");
  PreparedSweep p;
  p.runs = expandSweep(base.sweep);
  // Validate every run's config before writing anything.
  p.configs.reserve(p.runs.size());
  for (const auto& r : p.runs) {
    const YAML::Node tree = applySweepRun(root, r);
    try {
      p.configs.push_back(parseConfig(tree, config_path));
    } catch (const ConfigError& e) {
      throw ConfigError(std::string(e.what()) + " (in sweep run " + std::to_string(r.index) + ")");
    }
  }
  // Model-level checks (names, limits, reachability) for every run this process will do.
  for (size_t i = 0; i < p.runs.size(); ++i) {
    if (opt.shard && !opt.shard->contains(p.runs[i])) continue;
    try {
      validateExperiment(p.configs[i]);
    } catch (const ConfigError& e) {
      throw ConfigError(std::string(e.what()) + " (in sweep run " + std::to_string(p.runs[i].index) + ")");
    }
  }
  p.sweep = sweepJson(config_path, base.sweep, p.runs);
  return p;
}

// Creates DIR/runs and DIR/sweep.json. Race-free when several shards start at
// once (on one or many nodes): the first creates sweep.json (link-based,
// writeFileIfAbsent), the others compare with it.
void initSweepDir(const PreparedSweep& p, const std::string& out_dir) {
  const fs::path out(out_dir);
  fs::create_directories(out / "runs");
  const fs::path sweep_file = out / "sweep.json";
  if (!writeFileIfAbsent(sweep_file.string(), p.sweep.dump(2) + "\n")) {
    const ordered_json old = ordered_json::parse(readFile(sweep_file.string()));
    if (old["runs"] != p.sweep["runs"])
      throw ConfigError(out_dir + " holds a different sweep (sweep.json differs); use another --out");
  }
}

// True if "<host>.<pid>" names a process that may still be running: another
// host's (pids are per node: we cannot tell, so we never touch it) or a live
// pid of this host (kill(pid, 0) succeeds, or fails with EPERM: another user's).
bool tagMayBeAlive(const std::string& tag, const std::string& my_host) {
  const size_t dot = tag.rfind('.');
  if (dot == std::string::npos) return true;
  if (tag.substr(0, dot) != my_host) return true;
  const pid_t pid = static_cast<pid_t>(std::atol(tag.c_str() + dot + 1));
  if (pid <= 0) return true;
  if (pid == getpid()) return false;  // a leftover of an earlier process with our pid
  return kill(pid, 0) == 0 || errno == EPERM;
}

}  // namespace

size_t prepareSweepDir(const std::string& config_path, const SweepOptions& opt) {
  const PreparedSweep p = prepareSweep(config_path, opt);
  initSweepDir(p, opt.out_dir);
  return p.runs.size();
}

namespace {

// The hash of a run's whole resolved config (every default, absolute paths), kept in its
// meta.json: --resume skips a finished run only when its config is unchanged.
std::string configHash(const Config& cfg) { return fnv1a64Hex(configToJson(cfg)); }

// The runs of this shard still to do: with --resume, the finished ones whose resolved
// config hash matches are skipped; a finished run whose config changed is done again.
std::vector<size_t> runsToDo(const PreparedSweep& p, const SweepOptions& opt, const fs::path& out, SweepReport& rep) {
  std::vector<size_t> todo;
  for (size_t i = 0; i < p.runs.size(); ++i) {
    if (opt.shard && !opt.shard->contains(p.runs[i])) continue;
    ++rep.selected;
    if (opt.resume) {
      const ordered_json meta = readMeta(out / "runs" / p.runs[i].id);
      const bool same = !meta.is_null() && meta.contains("sweep") && meta["sweep"].is_object() &&
                        meta["sweep"].value("config_hash", "") == configHash(p.configs[i]);
      if (same) {
        ++rep.skipped;
        continue;
      }
      if (!meta.is_null()) ++rep.stale;
    }
    todo.push_back(i);
  }
  return todo;
}

// Leftovers of killed runs (runs/<id>.tmp.<host>.<pid>/, ours and others') are
// never mistaken for results; those of dead processes of this host are removed.
void removeDeadTempDirs(const fs::path& out, const std::string& my_tag) {
  const std::string my_host = my_tag.substr(0, my_tag.rfind('.'));
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out / "runs")) {
    const std::string name = e.path().filename().string();
    const size_t pos = name.find(".tmp.");
    if (pos == std::string::npos) continue;
    if (tagMayBeAlive(name.substr(pos + 5), my_host)) continue;  // maybe a live concurrent shard
    fs::remove_all(e.path(), ec);
  }
}

ordered_json sweepMeta(const SweepRun& r, const Config& cfg) {
  ordered_json sm;
  sm["run_index"] = r.index;
  sm["run_id"] = r.id;
  sm["config_hash"] = configHash(cfg);
  ordered_json values = ordered_json::array(), paths = ordered_json::array();
  for (const auto& kv : r.params) values.push_back(kv.second);
  for (const auto& kv : r.params) paths.push_back(kv.first);
  sm["values"] = values;
  sm["parameters"] = paths;
  return sm;
}

// A failed run's meta.json (the run could not start, or raised an exception):
// listed in summary.csv with its reason. Throws OutputError.
void writeFailedMeta(const SweepRun& r, const Config& cfg, const fs::path& dir, const std::string& reason) {
  ordered_json meta;
  meta["run_index"] = r.index;
  meta["run_id"] = r.id;
  meta["sweep"] = sweepMeta(r, cfg);
  meta["status"] = "failed";
  meta["t_end_s"] = 0.0;
  meta["reason"] = reason;
  meta["metrics"] = ordered_json::object();
  writeFileAtomic((dir / "meta.json").string(), meta.dump(2) + "\n", (dir / "meta.partial.json").string());
}

// Renames the complete tmp_dir to final_dir. Returns false if neither holds a finished run.
bool commitRunDir(const fs::path& tmp_dir, const fs::path& final_dir) {
  fs::remove_all(final_dir);
  std::error_code rename_ec;
  fs::rename(tmp_dir, final_dir, rename_ec);
  if (!rename_ec) return true;
  // another process (a requeued copy of this task) finished the same run
  // first: its result is identical (deterministic runs), so keep it
  fs::remove_all(tmp_dir, rename_ec);
  if (!readMeta(final_dir).is_null()) return true;
  std::fprintf(stderr, "sweep: %s: cannot complete run (%s)\n", final_dir.c_str(), rename_ec.message().c_str());
  return false;
}

// Test hook: HANDSIM_TEST_THROW_IN_RUN=<run index> makes that run's worker throw
// (std::logic_error), as a bug in a kind would.
void injectThrowForTest(const SweepRun& r) {
  static const char* v = std::getenv("HANDSIM_TEST_THROW_IN_RUN");
  if (v && std::atol(v) == static_cast<long>(r.index))
    throw std::logic_error("injected exception in run " + std::to_string(r.index));
}

// How a run of the sweep ended: done ok, failed (diverged), raised an exception
// (listed as failed with it as reason), or abandoned (the sweep stops: not done).
enum class RunEnd { Ok, Failed, Error, Abandoned };

// One run of the sweep, built in runs/<id><tmp_suffix>/ and renamed to runs/<id>/
// when complete. Throws OutputError (a full disk ...) and Interrupted (a stop
// signal): the sweep stops.
RunEnd runOne(const SweepRun& r, const Config& cfg, const fs::path& out, const std::string& tmp_suffix) {
  const fs::path final_dir = out / "runs" / r.id;
  const fs::path tmp_dir = out / "runs" / (r.id + tmp_suffix);
  fs::remove_all(tmp_dir);
  fs::create_directories(tmp_dir);
  RunOptions ro;
  ro.sweep_meta_json = sweepMeta(r, cfg).dump();
  RunEnd end = RunEnd::Failed;
  try {
    injectThrowForTest(r);
    end = runExperiment(cfg, tmp_dir.string(), ro).ok ? RunEnd::Ok : RunEnd::Failed;
  } catch (const OutputError&) {
    throw;
  } catch (const Interrupted&) {
    throw;
  } catch (const fs::filesystem_error&) {
    throw;  // the output folder, not the run
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    // a run that cannot even start, or that raised an exception, is a failed run, listed with its reason
    writeFailedMeta(r, cfg, tmp_dir, e.what());
    end = RunEnd::Error;
  }
  return commitRunDir(tmp_dir, final_dir) ? end : RunEnd::Failed;
}

// Why the sweep stops before its last run: a stop signal or a fault of the output
// folder (the first one reported wins). Shared by the workers.
struct SweepStop {
  std::atomic<bool> requested{false};
  std::mutex mu;
  int signal = 0;
  std::string reason;
  void set(int sig, const std::string& why) {
    std::lock_guard<std::mutex> lock(mu);
    if (requested.exchange(true)) return;
    signal = sig;
    reason = why;
  }
};

// runOne that never throws: a stop signal or a global fault (the output folder
// cannot be written, memory is exhausted) stops the sweep; anything else fails this
// run only. Removes the temp dir of an abandoned run.
RunEnd runGuarded(const SweepRun& r, const Config& cfg, const fs::path& out, const std::string& tmp_suffix,
                  SweepStop& stop) noexcept {
  const fs::path tmp_dir = out / "runs" / (r.id + tmp_suffix);
  std::error_code ec;
  try {
    return runOne(r, cfg, out, tmp_suffix);
  } catch (const Interrupted& e) {
    stop.set(e.signal, e.what());
  } catch (const OutputError& e) {
    stop.set(0, "run " + r.id + ": " + e.reasonInFolder());
  } catch (const fs::filesystem_error& e) {
    stop.set(0, e.what());
  } catch (const std::bad_alloc&) {
    stop.set(0, "out of memory (std::bad_alloc)");
  } catch (...) {
    stop.set(0, "unknown exception in sweep run " + std::to_string(r.index));
  }
  fs::remove_all(tmp_dir, ec);
  return RunEnd::Abandoned;
}

// summary.csv from the finished runs; the report says why the sweep stopped, if it did.
void finishSweep(const PreparedSweep& prepared, const std::vector<SweepRun>& runs, const fs::path& out, SweepReport& rep) {
  std::map<int, ordered_json> metas;
  for (const auto& r : runs) {
    ordered_json m = readMeta(out / "runs" / r.id);
    if (!m.is_null()) metas[r.index] = m;
  }
  try {
    writeSummary(prepared.sweep, metas, out);
  } catch (const OutputError& e) {
    // the first fault is the one to report; summary.csv is rebuilt by --resume or merge
    if (rep.stop_reason.empty()) rep.stop_reason = e.what();
    rep.summary_written = false;
  }
}

}  // namespace

SweepReport runSweep(const std::string& config_path, const SweepOptions& opt) {
  const PreparedSweep prepared = prepareSweep(config_path, opt);
  const std::vector<SweepRun>& runs = prepared.runs;
  initSweepDir(prepared, opt.out_dir);
  const fs::path out(opt.out_dir);
  SweepReport rep;
  rep.total = runs.size();
  const std::vector<size_t> todo = runsToDo(prepared, opt, out, rep);
  const std::string my_tag = hostPidTag();
  removeDeadTempDirs(out, my_tag);

  int jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  jobs = std::max(1, std::min<int>(jobs, static_cast<int>(std::max<size_t>(todo.size(), 1))));
  std::atomic<size_t> next{0}, done{0}, failed{0}, errors{0};
  const long exit_after = exitAfterRuns();
  Progress progress(todo.size());
  SweepStop stop;
  // no exception leaves a worker (runGuarded is noexcept); a stop lets the current runs end
  auto worker = [&]() noexcept {
    for (size_t k; !stop.requested && (k = next++) < todo.size();) {
      if (const int sig = stopSignal()) {
        stop.set(sig, "interrupted by " + signalName(sig));
        break;
      }
      const RunEnd end = runGuarded(runs[todo[k]], prepared.configs[todo[k]], out, ".tmp." + my_tag, stop);
      if (end == RunEnd::Abandoned) break;
      if (end != RunEnd::Ok) ++failed;
      if (end == RunEnd::Error) ++errors;
      const size_t d = ++done;
      if (exit_after >= 0 && static_cast<long>(d) >= exit_after) std::_Exit(75);
      progress.tick(d);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < jobs; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  rep.ran = done;
  rep.failed = failed;
  rep.errors = errors;
  rep.not_done = todo.size() - done;
  rep.stop_signal = stop.signal;
  rep.stop_reason = stop.reason;
  finishSweep(prepared, runs, out, rep);
  return rep;
}

size_t mergeSweeps(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw std::runtime_error("merge: no sweep directories given");
  ordered_json sweep;
  std::map<int, ordered_json> metas;
  for (const auto& d : dirs) {
    const fs::path sf = fs::path(d) / "sweep.json";
    std::error_code ec;
    if (!fs::exists(sf, ec)) throw std::runtime_error(d + ": no sweep.json (not a sweep output directory)");
    const ordered_json s = ordered_json::parse(readFile(sf.string()));
    if (sweep.is_null()) sweep = s;
    else if (s["runs"] != sweep["runs"])
      throw std::runtime_error(d + ": holds a different sweep than " + dirs.front());
    for (const auto& r : s["runs"]) {
      ordered_json m = readMeta(fs::path(d) / "runs" / r["id"].get<std::string>());
      if (!m.is_null()) metas[r["index"].get<int>()] = m;
    }
  }
  fs::create_directories(out_dir);
  if (!fs::exists(fs::path(out_dir) / "sweep.json"))
    writeFileAtomic((fs::path(out_dir) / "sweep.json").string(), sweep.dump(2) + "\n");
  writeSummary(sweep, metas, out_dir);
  return sweep["runs"].size() - metas.size();
}

}  // namespace handsim
