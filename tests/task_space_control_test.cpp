// Task-space control of a fingertip station:
//  - task-axis rule (planar finger: x-z plane; uncoupled Barrett finger: 3-D;
//    coupled Barrett finger: must be given);
//  - task-space CT, exact model: the in-plane tip error follows the closed form
//    of ë + Kd ė + Kp e = 0, and a straight-line path is tracked within 1e-5 m
//    after the transient; a redundant finger (null-space damping) too;
//  - per-axis gains: each task axis follows its own closed form
//    ë_i + kd_i ė_i + kp_i e_i = 0 (two different ωn, ζ on x and z);
//  - Jacobian-transpose PD settles where J_aᵀ K_x e = G(q) (closed-form planar
//    Jacobian and gravity as the oracle), also with K_x = diag(K_x, K_z);
//  - gain lists of a size other than 1 or k are refused naming the sizes.
#include "control/task_space_control.h"

#include <gtest/gtest.h>

#include "tests/control_test_util.h"
#include "tests/planar_finger_inertia.h"

#include <cmath>
#include <cstdio>
#include <functional>

#include "model/planar_dynamics.h"
#include "model/planar_kinematics.h"
#include "model/urdf_loader.h"

using namespace handsim;

namespace {

constexpr double kIntegratorAccuracy = 1e-10;
constexpr double kConstraintTol = 1e-12;
constexpr double kSample_s = 1e-3;
constexpr double kPathTol_m = 1e-5;            // acceptance bound: straight-line tracking after the transient
constexpr double kTaskClosedFormTol_m = 1e-8;  // closed form vs simulation (integrator accuracy 1e-10)

std::string hand(const std::string& f) { return std::string(HANDSIM_SOURCE_DIR) + "/model/hands/" + f; }

void simulate(HandModel& model, SimTK::State& state, double t_end, const std::function<void(const SimTK::State&)>& f) {
  test::simulateSampled(model, state, t_end, kSample_s, kIntegratorAccuracy, kConstraintTol, f);
}

using test::sci;
using test::vec;

// Critically damped closed form: e(t) = (e0 + (ė0 + ωn e0) t) e^(-ωn t).
SimTK::Vec3 criticallyDamped(double wn, const SimTK::Vec3& e0, const SimTK::Vec3& ed0, double t) {
  return std::exp(-wn * t) * (e0 + (ed0 + wn * e0) * t);
}

// Closed form of ë + 2ζωn ė + ωn² e = 0 (ζ <= 1) from e(0) = e0, ė(0) = ed0.
double secondOrder(double wn, double zeta, double e0, double ed0, double t) {
  if (zeta == 1) return std::exp(-wn * t) * (e0 + (ed0 + wn * e0) * t);
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  return std::exp(-zeta * wn * t) * (e0 * std::cos(wd * t) + (ed0 + zeta * wn * e0) / wd * std::sin(wd * t));
}

using test::tipAt;

}  // namespace

TEST(TaskSpaceControl, TaskAxesRule) {
  HandModel planar(loadUrdfFile(hand("planar_finger.urdf")));
  const StationTask t = fingertipTask(planar, "tip");
  ASSERT_EQ(t.axes_W.size(), 2u);  // the x-z plane of World
  EXPECT_EQ(t.axes_W[0], SimTK::UnitVec3(1, 0, 0));
  EXPECT_EQ(t.axes_W[1], SimTK::UnitVec3(0, 0, 1));

  ModelOptions unc;
  unc.enforce_mimic = false;
  HandModel barrett_unc(loadUrdfFile(hand("barrett_bh8.urdf")), unc);
  EXPECT_EQ(fingertipTask(barrett_unc, "f1_tip").axes_W.size(), 3u);   // spread, j2, j3
  EXPECT_EQ(fingertipTask(barrett_unc, "f3_tip").axes_W.size(), 2u);   // F3: planar j2, j3

  HandModel barrett(loadUrdfFile(hand("barrett_bh8.urdf")));
  try {
    fingertipTask(barrett, "f1_tip");  // spread + coupled flexion: 2 DOFs, tip moves on a surface
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'f1_tip'"), std::string::npos) << e.what();
  }
}

