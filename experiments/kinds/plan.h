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
// direction {joint: coefficient}, lo, hi}], mu, cone_edges, energy, execute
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

namespace handsim {

class ExperimentKind;
const ExperimentKind& planKind();

}  // namespace handsim
