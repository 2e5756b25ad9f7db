// Shared helpers of the controller tests: a sampled RK-Merson loop, short number text, Vector literals.
#pragma once
#include <cmath>
#include <cstdio>
#include <functional>
#include <initializer_list>
#include <string>

#include "model/hand_model.h"
#include "model/simbody.h"

namespace handsim::test {

/// Forward kinematics on a separate (finalized) copy of the plant: link origin in World at actuated q.
inline SimTK::Vec3 tipAt(const HandModel& plant, const SimTK::Vector& qa, const std::string& link) {
  HandModel model(plant.description(), plant.options());
  model.finalize();
  SimTK::State s = model.makeState();
  setActuatedQ(model, s, qa);
  model.system().realize(s, SimTK::Stage::Position);
  return stationLocationInWorld(model, s, link, SimTK::Vec3(0));
}

/// Integrates with RK-Merson (accuracy, constraint tolerance) from `state` to t_end,
/// calling f at t = 0 and every sample_s with the state realized to Velocity.
inline void simulateSampled(HandModel& model, SimTK::State& state, double t_end, double sample_s, double accuracy,
                            double constraint_tol, const std::function<void(const SimTK::State&)>& f) {
  SimTK::RungeKuttaMersonIntegrator integ(model.system());
  integ.setAccuracy(accuracy);
  integ.setConstraintTolerance(constraint_tol);
  integ.initialize(state);
  model.system().realize(integ.getState(), SimTK::Stage::Velocity);
  f(integ.getState());
  const int n = static_cast<int>(std::lround(t_end / sample_s));
  for (int k = 1; k <= n; ++k) {
    integ.stepTo(k * sample_s);
    model.system().realize(integ.getState(), SimTK::Stage::Velocity);
    f(integ.getState());
  }
  state = integ.getState();
}

inline std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

inline SimTK::Vector vec(std::initializer_list<double> v) {
  SimTK::Vector out(static_cast<int>(v.size()));
  int i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

}  // namespace handsim::test