TEST(TaskSpaceControl, PlanarStraightLineTrackedAndErrorFollowsClosedForm) {
  HandModel model(loadUrdfFile(hand("planar_finger.urdf")));
  const SimTK::Vec3 p0 = tipAt(model, vec({0.3, 0.9}), "tip");
  const SimTK::Vec3 pf = tipAt(model, vec({0.9, 0.6}), "tip");
  const double t0 = 0.2, D = 1.0, wn = 30;
  auto ref = makeCartesianMinimumJerk(p0, pf, t0, D);
  const StationTask task = fingertipTask(model, "tip");
  TaskSpaceComputedTorque& c = addTaskSpaceComputedTorque(model, task, ref, {{wn * wn}, {2 * wn}, 0.0});
  model.finalize();
  SimTK::State s = model.makeState();
  setActuatedQ(model, s, vec({0.25, 0.95}));  // initial tip error ~3 mm
  model.system().realize(s, SimTK::Stage::Velocity);
  const ControlSample first = c.sample(s);
  const SimTK::Vec3 e0 = first.p_des_W[0] - first.p_W[0];
  const double t_transient = 0.6;  // e^(-30·0.6)(1 + 18) |e0| ≈ 3e-7 |e0|
  double worst_path = 0, worst_cf = 0;
  simulate(model, s, 2.0, [&](const SimTK::State& st) {
    const ControlSample cs = c.sample(st);
    SimTK::Vec3 e = cs.p_des_W[0] - cs.p_W[0];
    e[1] = 0;  // the task is the x-z plane; y_W of the tip is 0 by construction
    worst_cf = std::max(worst_cf, (e - criticallyDamped(wn, SimTK::Vec3(e0[0], 0, e0[2]), SimTK::Vec3(0), st.getTime())).norm());
    if (st.getTime() >= t_transient) worst_path = std::max(worst_path, e.norm());
  });
  EXPECT_LE(worst_path, kPathTol_m);
  EXPECT_LE(worst_cf, kTaskClosedFormTol_m);
  RecordProperty("max_path_error_m", sci(worst_path));
  RecordProperty("max_closed_form_deviation_m", sci(worst_cf));
}

// Redundant: F1 of the uncoupled Barrett model (3 DOFs) on a 2-D task (x_W,
// z_W), with the other 5 DOFs in the null space. The dynamically consistent
// null-space torque must not disturb the task: closed form still holds.
// Joint stops are off: they are forces the controller does not model, and the
// null-space DOFs drift.
TEST(TaskSpaceControl, RedundantFingerNullSpaceDoesNotDisturbTask) {
  ModelOptions opt;
  opt.enforce_mimic = false;
  opt.joint_limit_stops = false;
  HandModel model(loadUrdfFile(hand("barrett_bh8.urdf")), opt);
  const SimTK::Vector q_start = vec({0.3, 0.5, 0.4, 0.3, 0.5, 0.4, 0.6, 0.3});
  SimTK::Vector q_goal = q_start;
  q_goal[1] = 0.8;
  const SimTK::Vec3 p0 = tipAt(model, q_start, "f1_tip"), pf = tipAt(model, q_goal, "f1_tip");
  const double wn = 25;
  StationTask task{"f1_tip", SimTK::Vec3(0), {SimTK::UnitVec3(1, 0, 0), SimTK::UnitVec3(0, 0, 1)}};
  auto ref = makeCartesianMinimumJerk(p0, pf, 0.0, 0.8);
  TaskSpaceComputedTorque& c = addTaskSpaceComputedTorque(model, task, ref, {{wn * wn}, {2 * wn}, 0.05});
  model.finalize();
  SimTK::State s = model.makeState();
  setActuatedQ(model, s, q_start);
  double worst_cf = 0, null_motion = 0;
  simulate(model, s, 1.0, [&](const SimTK::State& st) {
    const ControlSample cs = c.sample(st);
    null_motion = std::max(null_motion, std::abs(cs.q[0] - q_start[0]) + std::abs(cs.q[2] - q_start[2]));
    SimTK::Vec3 e = cs.p_des_W[0] - cs.p_W[0];
    e[1] = 0;
    worst_cf = std::max(worst_cf, e.norm());  // e0 = 0, ė0 = 0: the closed form is e ≡ 0
  });
  EXPECT_LE(worst_cf, kTaskClosedFormTol_m);
  RecordProperty("max_task_error_m", sci(worst_cf));
  RecordProperty("null_space_motion_rad", sci(null_motion));
}

