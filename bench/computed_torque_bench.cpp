// One controller evaluation (calcForce: reference, law, saturation, mobility
// forces) on the planar finger and the 8-joint Barrett model (4 actuated DOFs),
// and one task-space evaluation. Timings live here.
//
// The plant state is realized to Velocity once, as Simbody has it when it asks
// for forces. Exact model: the law runs on that state. Mismatch: every call
// copies q, u into the controller's own State and realizes it (the cost of the
// perturbed model is in the figure).
#include <benchmark/benchmark.h>

#include "control/computed_torque.h"
#include "control/task_space_control.h"
#include "model/urdf_loader.h"

using namespace handsim;

namespace {

std::string hand(const std::string& f) { return std::string(HANDSIM_SOURCE_DIR) + "/model/hands/" + f; }

void runForce(benchmark::State& bs, HandModel& model, const HandController& c, const SimTK::Vector& qa) {
  SimTK::State s = model.makeState();
  setActuatedQ(model, s, qa);
  setActuatedU(model, s, qa * 0.5);
  model.system().realize(s, SimTK::Stage::Velocity);
  SimTK::Vector_<SimTK::SpatialVec> F(model.matter().getNumBodies(), SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
  SimTK::Vector_<SimTK::Vec3> P;
  SimTK::Vector f(s.getNU(), 0.0);
  for (auto _ : bs) {
    c.calcForce(s, F, P, f);
    benchmark::DoNotOptimize(f[0]);
  }
}

void BM_JointCT_Barrett(benchmark::State& bs) {
  HandModel model(loadUrdfFile(hand("barrett_bh8.urdf")));
  SimTK::Vector q0(4, 0.3), qf(4, 1.0);
  auto& c = addJointComputedTorque(model, makeJointExponential(q0, qf, 0.1), uniformGains(4, 20, 1));
  model.finalize();
  runForce(bs, model, c, q0);
}
BENCHMARK(BM_JointCT_Barrett);

void BM_JointCT_BarrettMismatch(benchmark::State& bs) {
  HandModel model(loadUrdfFile(hand("barrett_bh8.urdf")));
  SimTK::Vector q0(4, 0.3), qf(4, 1.0);
  ControllerOptions opt;
  opt.mismatch.mass_scale = 1.2;
  opt.mismatch.length_scale = 1.05;
  auto& c = addJointComputedTorque(model, makeJointExponential(q0, qf, 0.1), uniformGains(4, 20, 1), opt);
  model.finalize();
  runForce(bs, model, c, q0);
}
BENCHMARK(BM_JointCT_BarrettMismatch);

void BM_JointCT_Planar(benchmark::State& bs) {
  HandModel model(loadUrdfFile(hand("planar_finger.urdf")));
  SimTK::Vector q0(2, 0.3), qf(2, 1.0);
  auto& c = addJointComputedTorque(model, makeJointExponential(q0, qf, 0.1), uniformGains(2, 20, 1));
  model.finalize();
  runForce(bs, model, c, q0);
}
BENCHMARK(BM_JointCT_Planar);

void BM_TaskSpaceCT_Planar(benchmark::State& bs) {
  HandModel model(loadUrdfFile(hand("planar_finger.urdf")));
  const SimTK::Vec3 p(0.06, 0, 0.05);
  auto& c = addTaskSpaceComputedTorque(model, fingertipTask(model, "tip"), makeCartesianMinimumJerk(p, p + 0.01, 0, 1),
                                       {{900}, {60}, 0.0});
  model.finalize();
  runForce(bs, model, c, SimTK::Vector(2, 0.4));
}
BENCHMARK(BM_TaskSpaceCT_Planar);

void BM_TaskSpaceCT_BarrettUncoupledF1(benchmark::State& bs) {
  ModelOptions opt;
  opt.enforce_mimic = false;
  HandModel model(loadUrdfFile(hand("barrett_bh8.urdf")), opt);
  const SimTK::Vec3 p(0.1, 0, 0.05);
  auto& c = addTaskSpaceComputedTorque(model, fingertipTask(model, "f1_tip"), makeCartesianMinimumJerk(p, p + 0.01, 0, 1),
                                       {{900}, {60}, 0.05});
  model.finalize();
  runForce(bs, model, c, SimTK::Vector(8, 0.4));
}
BENCHMARK(BM_TaskSpaceCT_BarrettUncoupledF1);

}  // namespace
