// Sweep expansion: parameter lists -> runs with stable ids; shards.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "experiments/config.h"

namespace handsim {

struct SweepRun {
  int index = 0;                                          ///< position in the expanded sweep
  std::string id;                                         ///< stable: a hash of the parameters
  std::vector<std::pair<std::string, std::string>> params;  ///< (path, value text) in sweep order
};

/// Cartesian product (first parameter slowest) or zip of the parameter lists.
/// Throws ConfigError when the product exceeds `max_runs`.
std::vector<SweepRun> expandSweep(const SweepConfig& sweep, size_t max_runs = 100000000);

/// Number of runs without expanding them.
size_t sweepSize(const SweepConfig& sweep);

/// Run `index` (< sweepSize) of the sweep, as expandSweep(sweep)[index] but without
/// expanding the others: a sweep keeps no list of its runs.
SweepRun sweepRunAt(const SweepConfig& sweep, size_t index);

/// 16 hex digits of FNV-1a-64 over "path=value\n" for each parameter: the same
/// parameters give the same id on every machine and in every order of execution.
std::string runId(const std::vector<std::pair<std::string, std::string>>& params);

/// FNV-1a 64-bit hash of `text` as 16 hex digits (run ids, resolved-config hashes).
std::string fnv1a64Hex(const std::string& text);

/// A share of a sweep: runs with index % count == index_of_shard. "I/N", 0 <= I < N.
struct Shard {
  int index = 0, count = 1;
  bool contains(const SweepRun& r) const { return r.index % count == index; }
};
/// Parses "I/N". Throws ConfigError for malformed or out-of-range specs.
Shard parseShard(const std::string& spec);

/// The config tree of one run: the sweep section removed, each path set.
YAML::Node applySweepRun(const YAML::Node& root, const SweepRun& run);

}  // namespace handsim
