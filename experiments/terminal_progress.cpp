#include "experiments/terminal_progress.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>

namespace handsim {

namespace {
std::atomic<bool> g_enabled{false};
}  // namespace

void enableTerminalProgress() { g_enabled = isatty(STDERR_FILENO) == 1; }

TerminalProgress::TerminalProgress(std::string what)
    : what_(std::move(what)), on_(g_enabled), start_(std::chrono::steady_clock::now()), last_(start_) {}

TerminalProgress::~TerminalProgress() { done(); }

void TerminalProgress::update(double done, double total, const char* unit) {
  if (!on_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(250)) return;
  last_ = now;
  // time left = elapsed × (total − done) / done
  const double elapsed_s = std::chrono::duration<double>(now - start_).count();
  const double left_s = done > 0 ? elapsed_s * (total - done) / done : 0;
  std::fprintf(stderr, "\r%s: %.6g / %.6g %s, %.0f s elapsed, ~%.0f s left   ", what_.c_str(), done, total, unit, elapsed_s,
               left_s);
  std::fflush(stderr);
  printed_ = true;
}

void TerminalProgress::done() {
  if (printed_) std::fprintf(stderr, "\n");
  printed_ = false;
}

}  // namespace handsim
