// Where a run or a sweep may write: never `/` or the home folder, never over a folder
// that holds another config's run or files that are not a handsim run's (unless forced).
#pragma once
#include <stdexcept>
#include <string>

namespace handsim {

struct Config;

/// An output folder refused (the message names it and why; `--force` where it helps).
class OutputFolderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Refuses `/` and the home folder ($HOME) as an output folder, whatever `force` says.
/// Throws OutputFolderError.
void refuseSystemFolder(const std::string& dir);

/// Checks `dir` before `handsim run` writes into it: it may be absent, empty, or hold a
/// run of the same config file (cfg.source; it is then replaced). A run of another config
/// or kind, or files a handsim run does not write, are refused unless `force`.
/// Throws OutputFolderError.
void checkRunFolder(const std::string& dir, const Config& cfg, bool force);

}  // namespace handsim
