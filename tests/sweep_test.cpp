// Sweep expansion: product/zip order, stable ids, run k without expanding, shards
// that partition the sweep.
#include "experiments/sweep.h"

#include <gtest/gtest.h>

#include <set>

using namespace handsim;

namespace {
SweepConfig twoByThree(const std::string& mode = "product") {
  SweepConfig s;
  s.present = true;
  s.mode = mode;
  SweepParameter a, b;
  a.path = "a";
  a.values = {"1", "2"};
  b.path = "b.c";
  b.values = {"x", "y", "z"};
  if (mode == "zip") b.values.pop_back();
  s.parameters = {a, b};
  return s;
}
}  // namespace

TEST(Sweep, ProductOrderLastParameterFastest) {
  const auto runs = expandSweep(twoByThree());
  ASSERT_EQ(runs.size(), 6u);
  EXPECT_EQ(runs[0].params[0].second, "1");
  EXPECT_EQ(runs[0].params[1].second, "x");
  EXPECT_EQ(runs[1].params[1].second, "y");
  EXPECT_EQ(runs[3].params[0].second, "2");
  EXPECT_EQ(runs[5].params[1].second, "z");
  std::set<std::string> ids;
  for (const auto& r : runs) ids.insert(r.id);
  EXPECT_EQ(ids.size(), 6u);  // distinct
}

TEST(Sweep, ZipPairsValues) {
  const auto runs = expandSweep(twoByThree("zip"));
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1].params[0].second, "2");
  EXPECT_EQ(runs[1].params[1].second, "y");
}

TEST(Sweep, IdsAreStableAndDependOnlyOnParameters) {
  // FNV-1a-64 of "a=1\nb.c=x\n", computed independently
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : std::string("a=1\nb.c=x\n")) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  EXPECT_EQ(expandSweep(twoByThree())[0].id, buf);
  EXPECT_EQ(runId({{"a", "1"}, {"b.c", "x"}}), buf);
  EXPECT_NE(runId({{"a", "1"}, {"b.c", "y"}}), buf);
}

TEST(Sweep, ShardsPartitionTheSweep) {
  const auto runs = expandSweep(twoByThree());
  for (int n = 1; n <= 7; ++n) {
    std::vector<int> count(runs.size(), 0);
    for (int i = 0; i < n; ++i) {
      const Shard s = parseShard(std::to_string(i) + "/" + std::to_string(n));
      for (const auto& r : runs)
        if (s.contains(r)) ++count[r.index];
    }
    for (int c : count) EXPECT_EQ(c, 1);
  }
}

TEST(Sweep, BadShardSpecsAreRejected) {
  for (const char* bad : {"4/4", "-1/3", "1/0", "a/b", "1/2/3", "2"}) {
    try {
      parseShard(bad);
      FAIL() << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

TEST(Sweep, SizeLimitRefusesBeforeExpanding) {
  SweepConfig s = twoByThree();
  EXPECT_EQ(sweepSize(s), 6u);
  EXPECT_THROW(expandSweep(s, 5), ConfigError);
}

// A sweep keeps no list of its runs: run k is made from the spec when its turn comes,
// and it is expandSweep's k-th run (index, parameters, id), for product and zip sweeps
// and for ranges.
TEST(Sweep, RunAtIsTheExpandedRun) {
  SweepConfig range = twoByThree();
  range.parameters[0].values.clear();
  range.parameters[0].is_range = true;
  range.parameters[0].from = 1;
  range.parameters[0].to = 1000;
  range.parameters[0].log = true;
  range.parameters[0].num = 7;
  for (const SweepConfig& s : {twoByThree(), twoByThree("zip"), range}) {
    const auto runs = expandSweep(s);
    ASSERT_EQ(runs.size(), sweepSize(s));
    for (size_t k = 0; k < runs.size(); ++k) {
      const SweepRun r = sweepRunAt(s, k);
      EXPECT_EQ(r.index, runs[k].index);
      EXPECT_EQ(r.params, runs[k].params);
      EXPECT_EQ(r.id, runs[k].id);
    }
  }
}

TEST(Sweep, ApplyRunSetsPathsAndDropsSweepSection) {
  const YAML::Node root = YAML::Load("a: 0\nb: {c: q}\nsweep: {parameters: []}\n");
  const auto runs = expandSweep(twoByThree());
  const YAML::Node t = applySweepRun(root, runs[4]);
  EXPECT_EQ(t["a"].as<std::string>(), "2");
  EXPECT_EQ(t["b"]["c"].as<std::string>(), "y");
  EXPECT_FALSE(t["sweep"]);
  EXPECT_EQ(root["a"].as<std::string>(), "0");  // the original is untouched
}
