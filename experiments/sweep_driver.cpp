#include "experiments/sweep_driver.h"

#include <signal.h>
#include <cerrno>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <cstdlib>
#include <functional>
#include <exception>
#include <new>
#include <optional>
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

// A finished run's metric names not yet in `names`, appended in its order: the metric
// columns are every name any run reported, in order of first appearance (sweep order).
void addMetricNames(const ordered_json& meta, std::vector<std::string>& names) {
  if (!meta.contains("metrics") || !meta["metrics"].is_object()) return;
  for (const auto& kv : meta["metrics"].items())
    if (std::find(names.begin(), names.end(), kv.key()) == names.end()) names.push_back(kv.key());
}

// A finished run's row of summary.csv with the metric columns `names` ("nan": not reported).
std::string summaryRow(int index, const ordered_json& meta, const std::vector<std::string>& names) {
  std::string row = std::to_string(index) + "," + meta["run_id"].get<std::string>();
  for (const auto& v : meta["sweep"]["values"]) row += "," + csvField(v.get<std::string>());
  row += "," + meta["status"].get<std::string>() + "," + jsonNumberText(meta["t_end_s"]);
  const ordered_json none;
  const bool has_metrics = meta.contains("metrics") && meta["metrics"].is_object();
  for (const auto& m : names) row += "," + jsonNumberText(has_metrics ? meta["metrics"].value(m, none) : none);
  return row + "," + csvField(meta.value("reason", "")) + "\n";
}

// summary.csv's text. meta(k) gives the index and meta.json of the k-th of `count` runs
// in sweep order (null json: not finished). The meta.json files are read twice, one at
// a time (first the metric columns and the text's size, then the rows), so that the
// text is all the memory this takes: no run's meta.json nor row is kept. `rows` is set
// to the number of runs listed.
std::string summaryText(const std::vector<std::string>& parameters, size_t count,
                        const std::function<std::pair<int, ordered_json>(size_t)>& meta, size_t& rows) {
  std::vector<bool> finished(count, false);
  std::vector<std::string> names;
  size_t row_bytes = 0, metric_cells = 0, seen = 0;
  for (size_t k = 0; k < count; ++k) {
    const auto [index, m] = meta(k);
    if (m.is_null()) continue;
    finished[k] = true;
    addMetricNames(m, names);
    // its row with the columns known so far; the later ones are ",nan" in it
    row_bytes += summaryRow(index, m, names).size();
    metric_cells += names.size();
    ++seen;
  }
  std::string header = "run_index,run_id";
  for (const auto& p : parameters) header += "," + csvField(p);
  header += ",status,t_end_s";
  for (const auto& m : names) header += "," + m;
  header += ",reason\n";
  std::string s;
  s.reserve(header.size() + row_bytes + std::string(",nan").size() * (seen * names.size() - metric_cells));
  s += header;
  rows = 0;
  for (size_t k = 0; k < count; ++k) {
    if (!finished[k]) continue;
    const auto [index, m] = meta(k);
    if (m.is_null()) continue;  // another process is doing it again
    s += summaryRow(index, m, names);
    ++rows;
  }
  return s;
}

void writeSummary(const std::string& text, const fs::path& out) {
  writeFileAtomic((out / "summary.csv").string(), text, (out / "summary.partial.csv").string());
}