// Model-free JT PD under gravity settles at J_aᵀ K_x e = G(q) (q̇ = 0): checked
// with the closed-form planar Jacobian and gravity ([Barrett2013] sec. V).
TEST(TaskSpaceControl, JacobianTransposePdSettlesAtGravityBalance) {
  HandModel model(loadUrdfFile(hand("planar_finger.urdf")));
  const SimTK::Vec3 target = tipAt(model, vec({0.6, 0.8}), "tip");
  const double K = 300, B = 4, c = 0.002;
  JacobianTransposePd& pd =
      addJacobianTransposePd(model, fingertipTask(model, "tip"), makeCartesianStep(target, target, 0.0), {{K}, {B}, c});
  model.finalize();
  SimTK::State s = model.makeState();
  setActuatedQ(model, s, vec({0.5, 0.9}));
  simulate(model, s, 4.0, [](const SimTK::State&) {});
  model.system().realize(s, SimTK::Stage::Velocity);
  const ControlSample cs = pd.sample(s);
  const PlanarFingerInertia p = handsim::testing::planarFingerInertia();
  const Eigen::Vector2d q(cs.q[0], cs.q[1]);
  const Eigen::Matrix2d J = planarJacobian(PlanarFingerGeometry{}, q);
  const Eigen::Vector2d e(cs.p_des_W[0][0] - cs.p_W[0][0], cs.p_des_W[0][2] - cs.p_W[0][2]);
  const Eigen::Vector2d residual = J.transpose() * (K * e) - planarGravity(p, q);
  constexpr double kSettledSpeed_rad_per_s = 1e-6;
  constexpr double kBalanceTol_Nm = 1e-7;  // the damping torques left at that speed are < 1e-8 N m
  EXPECT_LE(std::abs(cs.qdot[0]) + std::abs(cs.qdot[1]), kSettledSpeed_rad_per_s);
  EXPECT_LE(residual.norm(), kBalanceTol_Nm);
  EXPECT_GT(e.norm(), 1e-4);  // model-free: a visible gravity droop remains
  RecordProperty("balance_residual_Nm", sci(residual.norm()));
  RecordProperty("droop_m", sci(e.norm()));
}

TEST(TaskSpaceControl, BadGainsAndAxesAreNamed) {
  HandModel model(loadUrdfFile(hand("planar_finger.urdf")));
  auto ref = makeCartesianStep(SimTK::Vec3(0.05, 0, 0.05), SimTK::Vec3(0.05, 0, 0.05), 0);
  const StationTask task = fingertipTask(model, "tip");
  auto expectNamed = [](auto&& make, const std::string& word) {
    try {
      make();
      FAIL() << "no throw";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("'tip'"), std::string::npos) << e.what();
    }
  };
  expectNamed([&] { TaskSpaceComputedTorque c(model, task, ref, {{-1}, {10}, 0}); }, "Kp");
  expectNamed([&] { TaskSpaceComputedTorque c(model, task, ref, {{100}, {NAN}, 0}); }, "Kd");
  expectNamed([&] { JacobianTransposePd c(model, task, ref, {{100}, {1}, -1}); }, "joint damping");
  StationTask skew = task;
  skew.axes_W = {SimTK::UnitVec3(1, 0, 0), SimTK::UnitVec3(1, 0, 1)};
  expectNamed([&] { TaskSpaceComputedTorque c(model, skew, ref, {{100}, {20}, 0}); }, "orthonormal");
}

