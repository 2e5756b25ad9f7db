// handsim command-line program: model, run, sweep, merge. Every kind of
// experiment (trajectory, grasp, teleop, tendon: `kind:` in the config) runs
// through `run` and `sweep`; the old per-kind subcommands only say so.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "experiments/atomic_file.h"
#include "experiments/child_process.h"
#include "experiments/config.h"
#include "experiments/experiment.h"
#include "experiments/runner.h"
#include "experiments/slurm.h"
#include "experiments/stop_signal.h"
#include "experiments/sweep_driver.h"
#include "experiments/terminal_progress.h"
#include "experiments/csv_writer.h"
#include "experiments/output_folder.h"
#include "experiments/view.h"
#include "model/hand_model.h"
#include "model/model_error.h"
#include "model/data_files.h"
#include "model/urdf_loader.h"

namespace {

// Makes the plots of a run or sweep directory: plots/SCRIPT ARGS... with Debian's python3
// + matplotlib, as an argument vector (no shell), the script from the install or source tree.
int plot(std::vector<std::string> script_and_args) {
  script_and_args.front() = handsim::dataFile("plots/" + script_and_args.front());
  script_and_args.insert(script_and_args.begin(), handsim::pythonInterpreter());
  const int rc = handsim::runProcess(script_and_args);
  if (rc != 0) std::cerr << "handsim: error: plotting failed (exit " << rc << "): " << script_and_args[1] << "\n";
  return rc == 0 ? 0 : 2;
}

// Everything the command line sets.
struct Args {
  std::string urdf_path, config_path, out_dir, shard_spec, inertia = "repair";
  bool uncoupled = false, do_plot = false, slurm = false, do_view = false, force = false;
  handsim::ViewOptions view;
  double view_force_scale_mm_per_N = 0;
  std::vector<double> view_png_t_s;
  bool view_mp4 = false;
  int array_size = 0;
  handsim::SweepOptions sweep;
  handsim::SlurmOptions slurm_opt;
  std::vector<std::string> merge_dirs;
  std::string defaultOut() const {
    return out_dir.empty() ? "out/" + std::filesystem::path(config_path).stem().string() : out_dir;
  }
};

int doModel(const Args& a) {
  handsim::ModelOptions opt;
  opt.enforce_mimic = !a.uncoupled;
  handsim::UrdfOptions uo;
  uo.inertia = handsim::inertiaPolicyFromName(a.inertia);
  const handsim::HandDescription desc = handsim::loadUrdfFile(a.urdf_path, uo);
  for (const std::string& w : desc.warnings) std::cerr << "handsim: warning: " << w << "\n";
  handsim::HandModel model(desc, opt);
  model.finalize();
  std::cout << model.summaryJson() << "\n";
  return 0;
}

int doRun(const Args& a) {
  const handsim::Config cfg = handsim::loadConfig(a.config_path);
  if (cfg.sweep.present) std::cerr << "handsim: note: the sweep: section is ignored by `run` (use `sweep`)\n";
  const std::string out = a.defaultOut();
  handsim::checkRunFolder(out, cfg, a.force);
  handsim::installStopSignalHandlers();
  handsim::enableTerminalProgress();
  const handsim::RunOutcome oc = handsim::runExperiment(cfg, out);
  std::cout << "run: " << cfg.kind << " " << oc.status << " at t = " << oc.t_end_s << " s"
            << (oc.ok ? "" : " (" + oc.reason + ")") << ", wall " << oc.wall_time_s << " s -> " << out << "\n";
  for (const auto& [name, v] : oc.metrics.items()) std::cout << "  " << name << " = " << v.dump() << "\n";
  if (!oc.verdict.empty()) std::cout << "  " << oc.verdict << "\n";
  for (const std::string& w : oc.warnings) std::cerr << "handsim: warning: " << w << "\n";
  const std::vector<std::string> plot_cmd = cfg.experiment->plotCommand(out);
  // a signal after the last sample: the run is complete, the exit code still says it was stopped
  if (const int sig = handsim::stopSignal()) return 128 + sig;
  if (a.do_plot && cfg.output.plots && !plot_cmd.empty() && plot(plot_cmd) != 0) return 2;
  if (a.do_view) std::cout << "view: " << handsim::writeRunView(out).html_path << "\n";
  return oc.ok ? 0 : 3;
}

// Writes DIR/view.html and the PNGs asked for (headless Chromium).
int doView(Args a) {
  a.view.force_scale_m_per_N = a.view_force_scale_mm_per_N * 1e-3;
  const handsim::ViewSummary v = handsim::writeRunView(a.out_dir, a.view);
  std::cout << "view: " << v.kind << ", " << v.frames << " frames, " << v.links << " links, " << v.objects
            << " objects, peak " << v.peak_fn_N << " N at t = " << v.peak_time_s << " s, arrows "
            << v.force_scale_m_per_N * 1e3 << " mm/N -> " << v.html_path << "\n";
  for (double t : a.view_png_t_s) {
    const std::string png = (std::filesystem::path(a.out_dir) / ("view_t" + handsim::formatDouble(t) + ".png")).string();
    handsim::screenshotView(v.html_path, "t=" + handsim::formatDouble(t), png);
    std::cout << "png: " << png << "\n";
  }
  if (a.view_mp4) {
    const std::string mp4 = (std::filesystem::path(a.out_dir) / "view.mp4").string();
    handsim::recordViewMp4(v.html_path, mp4, std::min(v.frames, 150));
    std::cout << "mp4: " << mp4 << "\n";
  }
  return 0;
}

int doSlurm(Args a, bool array_size_given) {
  if (array_size_given) a.slurm_opt.array_size = a.array_size;
  a.sweep.out_dir = a.defaultOut();
  const handsim::SlurmSubmission sub = handsim::writeSlurmSweep(a.config_path, a.sweep, a.slurm_opt);
  std::cout << "slurm: " << sub.total_runs << " runs as an array of " << sub.array_size << " tasks: "
            << sub.sweep_sbatch_path << ", then " << sub.merge_sbatch_path << "\n";
  if (!sub.array_job_id.empty())
    std::cout << "submitted array job " << sub.array_job_id << "\nsubmitted merge job " << sub.merge_job_id
              << " (afterok:" << sub.array_job_id << ")\n";
  return 0;
}

// The sweep's exit code, with a message when it stopped early or a run raised an error.
int sweepExitCode(const Args& a, const handsim::SweepReport& r) {
  const std::string resume = "`handsim sweep " + a.config_path + " --out " + a.sweep.out_dir + " --resume` continues";
  const int sig = r.stop_signal ? r.stop_signal : handsim::stopSignal();
  if (sig) {
    std::cerr << "handsim: sweep interrupted by " << handsim::signalName(sig) << ": " << r.not_done
              << " runs not done (their temp folders removed); " << resume << "\n";
    return 128 + sig;
  }
  if (!r.stop_reason.empty()) {
    std::cerr << "handsim: error: sweep stopped: " << r.stop_reason << "; " << r.not_done
              << " runs not done; free space (or fix the output folder), then " << resume << "\n";
    return 5;
  }
  if (r.errors) {
    std::cerr << "handsim: error: " << r.errors << " runs raised an error (failed, reason in summary.csv)\n";
    return 3;
  }
  if (a.do_plot && plot({"sweep_figures.py", a.sweep.out_dir, "--out", a.sweep.out_dir}) != 0) return 2;
  return 0;
}

int doSweep(Args a) {
  if (!a.shard_spec.empty()) a.sweep.shard = handsim::parseShard(a.shard_spec);
  a.sweep.out_dir = a.defaultOut();
  handsim::refuseSystemFolder(a.sweep.out_dir);
  handsim::installStopSignalHandlers();
  const handsim::SweepReport r = handsim::runSweep(a.config_path, a.sweep);
  std::cout << "sweep: " << r.selected << " of " << r.total << " runs selected, " << r.ran << " ran, " << r.skipped
            << " skipped (complete)" << (r.stale ? ", " + std::to_string(r.stale) + " re-run (config changed)" : "")
            << ", " << r.failed << " failed -> " << a.sweep.out_dir << "\n";
  return sweepExitCode(a, r);
}

int doMerge(const Args& a) {
  const std::string out = a.out_dir.empty() ? a.merge_dirs.front() : a.out_dir;
  const size_t missing = handsim::mergeSweeps(a.merge_dirs, out);
  std::cout << "merge: summary.csv in " << out << (missing ? ", " + std::to_string(missing) + " runs missing" : "") << "\n";
  return missing ? 4 : 0;
}

void addSweepOptions(CLI::App* sweep_cmd, Args& a, CLI::Option*& array_opt) {
  sweep_cmd->add_option("CONFIG", a.config_path, "YAML config with a sweep: section")->required();
  sweep_cmd->add_option("--out", a.out_dir, "Output directory (default: out/<config name>)");
  sweep_cmd->add_option("--jobs,-j", a.sweep.jobs, "Parallel runs (default: all cores)")->check(CLI::NonNegativeNumber);
  sweep_cmd->add_option("--shard", a.shard_spec, "Run only shard I of N (I/N, 0 <= I < N)");
  sweep_cmd->add_flag("--resume", a.sweep.resume, "Skip runs already complete in DIR");
  sweep_cmd->add_flag("--yes", a.sweep.yes, "Allow very large sweeps");
  sweep_cmd->add_flag("--plot", a.do_plot, "Also make the sweep figures (plots/sweep_figures.py)");
  auto* slurm_flag = sweep_cmd->add_flag("--slurm", a.slurm, "Write DIR/sweep.sbatch (a Slurm job array) and DIR/merge.sbatch instead of running");
  array_opt = sweep_cmd->add_option("--array-size", a.array_size, "Slurm array tasks (default: min(runs, 100))")->needs(slurm_flag);
  sweep_cmd->add_option("--partition", a.slurm_opt.partition, "Slurm partition")->needs(slurm_flag);
  sweep_cmd->add_option("--time", a.slurm_opt.time_limit, "Slurm time limit per task (e.g. 1:00:00)")->needs(slurm_flag);
  sweep_cmd->add_option("--cpus-per-task", a.slurm_opt.cpus_per_task, "CPUs (and --jobs) per Slurm task (default 1)")->needs(slurm_flag);
  sweep_cmd->add_flag("--submit", a.slurm_opt.submit, "Submit the array with sbatch, then merge.sbatch after it (afterok)")->needs(slurm_flag);
  slurm_flag->excludes(sweep_cmd->get_option("--shard"))->excludes(sweep_cmd->get_option("--jobs"));
}

// Levenshtein distance (for "did you mean").
size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// The nearest of `names` to `word` when it is close enough to be a typo ("" if none).
std::string nearest(const std::string& word, const std::vector<std::string>& names) {
  std::string best;
  size_t best_d = std::max<size_t>(2, word.size() / 3) + 1;
  for (const std::string& n : names)
    if (const size_t d = editDistance(word, n); d < best_d) {
      best_d = d;
      best = n;
    }
  return best;
}

// The long option names of a (sub)command, with their dashes.
std::vector<std::string> longOptions(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* o : app.get_options())
    for (const std::string& n : o->get_lnames()) names.push_back("--" + n);
  return names;
}