ordered_json runJson(const SweepRun& r) {
  ordered_json values = ordered_json::array();
  for (const auto& kv : r.params) values.push_back(kv.second);
  ordered_json j;
  j["index"] = r.index;
  j["id"] = r.id;
  j["values"] = values;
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

// The validated sweep. Every run's config was parsed (and, for this process's runs,
// checked against the model) before anything is written, and then dropped: a run's
// config (tens of kB of YAML trees) is resolved again from the file's tree and the
// run's index when its turn comes. A sweep keeps no per-run config, nor a list of its
// runs (sweepRunAt makes one from the spec): its memory does not grow with its size.
struct PreparedSweep {
  std::string config_path;
  YAML::Node root;  ///< the config file's tree, sweep: section included
  SweepConfig spec;
  size_t total = 0;
};

// The config of run `r`. Throws ConfigError naming the run.
Config resolveRun(const PreparedSweep& p, const SweepRun& r) {
  const YAML::Node tree = applySweepRun(p.root, r);
  try {
    return parseConfig(tree, p.config_path);
  } catch (const ConfigError& e) {
    throw ConfigError(std::string(e.what()) + " (in sweep run " + std::to_string(r.index) + ")");
  }
}

PreparedSweep prepareSweep(const std::string& config_path, const SweepOptions& opt) {
  PreparedSweep p;
  p.config_path = config_path;
  p.root = readConfigYaml(config_path);
  const Config base = parseConfig(p.root, config_path);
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
  // a hard bound: sweep.json and summary.csv are built whole in memory (~0.3 kB a run),
  // and every run is one folder of DIR/runs
  constexpr size_t kMaxSweepRuns = 100000;
  if (n > kMaxSweepRuns)
    throw ConfigError(config_path + ": sweep has " + std::to_string(n) + " runs: at most " + std::to_string(kMaxSweepRuns) +
                      " in one sweep, even with --yes (split it into several configs)");
  p.spec = base.sweep;
  p.total = n;
  // Validate every run's config before writing anything, one run at a time (none is
  // kept). As ever, a config error of any run is reported before the model-level checks
  // (names, limits, reachability) of the runs this process will do: the first of each.
  std::exception_ptr model_error;
  for (size_t i = 0; i < n; ++i) {
    const SweepRun r = sweepRunAt(p.spec, i);
    const Config cfg = resolveRun(p, r);
    if (model_error || (opt.shard && !opt.shard->contains(r))) continue;
    try {
      validateExperiment(cfg);
    } catch (const ConfigError& e) {
      model_error = std::make_exception_ptr(ConfigError(std::string(e.what()) + " (in sweep run " + std::to_string(r.index) + ")"));
    } catch (...) {
      model_error = std::current_exception();
    }
  }
  if (model_error) std::rethrow_exception(model_error);
  return p;
}

// sweep.json's text, as ordered_json::dump(2) of {config, mode, parameters, total_runs,
// runs: [{index, id, values}...]} + "\n", made one run at a time.
std::string sweepJsonText(const PreparedSweep& p) {
  ordered_json head;
  head["config"] = fs::weakly_canonical(p.config_path).string();
  head["mode"] = p.spec.mode;
  ordered_json params = ordered_json::array();
  for (const auto& sp : p.spec.parameters) params.push_back(sp.path);
  head["parameters"] = params;
  head["total_runs"] = p.total;
  head["runs"] = ordered_json::array();
  std::string s = head.dump(2);
  const std::string empty_tail = "[]\n}";
  if (p.total == 0 || s.size() < empty_tail.size() || s.compare(s.size() - empty_tail.size(), empty_tail.size(), empty_tail) != 0)
    return s + "\n";
  s.resize(s.size() - empty_tail.size());
  // a run's object, indented to its depth in sweep.json (2 levels of 2 spaces), and ",\n"
  const std::string indent = "    ";
  const auto runText = [&](size_t i) { return runJson(sweepRunAt(p.spec, i)).dump(2); };
  size_t bytes = s.size() + 2 + std::string("  ]\n}\n").size();
  for (size_t i = 0; i < p.total; ++i) {
    const std::string one = runText(i);
    bytes += indent.size() * (1 + std::count(one.begin(), one.end(), '\n')) + one.size() + 2;
  }
  s.reserve(bytes);  // the text once, not a doubling buffer
  s += "[\n";
  for (size_t i = 0; i < p.total; ++i) {
    const std::string one = runText(i);
    s += indent;
    for (const char c : one) {
      s += c;
      if (c == '\n') s += indent;
    }
    s += i + 1 < p.total ? ",\n" : "\n";
  }
  s += "  ]\n}\n";
  return s;
}

// True if sweep.json's `text` lists the runs of this sweep (index, id, values: the
// config's path may differ). Parsed one run at a time: each is compared and dropped.
bool listsSameRuns(const std::string& text, const PreparedSweep& p) {
  bool in_runs = false, runs_seen = false, same = true;
  size_t k = 0;
  const ordered_json::parser_callback_t compare = [&](int depth, ordered_json::parse_event_t event, ordered_json& parsed) {
    if (depth == 1 && event == ordered_json::parse_event_t::key) {
      in_runs = parsed == "runs";
      runs_seen = runs_seen || in_runs;
    } else if (in_runs && depth == 1 && event == ordered_json::parse_event_t::value) {
      same = false;  // "runs" is not a list
    } else if (in_runs && depth == 2 &&
               (event == ordered_json::parse_event_t::object_end || event == ordered_json::parse_event_t::array_end ||
                event == ordered_json::parse_event_t::value)) {
      same = same && k < p.total && parsed == runJson(sweepRunAt(p.spec, k));
      ++k;
      return false;  // compared: not kept
    }
    return true;
  };
  const ordered_json rest = ordered_json::parse(text, compare);  // sweep.json without its runs
  return same && runs_seen && k == p.total;
}

// Creates DIR/runs and DIR/sweep.json. Race-free when several shards start at
// once (on one or many nodes): the first creates sweep.json (link-based,
// writeFileIfAbsent), the others compare with it.
void initSweepDir(const PreparedSweep& p, const std::string& out_dir) {
  const fs::path out(out_dir);
  fs::create_directories(out / "runs");
  const fs::path sweep_file = out / "sweep.json";
  const bool created = writeFileIfAbsent(sweep_file.string(), sweepJsonText(p));  // (the text is freed here)
  if (!created && !listsSameRuns(readFile(sweep_file.string()), p))
    throw ConfigError(out_dir + " holds a different sweep (sweep.json differs); use another --out");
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
  return p.total;
}

namespace {

// The hash of a run's whole resolved config (every default, absolute paths), kept in its
// meta.json: --resume skips a finished run only when its config is unchanged.
std::string configHash(const Config& cfg) { return fnv1a64Hex(configToJson(cfg)); }

// The runs of this shard still to do: with --resume, the finished ones whose resolved
// config hash matches are skipped; a finished run whose config changed is done again.
// (a finished run's config is resolved again for its hash; the others' are not)
std::vector<size_t> runsToDo(const PreparedSweep& p, const SweepOptions& opt, const fs::path& out, SweepReport& rep) {
  std::vector<size_t> todo;
  for (size_t i = 0; i < p.total; ++i) {
    const SweepRun r = sweepRunAt(p.spec, i);
    if (opt.shard && !opt.shard->contains(r)) continue;
    ++rep.selected;
    if (opt.resume) {
      const ordered_json meta = readMeta(out / "runs" / r.id);
      const bool same = !meta.is_null() && meta.contains("sweep") && meta["sweep"].is_object() &&
                        meta["sweep"].value("config_hash", "") == configHash(resolveRun(p, r));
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

// Run `index`'s config, resolved under `mu` (one config is parsed at a time; the
// runs themselves go on in parallel). It was validated before the first run: a failure
// here (out of memory, a file the config names changed) stops the sweep.
std::optional<Config> resolveForRun(const PreparedSweep& p, const SweepRun& r, std::mutex& mu, SweepStop& stop) noexcept {
  try {
    std::lock_guard<std::mutex> lock(mu);
    return resolveRun(p, r);
  } catch (const std::bad_alloc&) {
    stop.set(0, "out of memory (std::bad_alloc)");
  } catch (const std::exception& e) {
    stop.set(0, e.what());
  } catch (...) {
    stop.set(0, "unknown exception in sweep run " + std::to_string(r.index));
  }
  return std::nullopt;
}

// summary.csv from the finished runs; the report says why the sweep stopped, if it did.
void finishSweep(const PreparedSweep& p, const fs::path& out, SweepReport& rep) {
  try {
    std::vector<std::string> paths;
    for (const auto& sp : p.spec.parameters) paths.push_back(sp.path);
    size_t rows = 0;
    writeSummary(summaryText(paths, p.total,
                             [&](size_t k) {
                               const SweepRun r = sweepRunAt(p.spec, k);
                               return std::make_pair(r.index, readMeta(out / "runs" / r.id));
                             },
                             rows),
                 out);
  } catch (const OutputError& e) {
    // the first fault is the one to report; summary.csv is rebuilt by --resume or merge
    if (rep.stop_reason.empty()) rep.stop_reason = e.what();
    rep.summary_written = false;
  }
}

}  // namespace

SweepReport runSweep(const std::string& config_path, const SweepOptions& opt) {
  const PreparedSweep prepared = prepareSweep(config_path, opt);
  initSweepDir(prepared, opt.out_dir);
  const fs::path out(opt.out_dir);
  SweepReport rep;
  rep.total = prepared.total;
  const std::vector<size_t> todo = runsToDo(prepared, opt, out, rep);
  const std::string my_tag = hostPidTag();
  removeDeadTempDirs(out, my_tag);

  int jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  jobs = std::max(1, std::min<int>(jobs, static_cast<int>(std::max<size_t>(todo.size(), 1))));
  std::atomic<size_t> next{0}, done{0}, failed{0}, errors{0};
  const long exit_after = exitAfterRuns();
  Progress progress(todo.size());
  SweepStop stop;
  std::mutex resolve_mu;
  // no exception leaves a worker (runGuarded is noexcept); a stop lets the current runs end
  auto worker = [&]() noexcept {
    for (size_t k; !stop.requested && (k = next++) < todo.size();) {
      if (const int sig = stopSignal()) {
        stop.set(sig, "interrupted by " + signalName(sig));
        break;
      }
      const SweepRun r = sweepRunAt(prepared.spec, todo[k]);
      const std::optional<Config> cfg = resolveForRun(prepared, r, resolve_mu, stop);
      if (!cfg) break;
      const RunEnd end = runGuarded(r, *cfg, out, ".tmp." + my_tag, stop);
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
  finishSweep(prepared, out, rep);
  return rep;
}

size_t mergeSweeps(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw std::runtime_error("merge: no sweep directories given");
  ordered_json sweep;
  for (const auto& d : dirs) {
    const fs::path sf = fs::path(d) / "sweep.json";
    std::error_code ec;
    if (!fs::exists(sf, ec)) throw std::runtime_error(d + ": no sweep.json (not a sweep output directory)");
    const ordered_json s = ordered_json::parse(readFile(sf.string()));
    if (sweep.is_null()) sweep = s;
    else if (s["runs"] != sweep["runs"])
      throw std::runtime_error(d + ": holds a different sweep than " + dirs.front());
  }
  std::vector<std::string> paths;
  for (const auto& p : sweep["parameters"]) paths.push_back(p.get<std::string>());
  // in sweep order; a run finished in several dirs: the last dir's
  std::vector<std::pair<int, std::string>> runs;
  for (const auto& r : sweep["runs"]) runs.emplace_back(r["index"].get<int>(), r["id"].get<std::string>());
  std::sort(runs.begin(), runs.end());
  runs.erase(std::unique(runs.begin(), runs.end(), [](const auto& a, const auto& b) { return a.first == b.first; }), runs.end());
  const auto meta = [&](size_t k) {
    for (auto d = dirs.rbegin(); d != dirs.rend(); ++d) {
      ordered_json m = readMeta(fs::path(*d) / "runs" / runs[k].second);
      if (!m.is_null()) return std::make_pair(runs[k].first, std::move(m));
    }
    return std::make_pair(runs[k].first, ordered_json());
  };
  size_t found = 0;
  const std::string summary = summaryText(paths, runs.size(), meta, found);
  fs::create_directories(out_dir);
  if (!fs::exists(fs::path(out_dir) / "sweep.json"))
    writeFileAtomic((fs::path(out_dir) / "sweep.json").string(), sweep.dump(2) + "\n");
  writeSummary(summary, out_dir);
  return sweep["runs"].size() - found;
}

}  // namespace handsim
