// Kind `plan`: grasp planning by simulated annealing ([EigenGrasp2009],
// [Ingber1989]; control/simulated_annealing.h) over the hand's pose relative
// to the object (position, axis-angle) and eigengrasp amplitudes (posture),
// with the potential-quality or contact energy of contact/grasp_energy.h on
// virtual contacts (contact_points: box faces of the listed links), a legality
// test (no sampled point of any link's box inside the object or inside the box
// of a link two or more moving joints away), then a fast
// kinematic closing of the best distinct states to contact and their ranking
// by epsilon and volume. Every random draw comes from plan.seed.
// Own section `plan:` {seed, steps, keep_best, distinct_distance, T0, c, d,
// position_lo_mm, position_hi_mm, position_jump_mm, eigengrasps [{name,
// direction {joint: coefficient}, lo, hi}], mu, cone_edges, energy,
// approach_direction (the palm normal in the hand frame, default +z: pre-grasps
// that start inside the object back off against it), execute
// {grasps, config}}.
// Files: grasps.csv (the closed grasps, best first), plan.csv (energy and
// temperature per step). Metrics: best_energy, best_epsilon, best_volume,
// force_closure_grasps, grasps, executed_grasps, held_grasps,
// best_executed_epsilon. plan.execute {grasps, config}: the top-ranked grasps run
// in the dynamics (kind grasp: that config's hand base, contact points, auto-grasp
// and integrator, with this plan's object placed at the planned pose) into
// execute/rank_N; a grasp is held when it is force closure at the run's end.
// Figures: plots/plan_figures.py (energy vs step, planned vs executed epsilon).
#pragma once
#include <cstdint>
#include <vector>

#include "model/simbody.h"

namespace handsim {

class ExperimentKind;
const ExperimentKind& planKind();

struct Config;

/// Test seams of the planner's internals (tests/plan_kind_test.cpp).
namespace plan_testing {

/// The pruned legality, energy and closing against the reference paths (every point,
/// box and part, surfaceQueryExhaustive) on random search states of a kind plan config:
/// half uniform in the search box, half with the hand root within 0.15 m of the
/// object's centre of mass; the first `closings` legal ones are also closed both ways.
struct FastPathComparison {
  int states = 0, legal_states = 0;
  int legality_mismatches = 0;       ///< legal() != the reference
  int energy_mismatches = 0;         ///< finite against infinite
  double max_energy_difference = 0;  ///< |fast − reference| over the states both find finite
  int closed = 0, closing_mismatches = 0;  ///< closed q, contacts or epsilon not the same bits
};
FastPathComparison compareFastPaths(const Config& cfg, int states, std::uint64_t seed, int closings);

/// The pre-grasp of each state as plan.execute runs it (clearPreGrasp): the retreat, the
/// displacement of the hand frame's origin in H, and the deepest start penetration of
/// the execute config's contact spheres (max r − sd, m) before and after.
struct PreGrasp {
  double retreat_m = 0;
  SimTK::Vec3 displacement_H{0};
  double penetration_before_m = 0, penetration_after_m = 0;
};
std::vector<PreGrasp> preGrasps(const Config& cfg, const std::vector<std::vector<double>>& states);

}  // namespace plan_testing

}  // namespace handsim
