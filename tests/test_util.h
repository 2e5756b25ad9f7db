// Shared helpers for tests: paths to shipped hands, seeded random numbers.
#pragma once
#include <random>
#include <string>

#include "model/hand_model.h"
#include "model/urdf_loader.h"

namespace handsim::test {

inline std::string handPath(const std::string& file) {
  return std::string(HANDSIM_SOURCE_DIR) + "/model/hands/" + file;
}

inline const HandDescription& barrettDescription() {
  static const HandDescription d = loadUrdfFile(handPath("barrett_bh8.urdf"));
  return d;
}

inline const HandDescription& planarDescription() {
  static const HandDescription d = loadUrdfFile(handPath("planar_finger.urdf"));
  return d;
}

/// Deterministic uniform numbers for oracle sweeps.
class Rng {
 public:
  explicit Rng(unsigned seed) : gen_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen_); }

 private:
  std::mt19937_64 gen_;
};

}  // namespace handsim::test
