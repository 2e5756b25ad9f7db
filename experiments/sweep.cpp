#include "experiments/sweep.h"

#include <cinttypes>
#include <cstdio>

namespace handsim {

size_t sweepSize(const SweepConfig& s) {
  if (!s.present || s.parameters.empty()) return 0;
  if (s.mode == "zip") return s.parameters[0].size();
  size_t n = 1;
  for (const auto& p : s.parameters) {
    if (n > SIZE_MAX / std::max<size_t>(1, p.size())) return SIZE_MAX;
    n *= p.size();
  }
  return n;
}

std::string fnv1a64Hex(const std::string& text) {
  // FNV-1a 64
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, h);
  return buf;
}

std::string runId(const std::vector<std::pair<std::string, std::string>>& params) {
  std::string text;
  for (const auto& [path, value] : params) text += path + "=" + value + "\n";
  return fnv1a64Hex(text);
}

SweepRun sweepRunAt(const SweepConfig& s, size_t k) {
  const size_t np = s.parameters.size();
  SweepRun r;
  r.index = static_cast<int>(k);
  std::vector<size_t> pick(np);
  // product: last parameter fastest
  size_t rem = k;
  for (size_t p = np; p-- > 0;) {
    const size_t m = s.parameters[p].size();
    pick[p] = s.mode == "zip" ? k : rem % m;
    if (s.mode != "zip") rem /= m;
  }
  r.params.reserve(np);
  for (size_t p = 0; p < np; ++p) r.params.emplace_back(s.parameters[p].path, s.parameters[p].value(pick[p]));
  r.id = runId(r.params);
  return r;
}

std::vector<SweepRun> expandSweep(const SweepConfig& s, size_t max_runs) {
  std::vector<SweepRun> runs;
  const size_t n = sweepSize(s);
  if (n == 0) return runs;
  if (n > max_runs)
    throw ConfigError("sweep has " + std::to_string(n) + " runs, more than the limit " + std::to_string(max_runs));
  runs.reserve(n);
  for (size_t k = 0; k < n; ++k) runs.push_back(sweepRunAt(s, k));
  return runs;
}

Shard parseShard(const std::string& spec) {
  int i = -1, n = -1;
  char extra;
  if (std::sscanf(spec.c_str(), "%d/%d%c", &i, &n, &extra) != 2)
    throw ConfigError("--shard '" + spec + "': expected I/N, e.g. 0/4");
  if (n < 1 || i < 0 || i >= n)
    throw ConfigError("--shard '" + spec + "': need 0 <= I < N (shards are numbered from 0)");
  return {i, n};
}

YAML::Node applySweepRun(const YAML::Node& root, const SweepRun& run) {
  YAML::Node tree = YAML::Clone(root);
  tree.remove("sweep");
  for (const auto& [path, value] : run.params) setConfigPath(tree, path, YAML::Node(value));
  return tree;
}

}  // namespace handsim
