// Work-precision of the integrators on the planar finger pressed into a wall
// (issue 4): a joint PD toward the straight finger (free tip at x = 0.1 m)
// pushes the tip into a wall at x = 0.097 m for 2 s. Wall time and final-state
// error against a tight RK-Merson reference, for Ke = 1e3, 1e5, 1e7 N/m.
// Args: integrator (0 rk-merson, 1 cpodes, 2 cvode), log10 Ke, -log10 accuracy.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <string>

#include "contact/contact_force.h"
#include "contact/integrators.h"
#include "model/hand_model.h"
#include "model/urdf_loader.h"

namespace {

using namespace handsim;

const char* const kNames[] = {"rk-merson", "cpodes", "cvode"};
constexpr double kRunTime_s = 2;
constexpr double kReferenceAccuracy = 1e-11;

// τ = Kp (q_d - q) - Kd q̇ on the two joints, q_d = 0 (straight finger)
class JointPd : public SimTK::Force::Custom::Implementation {
 public:
  explicit JointPd(const HandModel& model) : model_(model) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& tau) const override {
    for (int a = 0; a < model_.numActuated(); ++a) {
      const int i = model_.joints()[model_.actuatedJoints()[a]].q_index;
      tau[i] += kp_ * (0 - s.getQ()[i]) - kd_ * s.getU()[i];
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const HandModel& model_;
  double kp_ = 0.5, kd_ = 0.02;  // N m/rad, N m s/rad
};

struct RunOut {
  SimTK::Vector y;
  SimulationResult res;
};

RunOut runPress(const std::string& integrator, double Ke, double accuracy) {
  static const HandDescription desc =
      loadUrdfFile(std::string(HANDSIM_SOURCE_DIR) + "/model/hands/planar_finger.urdf");
  HandModel model(desc, ModelOptions{});
  ContactMaterial m;
  m.stiffness_N_per_m = Ke;
  m.damping_N_s_per_m = 0.2 * 2 * std::sqrt(Ke * 0.01);  // 20 % of critical for ~10 g
  m.mu_static = m.mu_dynamic = 0.3;
  ContactModel contact(model, {makeWall("wall", SimTK::Vec3(0.097, 0, 0), SimTK::UnitVec3(-1, 0, 0), m)},
                       {fingertipPoint("tip")});
  SimTK::Force::Custom(model.forces(), new JointPd(model));
  model.finalize();
  SimTK::State s = model.makeState();
  SimTK::Vector q0(2);
  q0[0] = -0.3;
  q0[1] = 0.6;
  setActuatedQ(model, s, q0);
  SimulationOptions sim;
  sim.integrator = integrator;
  sim.t_final_s = kRunTime_s;
  sim.sample_dt_s = 0.01;
  sim.accuracy = accuracy;
  sim.events = contact.eventFunctions();
  RunOut out;
  out.res = simulate(model, s, sim, [](const SimTK::State&) {});
  out.y = s.getY()(0, 4);  // q1, q2, u1, u2
  return out;
}

const SimTK::Vector& reference(double Ke) {
  static std::map<double, SimTK::Vector> cache;
  auto it = cache.find(Ke);
  if (it == cache.end()) it = cache.emplace(Ke, runPress("rk-merson", Ke, kReferenceAccuracy).y).first;
  return it->second;
}

void BM_ContactWorkPrecision(benchmark::State& bs) {
  const std::string name = kNames[bs.range(0)];
  const double Ke = std::pow(10.0, static_cast<double>(bs.range(1)));
  const double accuracy = std::pow(10.0, -static_cast<double>(bs.range(2)));
  const SimTK::Vector& ref = reference(Ke);
  RunOut out;
  for (auto _ : bs) out = runPress(name, Ke, accuracy);
  double err = 0;
  for (int i = 0; i < 4; ++i) err = std::max(err, std::abs(out.y[i] - ref[i]));
  bs.SetLabel(name + (out.res.status == RunStatus::Ok ? "" : " FAILED: " + out.res.reason));
  bs.counters["Ke"] = Ke;
  bs.counters["acc"] = accuracy;
  bs.counters["wall_s"] = out.res.stats.wall_time_s;
  bs.counters["err_max"] = err;
  bs.counters["steps"] = static_cast<double>(out.res.stats.steps);
  bs.counters["rhs"] = static_cast<double>(out.res.stats.rhs_evaluations);
  bs.counters["jac"] = static_cast<double>(out.res.stats.jacobian_evaluations);
  bs.counters["roots"] = static_cast<double>(out.res.stats.root_events);
}

BENCHMARK(BM_ContactWorkPrecision)
    ->ArgsProduct({{0, 1, 2}, {3, 5, 7}, {4, 6, 8}})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