// Per-axis gains: x_W with ωn = 20, ζ = 1 and z_W with ωn = 40, ζ = 0.5. Each
// task axis must follow its own closed form; the other axis' closed form must
// not fit (the gains really are per axis).
TEST(TaskSpaceControl, PerAxisGainsGiveEachAxisItsOwnErrorDynamics) {
  HandModel model(loadUrdfFile(hand("planar_finger.urdf")));
  const SimTK::Vec3 p0 = tipAt(model, vec({0.3, 0.9}), "tip");
  const SimTK::Vec3 pf = tipAt(model, vec({0.9, 0.6}), "tip");
  const double wn[2] = {20, 40}, zeta[2] = {1, 0.5};
  auto ref = makeCartesianMinimumJerk(p0, pf, 0.2, 1.0);
  const StationTask task = fingertipTask(model, "tip");  // axes x_W, z_W
  ASSERT_EQ(task.axes_W.size(), 2u);
  TaskSpaceGains g;
  g.kp_per_s2 = {wn[0] * wn[0], wn[1] * wn[1]};
  g.kd_per_s = {2 * zeta[0] * wn[0], 2 * zeta[1] * wn[1]};
  TaskSpaceComputedTorque& c = addTaskSpaceComputedTorque(model, task, ref, g);
  EXPECT_EQ(c.kpPerAxis(), g.kp_per_s2);
  EXPECT_EQ(c.kdPerAxis(), g.kd_per_s);
  model.finalize();
  SimTK::State s = model.makeState();
  setActuatedQ(model, s, vec({0.25, 0.95}));  // initial tip error ~3 mm, ė(0) = 0
  model.system().realize(s, SimTK::Stage::Velocity);
  const ControlSample first = c.sample(s);
  const SimTK::Vec3 e0_W = first.p_des_W[0] - first.p_W[0];
  const double e0[2] = {~task.axes_W[0] * e0_W, ~task.axes_W[1] * e0_W};
  ASSERT_GT(std::abs(e0[0]), 1e-4);
  ASSERT_GT(std::abs(e0[1]), 1e-4);
  double worst[2] = {0, 0}, worst_swapped[2] = {0, 0};
  simulate(model, s, 1.0, [&](const SimTK::State& st) {
    const ControlSample cs = c.sample(st);
    const SimTK::Vec3 e_W = cs.p_des_W[0] - cs.p_W[0];
    const double t = st.getTime();
    for (int i = 0; i < 2; ++i) {
      const double e = ~task.axes_W[i] * e_W;
      worst[i] = std::max(worst[i], std::abs(e - secondOrder(wn[i], zeta[i], e0[i], 0, t)));
      worst_swapped[i] = std::max(worst_swapped[i], std::abs(e - secondOrder(wn[1 - i], zeta[1 - i], e0[i], 0, t)));
    }
  });
  for (int i = 0; i < 2; ++i) {
    EXPECT_LE(worst[i], kTaskClosedFormTol_m) << "axis " << i;
    EXPECT_GT(worst_swapped[i], 100 * kTaskClosedFormTol_m) << "axis " << i;  // the other axis' law does not fit
  }
  RecordProperty("max_closed_form_deviation_x_m", sci(worst[0]));
  RecordProperty("max_closed_form_deviation_z_m", sci(worst[1]));
  RecordProperty("swapped_gains_deviation_x_m", sci(worst_swapped[0]));
  RecordProperty("swapped_gains_deviation_z_m", sci(worst_swapped[1]));
}

