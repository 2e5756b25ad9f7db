#include "contact/integrators.h"

#include <chrono>
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "contact/sundials/cvode_backend.h"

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
  integratorFromName(o.integrator);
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

// Simbody side of the CVODE problem: y = (q, u, z) copied into a scratch State.
struct SimbodyOde {
  const SimTK::MultibodySystem* system = nullptr;
  const EventFunctions* events = nullptr;
  double constraint_tolerance = 1e-10;
  SimTK::State state;
  std::string error;  // exception text from a callback

  void load(double t, const double* y) {
    state.setTime(t);
    SimTK::Vector& Y = state.updY();
    for (int i = 0; i < Y.size(); ++i) Y[i] = y[i];
  }

  // ẏ = (q̇, u̇, ż) from realize(Acceleration)
  int rhs(double t, const double* y, double* ydot) {
    try {
      load(t, y);
      system->realize(state, SimTK::Stage::Acceleration);
      const SimTK::Vector& Yd = state.getYDot();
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

  // g_i(t, y): switching functions (signed contact distances)
  int roots(double t, const double* y, double* g) {
    try {
      load(t, y);
      system->realize(state, SimTK::Stage::Position);
      events->eval(state, g);
    } catch (const std::exception& e) {
      error = e.what();
      return -1;
    }
    return 0;
  }

  // corr = project(y) - y (System::project onto position and velocity constraints)
  int project(double t, const double* y, double* corr) {
    try {
      load(t, y);
      system->project(state, constraint_tolerance);
      const SimTK::Vector& Y = state.getY();
      for (int i = 0; i < Y.size(); ++i) corr[i] = Y[i] - y[i];
    } catch (const std::exception& e) {
      error = e.what();
      return 1;
    }
    return 0;
  }
};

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
  ode.system = &system;
  ode.events = &o.events;
  ode.constraint_tolerance = o.constraint_tolerance;
  cvode::Problem problem;
  problem.n = n;
  problem.rhs = [&ode](double t, const double* y, double* yd) { return ode.rhs(t, y, yd); };
  problem.num_roots = o.events.count;
  if (o.events.count > 0) problem.roots = [&ode](double t, const double* y, double* g) { return ode.roots(t, y, g); };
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
  ode.state = state;
  std::vector<double> y(n);
  for (int i = 0; i < n; ++i) y[i] = state.getY()[i];
  std::vector<int> dirs(std::max(o.events.count, 1));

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
          // restart BDF at order 1 from the (projected) root state
          ++res.stats.root_events;
          res.root_times_s.push_back(t);
          storeState(t);
          solver->rootInfo(dirs.data());
          if (o.events.on_root) o.events.on_root(state, dirs.data());
          ode.state = state;  // the scratch state carries the latched modes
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
  const IntegratorKind kind = integratorFromName(options.integrator);
  SimulationResult res = kind == IntegratorKind::Cvode ? runCvode(model, state, options, on_sample)
                                                       : runSimbody(model, state, options, on_sample, kind);
  res.stats.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace handsim
