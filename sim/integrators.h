// Running a finalized HandModel's System in time: Simbody's
// RungeKuttaMerson and CPodes, and SUNDIALS 6.4 CVODE (BDF, Newton, dense
// direct solver, difference-quotient Jacobian) driving the Simbody state
// derivative y = (q, u, z) -> ẏ, with projection onto the constraints
// (System::project through CVodeSetProjFn) and root finding on switching
// functions (contact signed distances) so contact onset/release is located
// exactly; CVODE is reinitialised (restarted at order 1) after each root.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "sim/events.h"
#include "model/hand_model.h"
#include "model/simbody.h"

namespace handsim {

enum class IntegratorKind { RungeKuttaMerson, CPodes, Cvode };

/// "rk-merson", "cpodes", "cvode". Throws std::invalid_argument naming the name.
IntegratorKind integratorFromName(const std::string& name);
const char* integratorName(IntegratorKind kind);

struct SimulationOptions {
  IntegratorKind integrator = IntegratorKind::Cvode;
  double t_final_s = 1;
  double sample_dt_s = 1e-3;           ///< samples at t0 + k dt <= t_final (and t0)
  /// Simbody: setAccuracy(accuracy). CVODE: rtol = accuracy, atol = accuracy * abs_tolerance_scale.
  double accuracy = 1e-6;
  double abs_tolerance_scale = 1e-3;
  double constraint_tolerance = 1e-10; ///< System::project tolerance (couplings, quaternions)
  double max_step_s = 0;               ///< 0: no limit
  double min_step_s = 1e-14;           ///< step-size collapse below this -> failed
  long max_steps = 20000000;           ///< internal steps before giving up
  /// CVODE: the model's linear couplings through reduced-coordinate
  /// accelerations (model/reduced_dynamics.h, equal to Simbody's coupler
  /// solution, ~3.5x cheaper for the BarrettHand); false: Simbody's
  /// CoordinateCoupler multipliers. The Simbody integrators always use the latter.
  bool reduced_couplings = true;
  /// Switching functions for CVODE root finding (e.g. ContactModel::eventFunctions()).
  /// Ignored by the Simbody integrators.
  EventFunctions events;
};

struct IntegratorStats {
  long steps = 0;
  long rhs_evaluations = 0;         ///< incl. those for difference-quotient Jacobians
  long jacobian_evaluations = -1;   ///< -1: not reported by the integrator (Simbody's)
  long error_test_failures = 0;
  long convergence_failures = 0;
  long projections = 0;
  long root_events = 0;             ///< CVODE roots located
  long monitor_roots = 0;           ///< CVODE: extrema of monitored values located (no restart)
  double wall_time_s = 0;
};

enum class RunStatus { Ok, Failed };

struct SimulationResult {
  RunStatus status = RunStatus::Ok;
  std::string reason;               ///< why it failed (empty when Ok)
  double t_end_s = 0;               ///< simulated time reached
  int num_samples = 0;
  IntegratorStats stats;
  std::vector<double> root_times_s; ///< CVODE: times of located roots
};

/// Called with the State at each sample time (exactly at the sample time,
/// realized to Stage::Acceleration).
using SampleCallback = std::function<void(const SimTK::State&)>;

/// Integrates model.system() from `state` (time t0 = state.getTime()) to
/// options.t_final_s, calling on_sample at t0 and every sample_dt. On return
/// `state` holds the last state reached. NaN/Inf in the state, an integrator
/// error or a step-size collapse end the run with status Failed, the time
/// reached and the reason (samples before it have been delivered).
/// Throws std::invalid_argument on bad options (unknown integrator, dt <= 0,
/// t_final < t0, accuracy <= 0) and if the model is not finalized.
SimulationResult simulate(const HandModel& model, SimTK::State& state, const SimulationOptions& options,
                          const SampleCallback& on_sample);

}  // namespace handsim