// JT PD with K_x = diag(300, 900) N/m settles at J_aᵀ K_x e = G(q).
TEST(TaskSpaceControl, JacobianTransposePdPerAxisStiffnessSettlesAtGravityBalance) {
  HandModel model(loadUrdfFile(hand("planar_finger.urdf")));
  const SimTK::Vec3 target = tipAt(model, vec({0.6, 0.8}), "tip");
  const double Kx = 300, Kz = 900, c = 0.002;
  JacobianTransposeGains g;
  g.stiffness_N_per_m = {Kx, Kz};
  g.damping_Ns_per_m = {4, 6};
  g.joint_damping_Nms = c;
  JacobianTransposePd& pd = addJacobianTransposePd(model, fingertipTask(model, "tip"), makeCartesianStep(target, target, 0.0), g);
  EXPECT_EQ(pd.stiffnessPerAxis(), g.stiffness_N_per_m);
  model.finalize();
  SimTK::State s = model.makeState();
  setActuatedQ(model, s, vec({0.5, 0.9}));
  simulate(model, s, 4.0, [](const SimTK::State&) {});
  model.system().realize(s, SimTK::Stage::Velocity);
  const ControlSample cs = pd.sample(s);
  const PlanarFingerInertia p = handsim::testing::planarFingerInertia();
  const Eigen::Vector2d q(cs.q[0], cs.q[1]);
  const Eigen::Matrix2d J = planarJacobian(PlanarFingerGeometry{}, q);
  const Eigen::Vector2d e(cs.p_des_W[0][0] - cs.p_W[0][0], cs.p_des_W[0][2] - cs.p_W[0][2]);
  const Eigen::Vector2d residual = J.transpose() * (Eigen::Vector2d(Kx, Kz).asDiagonal() * e) - planarGravity(p, q);
  const Eigen::Vector2d residual_uniform = J.transpose() * (Kx * e) - planarGravity(p, q);
  constexpr double kSettledSpeed_rad_per_s = 1e-6;
  constexpr double kBalanceTol_Nm = 1e-7;
  EXPECT_LE(std::abs(cs.qdot[0]) + std::abs(cs.qdot[1]), kSettledSpeed_rad_per_s);
  EXPECT_LE(residual.norm(), kBalanceTol_Nm);
  EXPECT_GT(residual_uniform.norm(), 1e3 * kBalanceTol_Nm);  // K_z really acts on z
  RecordProperty("balance_residual_Nm", sci(residual.norm()));
  RecordProperty("uniform_gain_residual_Nm", sci(residual_uniform.norm()));
}

TEST(TaskSpaceControl, GainListsOfTheWrongSizeAreRefusedNamingTheSizes) {
  HandModel model(loadUrdfFile(hand("planar_finger.urdf")));
  auto ref = makeCartesianStep(SimTK::Vec3(0.05, 0, 0.05), SimTK::Vec3(0.05, 0, 0.05), 0);
  const StationTask task = fingertipTask(model, "tip");  // k = 2
  auto expectMessage = [](auto&& make, const std::vector<std::string>& words) {
    try {
      make();
      FAIL() << "no throw";
    } catch (const std::invalid_argument& e) {
      for (const std::string& w : words) EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
    }
  };
  const std::vector<std::string> k2 = {"'tip'", "expected 1 (all task axes) or 2 (one per task axis)"};
  auto with = [](std::vector<std::string> v, const std::string& w) { v.push_back(w); return v; };
  expectMessage([&] { TaskSpaceComputedTorque c(model, task, ref, {{1, 2, 3}, {1}, 0}); }, with(k2, "Kp has 3 entries"));
  expectMessage([&] { TaskSpaceComputedTorque c(model, task, ref, {{1}, {}, 0}); }, with(k2, "Kd has 0 entries"));
  expectMessage([&] { JacobianTransposePd c(model, task, ref, {{100, 200, 300}, {1}, 0}); },
                with(k2, "stiffness (N/m) has 3 entries"));
  expectMessage([&] { JacobianTransposePd c(model, task, ref, {{100}, {}, 0}); }, with(k2, "damping (N s/m) has 0 entries"));
  // A per-axis entry that is bad is named with its axis.
  expectMessage([&] { TaskSpaceComputedTorque c(model, task, ref, {{100, -1}, {10}, 0}); }, {"Kp of task axis 1"});
  // 1 entry and k entries are accepted.
  EXPECT_NO_THROW(TaskSpaceComputedTorque(model, task, ref, {{100}, {20, 30}, 0}));
  EXPECT_NO_THROW(JacobianTransposePd(model, task, ref, {{100, 200}, {2}, 0}));
}
