// SIGINT / SIGTERM as a request to stop: the handler only sets a flag
// (async-signal-safe); runs poll it at every sample and sweeps between runs.
#pragma once
#include <stdexcept>
#include <string>

namespace handsim {

/// Thrown where a run or sweep stops on a signal; the program exits 128 + signal.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int sig, const std::string& what);
  int signal;  ///< SIGINT or SIGTERM
};

/// Installs the SIGINT and SIGTERM handlers (sigaction, SA_RESTART: a
/// signal does not make file I/O fail with EINTR; SA_RESETHAND: a second one kills). Throws
/// std::runtime_error if sigaction fails.
void installStopSignalHandlers();

/// The signal received (SIGINT, SIGTERM), 0 if none.
int stopSignal();

/// Test only: as if `sig` had been received (0 clears), or, with after_polls > 0, as if
/// it came right after that many calls of stopSignal() had returned 0.
void setStopSignalForTest(int sig, long after_polls = 0);

/// "SIGINT", "SIGTERM" or "signal N".
std::string signalName(int sig);

/// Throws Interrupted if a stop signal was received; `where` goes into the message.
void throwIfStopRequested(const std::string& where);

}  // namespace handsim
