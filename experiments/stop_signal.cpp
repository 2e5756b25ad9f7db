#include "experiments/stop_signal.h"

#include <signal.h>

#include <atomic>
#include <cerrno>
#include <cstring>

namespace handsim {

namespace {

// Set by the handler: a lock-free atomic int is async-signal-safe.
std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the stop flag must be lock-free");

extern "C" void onStopSignal(int sig) { g_stop_signal.store(sig, std::memory_order_relaxed); }

// Test only: a signal that arrives at the (n+1)-th poll of stopSignal().
std::atomic<int> g_pending_signal{0};
std::atomic<long> g_polls_left{0};

}  // namespace

Interrupted::Interrupted(int sig, const std::string& what) : std::runtime_error(what), signal(sig) {}

void installStopSignalHandlers() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART | SA_RESETHAND;  // a second signal ends the program at once
  for (int sig : {SIGINT, SIGTERM})
    if (::sigaction(sig, &sa, nullptr) != 0)
      throw std::runtime_error(std::string("sigaction failed (") + std::strerror(errno) + ")");
}

int stopSignal() {
  if (g_pending_signal.load(std::memory_order_relaxed) && g_polls_left.fetch_sub(1) <= 0)
    g_stop_signal.store(g_pending_signal.exchange(0), std::memory_order_relaxed);
  return g_stop_signal.load(std::memory_order_relaxed);
}

void setStopSignalForTest(int sig, long after_polls) {
  g_pending_signal.store(after_polls > 0 ? sig : 0);
  g_polls_left.store(after_polls);
  g_stop_signal.store(after_polls > 0 ? 0 : sig, std::memory_order_relaxed);
}

std::string signalName(int sig) {
  if (sig == SIGINT) return "SIGINT";
  if (sig == SIGTERM) return "SIGTERM";
  return "signal " + std::to_string(sig);
}

void throwIfStopRequested(const std::string& where) {
  const int sig = stopSignal();
  if (sig) throw Interrupted(sig, "interrupted by " + signalName(sig) + " " + where);
}

}  // namespace handsim
