// Child processes (plot scripts, Chromium, ffmpeg, sbatch) started from an argument
// vector with posix_spawnp: no shell ever parses a name or a path, so a file or folder
// called `x$(touch PWNED)` or `a';touch PWNED;'` is only a name.
#pragma once
#include <string>
#include <vector>

namespace handsim {

/// Where a child's standard output (and error) go.
struct ChildIo {
  std::string stdout_path;       ///< "" inherits ours; "/dev/null" discards
  bool discard_stderr = false;   ///< stderr to /dev/null
};

/// Runs argv[0] (looked up on PATH when it has no '/') with argv, waits, returns its
/// exit status (128 + signal when killed, 127 when it cannot start). Throws
/// std::invalid_argument on an empty argv.
int runProcess(const std::vector<std::string>& argv, const ChildIo& io = {});

/// Runs argv as runProcess does and returns its exit status; its stdout (and its stderr
/// too with `with_stderr`) is read into `out`.
int runCapture(const std::vector<std::string>& argv, std::string& out, bool with_stderr = false);

/// Debian's /usr/bin/python3 (with matplotlib) when present, else "python3" from PATH.
std::string pythonInterpreter();

}  // namespace handsim
