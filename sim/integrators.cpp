#include "sim/integrators.h"

#include <chrono>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "sim/sundials/cvode_backend.h"
#include "model/reduced_dynamics.h"

namespace handsim {

IntegratorKind integratorFromName(const std::string& name) {
  if (name == "rk-merson") return IntegratorKind::RungeKuttaMerson;
  if (name == "cpodes") return IntegratorKind::CPodes;
  if (name == "cvode") return IntegratorKind::Cvode;
  throw std::invalid_argument("unknown integrator '" + name + "' (expected rk-merson|cpodes|cvode)");
}

const char* integratorName(IntegratorKind kind) {
  switch (kind) {
    case IntegratorKind::RungeKuttaMerson: return "rk-merson";
    case IntegratorKind::CPodes: return "cpodes";
    case IntegratorKind::Cvode: return "cvode";
  }
  return "?";
}

namespace {

bool allFinite(const SimTK::Vector& v) {
  for (int i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

// Sample times t0 + k dt <= t_final (k = 0..N).
std::vector<double> sampleTimes(double t0, double tf, double dt) {
  std::vector<double> times;
  const long n = static_cast<long>(std::floor((tf - t0) / dt * (1 + 1e-12) + 1e-9));
  for (long k = 0; k <= n; ++k) times.push_back(std::min(t0 + k * dt, tf));
  return times;
}

void validateOptions(const HandModel& model, const SimTK::State& state, const SimulationOptions& o) {
  if (!model.finalized()) throw std::invalid_argument("simulate: HandModel not finalized");
  if (!(o.sample_dt_s > 0)) throw std::invalid_argument("simulate: sample_dt_s must be > 0");
  if (!(o.t_final_s >= state.getTime())) throw std::invalid_argument("simulate: t_final_s must be >= the state's time");
  if (!(o.accuracy > 0)) throw std::invalid_argument("simulate: accuracy must be > 0");
  if (!(o.abs_tolerance_scale > 0)) throw std::invalid_argument("simulate: abs_tolerance_scale must be > 0");
  if (!(o.constraint_tolerance > 0)) throw std::invalid_argument("simulate: constraint_tolerance must be > 0");
  if (o.events.count > 0 && !o.events.eval) throw std::invalid_argument("simulate: events.count > 0 without eval");
}

// ---- Simbody integrators ----------------------------------------------------

SimulationResult runSimbody(const HandModel& model, SimTK::State& state, const SimulationOptions& o,
                            const SampleCallback& on_sample, IntegratorKind kind) {
  const SimTK::MultibodySystem& system = model.system();
  std::unique_ptr<SimTK::Integrator> integ;
  if (kind == IntegratorKind::RungeKuttaMerson)
    integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
  else
    integ = std::make_unique<SimTK::CPodesIntegrator>(system, SimTK::CPodes::BDF, SimTK::CPodes::Newton);
  integ->setAccuracy(o.accuracy);
  integ->setConstraintTolerance(o.constraint_tolerance);
  if (o.max_step_s > 0) integ->setMaximumStepSize(o.max_step_s);
  integ->setMinimumStepSize(o.min_step_s);
  integ->setFinalTime(o.t_final_s);
  // stepTo returns ReachedStepLimit after this many internal steps; we keep
  // looping up to max_steps and check for a stall at each return
  const int kStallWindowSteps = 10000;
  integ->setInternalStepLimit(kStallWindowSteps);

  SimulationResult res;
  const double t0 = state.getTime();
  const std::vector<double> times = sampleTimes(t0, o.t_final_s, o.sample_dt_s);
  auto fill_stats = [&]() {
    res.stats.steps = integ->getNumStepsTaken();
    res.stats.rhs_evaluations = integ->getNumRealizations();
    res.stats.error_test_failures = integ->getNumErrorTestFailures();
    res.stats.convergence_failures = integ->getNumConvergenceTestFailures();
    res.stats.projections = integ->getNumProjections();
  };
  auto fail = [&](const std::string& why) {
    res.status = RunStatus::Failed;
    res.reason = why;
    fill_stats();
    res.t_end_s = integ->getTime();
    state = integ->getState();
    return res;
  };
  try {
    integ->initialize(state);
  } catch (const std::exception& e) {
    res.status = RunStatus::Failed;
    res.reason = std::string("initialization failed: ") + e.what();
    res.t_end_s = t0;
    return res;
  }
  std::vector<double> targets = times;
  if (targets.back() < o.t_final_s) targets.push_back(o.t_final_s);
  for (size_t k = 0; k < targets.size(); ++k) {
    const double t_target = targets[k];
    try {
      // CPodes keeps returning at the final time: loop on t, not on status
      while (integ->getTime() < t_target) {
        const double t_before = integ->getTime();
        const SimTK::Integrator::SuccessfulStepStatus st = integ->stepTo(t_target, o.t_final_s);
        if (!allFinite(integ->getState().getY())) return fail("non-finite state (NaN/Inf)");
        if (integ->getNumStepsTaken() > o.max_steps) return fail("more than max_steps internal steps");
        // stall: a whole window of accepted steps at (about) the minimum step size.
        // Simbody accepts steps clamped to min_step_s (e.g. where a constraint
        // stops being satisfiable), so time creeps toward a limit it never passes.
        const double advanced_s = integ->getTime() - t_before;
        if (st == SimTK::Integrator::ReachedStepLimit && advanced_s < 10.0 * kStallWindowSteps * o.min_step_s) {
          std::ostringstream why;
          why << "step-size collapse: " << kStallWindowSteps << " steps advanced only " << advanced_s
              << " s (min_step_s " << o.min_step_s << ")";
          return fail(why.str());
        }
        if (st == SimTK::Integrator::EndOfSimulation) break;
      }
    } catch (const std::exception& e) {
      return fail(std::string(integratorName(kind)) + " failed: " + e.what());
    }
    if (integ->getTime() < t_target) return fail("integrator stopped early: " +
        SimTK::Integrator::getTerminationReasonString(integ->getTerminationReason()));
    if (k < times.size()) {
      system.realize(integ->getState(), SimTK::Stage::Acceleration);
      on_sample(integ->getState());
      ++res.num_samples;
    }
  }
  fill_stats();
  res.t_end_s = integ->getTime();
  state = integ->getState();
  return res;
}

// ---- CVODE ------------------------------------------------------------------

// Time step (s) of the central difference giving a monitored value's rate.
constexpr double kMonitorStep_s = 1e-8;
// Bias of a monitored rate (per second, times 1 + |v|): see monitorRates.
constexpr double kMonitorRateBias_per_s = 1e-9;

// Simbody side of the CVODE problem: y = (q, u, z) copied into a scratch State.
struct SimbodyOde {
  const HandModel* model = nullptr;
  const SimTK::MultibodySystem* system = nullptr;
  const EventFunctions* events = nullptr;
  double constraint_tolerance = 1e-10;
  bool reduced = false;   // couplings by model/reduced_dynamics.h: `state` has its couplers disabled
  SimTK::State state;     // scratch for ẏ and g
  SimTK::State coupled;   // scratch for the projection (couplers as in the run)
  CouplingRows rows;      // the run's enabled couplings
  SimTK::Vector ydot, udot;
  std::string error;  // exception text from a callback

  // the scratch states from the run's state (at the start and after each event)
  void reset(const SimTK::State& run_state) {
    state = run_state;
    coupled = run_state;
    if (!reduced) return;
    rows = couplingRows(*model, run_state);
    for (int k = 0; k < model->numCouplings(); ++k) model->coupler(model->couplerJoint(k)).disable(state);
    system->realize(state, SimTK::Stage::Instance);
  }

  // ẏ = (q̇, u̇, ż) at the loaded state; u̇ of the couplings in reduced mode
  const SimTK::Vector& derivative() {
    system->realize(state, SimTK::Stage::Acceleration);
    if (!reduced) return state.getYDot();
    ydot = state.getYDot();
    coupledUDot(*model, state, rows, udot);
    ydot(state.getNQ(), state.getNU()) = udot;
    return ydot;
  }

  void load(double t, const double* y) {
    state.setTime(t);
    SimTK::Vector& Y = state.updY();
    for (int i = 0; i < Y.size(); ++i) Y[i] = y[i];
  }

  // ẏ = (q̇, u̇, ż) from realize(Acceleration)
  int rhs(double t, const double* y, double* ydot) {
    try {
      load(t, y);
      const SimTK::Vector& Yd = derivative();
      for (int i = 0; i < Yd.size(); ++i) {
        ydot[i] = Yd[i];
        if (!std::isfinite(ydot[i])) return 1;  // recoverable: CVODE retries with a smaller step
      }
    } catch (const std::exception& e) {
      error = e.what();
      return -1;
    }
    return 0;
  }

  // g_i(t, y): switching functions (signed contact distances), then the
  // monitored values' rates dv_j/dt
  int roots(double t, const double* y, double* g) {
    try {
      load(t, y);
      system->realize(state, SimTK::Stage::Position);
      events->eval(state, g);
      if (events->num_monitored > 0) {
        system->realize(state, SimTK::Stage::Velocity);
        monitorRates(g + events->count);
      }
    } catch (const std::exception& e) {
      error = e.what();
      return -1;
    }
    return 0;
  }

  // g_j = dv_j/dt + b_j where v_j > 0 is within kMonitorBand of its running
  // maximum, else +1 (no root). The bias b_j = kMonitorRateBias (1 + |v_j|) puts
  // the root just past the maximum (v lower by b²/2|v̈|, below rounding), so g is
  // not zero on both sides of it. dv/dt = ∇v · ẏ (chain rule along the vector
  // field), by a central difference [v(y + h ẏ) - v(y - h ẏ)] / 2h, h =
  // kMonitorStep_s: truncation O((h/τ)²) for a time scale τ, rounding O(ε τ / h).
  void monitorRates(double* g) {
    const int nm = events->num_monitored;
    std::vector<double> v(nm), v_plus(nm), v_minus(nm);
    events->monitored(state, v.data());
    bool any = false;
    for (int j = 0; j < nm; ++j) any |= candidate(j, v[j]);
    if (any) {
      const SimTK::Vector& Yd = derivative();
      for (double sign : {+1.0, -1.0}) {
        shifted = state;
        shifted.updY() += (sign * kMonitorStep_s) * Yd;
        shifted.setTime(state.getTime() + sign * kMonitorStep_s);
        system->realize(shifted, SimTK::Stage::Velocity);
        events->monitored(shifted, sign > 0 ? v_plus.data() : v_minus.data());
      }
    }
    for (int j = 0; j < nm; ++j)
      g[j] = candidate(j, v[j]) ? (v_plus[j] - v_minus[j]) / (2.0 * kMonitorStep_s) +
                                      kMonitorRateBias_per_s * (1.0 + std::abs(v[j]))
                                : 1.0;
  }
  bool candidate(int j, double v) const {
    return v > 0 && v >= running_max[j] - EventFunctions::kMonitorBand * std::abs(running_max[j]);
  }
  std::vector<double> running_max;  // per monitored value: the largest located maximum
  SimTK::State shifted;  // scratch for monitorRates

  // corr = project(y) - y (System::project onto position and velocity constraints)
  int project(double t, const double* y, double* corr) {
    try {
      coupled.setTime(t);
      SimTK::Vector& Yc = coupled.updY();
      for (int i = 0; i < Yc.size(); ++i) Yc[i] = y[i];
      system->project(coupled, constraint_tolerance);
      const SimTK::Vector& Y = coupled.getY();
      for (int i = 0; i < Y.size(); ++i) corr[i] = Y[i] - y[i];
    } catch (const std::exception& e) {
      error = e.what();
      return 1;
    }
    return 0;
  }
};

// At a root: a located new maximum of a monitored value updates its running
// maximum; at a switching event every value is reported (before the switch).
// Returns true if the root was a monitored maximum only (no switching event).
bool reportMonitored(const EventFunctions& ev, SimbodyOde& ode, const SimTK::State& state, const int* dirs) {
  const bool switching = std::any_of(dirs, dirs + ev.count, [](int d) { return d != 0; });
  if (ev.num_monitored == 0) return false;
  std::vector<int> what(ev.num_monitored, switching ? 2 : 0);
  std::vector<double> v(ev.num_monitored);
  ev.monitored(state, v.data());
  for (int j = 0; j < ev.num_monitored; ++j) {
    if (dirs[ev.count + j] >= 0 || !(v[j] > ode.running_max[j])) continue;  // not a new maximum
    ode.running_max[j] = v[j];
    what[j] = -1;
  }
  if (ev.on_extremum && std::any_of(what.begin(), what.end(), [](int d) { return d != 0; }))
    ev.on_extremum(state, what.data());
  return !switching;
}

SimulationResult runCvode(const HandModel& model, SimTK::State& state, const SimulationOptions& o,
                          const SampleCallback& on_sample) {
  const SimTK::MultibodySystem& system = model.system();
  SimulationResult res;
  // start on the constraint manifold
  system.realize(state, SimTK::Stage::Instance);
  const bool has_constraints = state.getNQErr() > 0 || state.getNUErr() > 0;
  if (has_constraints) system.project(state, o.constraint_tolerance);
  const double t0 = state.getTime();
  const int n = state.getNY();

  SimbodyOde ode;
  ode.model = &model;
  ode.reduced = o.reduced_couplings && model.numCouplings() > 0;
  ode.system = &system;
  ode.events = &o.events;
  ode.constraint_tolerance = o.constraint_tolerance;
  ode.running_max.assign(o.events.num_monitored, -std::numeric_limits<double>::infinity());
  cvode::Problem problem;
  problem.n = n;
  problem.rhs = [&ode](double t, const double* y, double* yd) { return ode.rhs(t, y, yd); };
  problem.num_roots = o.events.count + o.events.num_monitored;
  if (problem.num_roots > 0) problem.roots = [&ode](double t, const double* y, double* g) { return ode.roots(t, y, g); };
  if (has_constraints)
    problem.project = [&ode](double t, const double* y, double* c) { return ode.project(t, y, c); };
  cvode::Settings settings;
  settings.rtol = o.accuracy;
  settings.atol = o.accuracy * o.abs_tolerance_scale;
  settings.max_steps = o.max_steps;
  settings.min_step = o.min_step_s;
  settings.max_step = o.max_step_s;
  settings.stop_time = o.t_final_s;
  system.realize(state, SimTK::Stage::Position);
  if (o.events.on_start) o.events.on_start(state);
  ode.reset(state);
  std::vector<double> y(n);
  for (int i = 0; i < n; ++i) y[i] = state.getY()[i];
  std::vector<int> dirs(std::max(problem.num_roots, 1));

  // state <- y(t), projected, realized to Acceleration
  auto storeState = [&](double t) {
    state.setTime(t);
    SimTK::Vector& Y = state.updY();
    for (int i = 0; i < n; ++i) Y[i] = y[i];
    if (has_constraints) system.project(state, o.constraint_tolerance);
    system.realize(state, SimTK::Stage::Acceleration);
  };
  double t = t0;
  std::unique_ptr<cvode::Solver> solver;
  auto finish = [&](RunStatus status, const std::string& why) {
    if (solver) {
      const cvode::Counters c = solver->counters();
      res.stats.steps = c.steps;
      res.stats.rhs_evaluations = c.rhs_evals;
      res.stats.jacobian_evaluations = c.jac_evals;
      res.stats.error_test_failures = c.err_test_fails;
      res.stats.convergence_failures = c.conv_fails;
      res.stats.projections = c.projections;
    }
    if (o.events.on_end) o.events.on_end(state);
    res.status = status;
    res.reason = why;
    res.t_end_s = t;
    return res;
  };
  const std::vector<double> times = sampleTimes(t0, o.t_final_s, o.sample_dt_s);
  std::vector<double> targets = times;
  if (targets.back() < o.t_final_s) targets.push_back(o.t_final_s);
  try {
    solver = std::make_unique<cvode::Solver>(problem, settings, t0, y.data());
    storeState(t0);
    on_sample(state);
    ++res.num_samples;
    for (size_t k = 1; k < targets.size(); ++k) {
      const double tout = targets[k];
      while (t < tout) {
        const cvode::Solver::Flag flag = solver->advance(tout, t, y.data());
        if (flag == cvode::Solver::Flag::Failure) {
          std::string why = "cvode failed at t = " + std::to_string(t) + " s: " + solver->lastError();
          if (!ode.error.empty()) why += " [" + ode.error + "]";
          storeState(t);
          return finish(RunStatus::Failed, why);
        }
        for (int i = 0; i < n; ++i)
          if (!std::isfinite(y[i])) return finish(RunStatus::Failed, "non-finite state (NaN/Inf)");
        if (flag == cvode::Solver::Flag::Root) {
          storeState(t);
          solver->rootInfo(dirs.data());
          if (reportMonitored(o.events, ode, state, dirs.data())) {
            ++res.stats.monitor_roots;
            continue;  // a located maximum only: the solution goes on unchanged
          }
          // a switching event: restart BDF at order 1 from the (projected) root state
          ++res.stats.root_events;
          res.root_times_s.push_back(t);
          if (o.events.on_root) o.events.on_root(state, dirs.data());
          ode.reset(state);  // the scratch states carry the latched modes and couplers
          for (int i = 0; i < n; ++i) y[i] = state.getY()[i];
          solver->reinit(t, y.data());
        } else {
          t = tout;  // CV_SUCCESS / CV_TSTOP_RETURN: exactly at tout
        }
      }
      storeState(t);
      if (k < times.size()) {
        on_sample(state);
        ++res.num_samples;
      }
    }
  } catch (const std::exception& e) {
    return finish(RunStatus::Failed, std::string("cvode run failed: ") + e.what());
  }
  return finish(RunStatus::Ok, "");
}

}  // namespace

SimulationResult simulate(const HandModel& model, SimTK::State& state, const SimulationOptions& options,
                          const SampleCallback& on_sample) {
  validateOptions(model, state, options);
  const auto start = std::chrono::steady_clock::now();
  const IntegratorKind kind = options.integrator;
  SimulationResult res = kind == IntegratorKind::Cvode ? runCvode(model, state, options, on_sample)
                                                       : runSimbody(model, state, options, on_sample, kind);
  res.stats.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace handsim
