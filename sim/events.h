// The event protocol between the integrators (sim/integrators.h) and whatever switches
// or is monitored during a run: contact pairs (contact/contact_force.h), controllers'
// latched modes, camera frames. A component exposes its switching functions g_i(state)
// and hooks; simulate() locates the roots (CVODE) and calls the hooks.
#pragma once
#include <functional>

#include "model/simbody.h"

namespace handsim {

/// Event (switching) functions for simulate(): g_i(state), realized to Position,
/// with hooks for a hybrid integrator that latches discrete modes between
/// events (so the force law is smooth inside each integration segment).
struct EventFunctions {
  /// Monitored maxima within this fraction of the running maximum are located.
  static constexpr double kMonitorBand = 1e-3;
  int count = 0;
  std::function<void(const SimTK::State&, double* g)> eval;
  /// Start of a run: latch modes from the state.
  std::function<void(SimTK::State&)> on_start;
  /// After a root: dirs[i] = -1 (g_i fell through 0), +1 (rose), 0 (did not fire).
  std::function<void(SimTK::State&, const int* dirs)> on_root;
  /// End of a run: back to the automatic (unlatched) behaviour.
  std::function<void(SimTK::State&)> on_end;

  /// Maximum monitors (optional): values v_j(state), j < num_monitored,
  /// realized to Velocity (e.g. contact normal forces), smooth between events.
  /// A root-finding integrator (CVODE) locates each new running maximum of
  /// v_j > 0 as a root of dv_j/dt on its continuous solution (local maxima
  /// below (1 - kMonitorBand) of the maximum so far are skipped) and reports the
  /// values at every switching event, without changing the solution. It calls
  /// on_extremum with the state there (realized to Acceleration) and dirs[j] =
  /// -1 (a located maximum of v_j), 2 (v_j at a switching event, before the
  /// switch takes effect), 0 (nothing for v_j).
  int num_monitored = 0;
  std::function<void(const SimTK::State&, double* v)> monitored;
  std::function<void(const SimTK::State&, const int* dirs)> on_extremum;
};

}  // namespace handsim