// CLI11's message, with an unknown command or flag named and the nearest one suggested.
std::string parseErrorMessage(CLI::App& app, int argc, char** argv, const std::string& what) {
  std::vector<std::string> commands;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) commands.push_back(sub->get_name());
  if (argc < 2 || argv[1][0] == '-') {
    if (argc < 2) return "no command given: one of model, run, sweep, merge, view";
  } else if (std::find(commands.begin(), commands.end(), argv[1]) == commands.end()) {
    const std::string near = nearest(argv[1], commands);
    return "unknown command '" + std::string(argv[1]) + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)") +
           ": one of model, run, sweep, merge, view";
  }
  // an unknown flag of the command given
  const CLI::App* sub = argc >= 2 && argv[1][0] != '-' ? app.get_subcommand(argv[1]) : &app;
  const std::vector<std::string> known = longOptions(*sub);
  for (int i = 2; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0 || arg == "--") continue;
    arg = arg.substr(0, arg.find('='));
    if (std::find(known.begin(), known.end(), arg) != known.end()) continue;
    const std::string near = nearest(arg, known);
    return "unknown option '" + arg + "' for `handsim " + sub->get_name() + "`" +
           (near.empty() ? "" : " (did you mean '" + near + "'?)");
  }
  return what;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"handsim: model and control multi-fingered robot hands (Simbody)"};
  app.set_version_flag("--version", std::string(HANDSIM_VERSION) + " (" + HANDSIM_GIT_REV + ")");
  app.require_subcommand(1);
  Args a;
  auto* model_cmd = app.add_subcommand("model", "Load a URDF hand and print its summary as JSON");
  model_cmd->add_option("URDF", a.urdf_path, "URDF file")->required();
  model_cmd->add_flag("--uncoupled", a.uncoupled, "Treat <mimic> joints as independent DOFs");
  model_cmd->add_option("--inertia", a.inertia, "Unphysical inertia tensors: repair (nearest physical, with a warning) or strict (refuse)")
      ->check(CLI::IsMember({"repair", "strict"}));
  auto* run_cmd = app.add_subcommand("run", "Run one experiment config (any kind): DIR/trajectory.csv, the kind's files, DIR/meta.json");
  run_cmd->add_option("CONFIG", a.config_path, "YAML config (or a run's meta.json)")->required();
  run_cmd->add_option("--out", a.out_dir, "Output directory (default: out/<config name>)");
  run_cmd->add_flag("--plot", a.do_plot, "Also make the kind's figures (plots/)");
  run_cmd->add_flag("--view", a.do_view, "Also write DIR/view.html (handsim view)");
  run_cmd->add_flag("--force", a.force, "Write into DIR even if it holds another config's run or other files");
  auto* sweep_cmd = app.add_subcommand("sweep", "Run a parameter sweep (any kind): DIR/runs/<id>/..., DIR/summary.csv");
  CLI::Option* array_opt = nullptr;
  addSweepOptions(sweep_cmd, a, array_opt);
  auto* merge_cmd = app.add_subcommand("merge", "Join the finished runs of sweep shards into one summary.csv");
  merge_cmd->add_option("DIR", a.merge_dirs, "Sweep output directories")->required();
  merge_cmd->add_option("--out", a.out_dir, "Where to write summary.csv (default: the first DIR)");
  auto* view_cmd = app.add_subcommand("view", "Write DIR/view.html: a 3-D view of a run folder (hand, objects, contact forces), offline");
  view_cmd->add_option("DIR", a.out_dir, "Run folder (of `handsim run`, or DIR/runs/<id> of a sweep)")->required();
  view_cmd->add_option("--force-scale-mm-per-N", a.view_force_scale_mm_per_N, "Arrow length per newton (default: 40 mm at the peak force)")
      ->check(CLI::PositiveNumber);
  view_cmd->add_option("--png", a.view_png_t_s, "Also render DIR/view_t<T>.png at time T (s; plan: grasp rank) with headless Chromium (repeatable)")
      ->expected(1)
      ->check(CLI::Validator(
          [](std::string& v) {
            double t = 0;
            try {
              t = std::stod(v);
            } catch (const std::exception&) {
              return std::string("expected a time in seconds (a number >= 0), got '" + v + "'");
            }
            return std::isfinite(t) && t >= 0 ? std::string() : "expected a finite time in seconds >= 0, got '" + v + "'";
          },
          "TIME"));
  view_cmd->add_flag("--mp4", a.view_mp4, "Also render DIR/view.mp4 (6 s, up to 150 frames; headless Chromium + ffmpeg)");
  // The per-kind programs of earlier releases: `run` does them all now.
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::ParseError& e) {
    std::cerr << "handsim: error: " << parseErrorMessage(app, argc, argv, e.what()) << " (handsim --help lists the commands)\n";
    return 1;
  }

  try {
    if (*model_cmd) return doModel(a);
    if (*run_cmd) return doRun(a);
    if (*sweep_cmd) return a.slurm ? doSlurm(a, array_opt->count() > 0) : doSweep(a);
    if (*merge_cmd) return doMerge(a);
    if (*view_cmd) return doView(a);
  } catch (const handsim::Interrupted& e) {
    std::cerr << "handsim: " << e.what() << " (meta.json says interrupted; what was written is kept as *.partial.*)\n";
    return 128 + e.signal;
  } catch (const handsim::OutputError& e) {
    std::cerr << "handsim: error: " << e.what() << " (meta.json says failed when it could be written; partial files are kept as *.partial.*)\n";
    return 5;
  } catch (const std::bad_alloc&) {
    std::cerr << "handsim: error: out of memory (a count or size in the input too large for this machine?)\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "handsim: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
