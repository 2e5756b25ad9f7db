// Progress of long work on a terminal: `handsim run` prints the simulated time, a plan its
// annealing steps and executions, at most a few lines a second, to stderr when it is a
// terminal and the command asked for it; nothing in logs and CI (stderr not a terminal).
#pragma once
#include <chrono>
#include <string>

namespace handsim {

/// Turns the progress lines on for this process when stderr is a terminal (`handsim run`
/// calls it; sweeps keep their own runs-done line, nested runs print nothing).
void enableTerminalProgress();

/// One progress line for a piece of work ("run", "plan: annealing"), overwritten in place
/// (\r), throttled to 4 a second, ended by a newline in done() or the destructor.
class TerminalProgress {
 public:
  explicit TerminalProgress(std::string what);
  ~TerminalProgress();
  TerminalProgress(const TerminalProgress&) = delete;
  TerminalProgress& operator=(const TerminalProgress&) = delete;
  /// `done` of `total` units (simulated seconds, steps ...) with their unit name; the
  /// estimated time left from the rate so far. Never throws.
  void update(double done, double total, const char* unit);
  void done();

 private:
  std::string what_;
  bool on_;
  bool printed_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace handsim
