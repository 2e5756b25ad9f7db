// Cartesian impedance and force tracking (control/impedance_control.h) on the
// planar finger against a wall: the steady force against the springs-in-series
// closed form and against static equilibrium on the closed-form finger
// (model/planar_dynamics.h); the force transient under inertia shaping against
// the closed-form error dynamics (known stiffness and the integral scheme); the
// guarded approach of barrett_paper_force.yaml over a Ke sweep.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

// before contact_test_util.h (its handsim::testing would hide gtest's ::testing)
#include "tests/experiments_test_util.h"

#include "contact_test_util.h"
#include "control/impedance_control.h"
#include "control_test_util.h"
#include "experiments/config.h"
#include "model/planar_dynamics.h"
#include "model/planar_kinematics.h"

using namespace handsim;

namespace {

constexpr double kSteadyRelTol = 1e-5;        // steady force vs K_d K_e Δ / (K_d + K_e)
constexpr double kEquilibriumRelTol = 1e-5;   // Jᵀ F vs τ - G on the closed-form finger
constexpr double kTransientTol_N = 1e-5;      // simulated force vs the closed-form error dynamics
constexpr double kAccuracy = 1e-10;           // RK-Merson accuracy
constexpr double kForceLimitFactor = 2.0;     // guarded approach: peak <= 2 F_d at impact
constexpr double kTrackingRelTol = 0.01;      // final force within 1 % of F_d

const double kZ0 = 0.0697;  // tip height (m), the paper's impact height

// The finger with its tip at (x, kZ0) at rest, a wall at xe (no friction) and an impedance law.
struct FingerAtWall {
  HandModel model{handsim::testing::planarFinger(), handsim::testing::planarOptions(true)};
  std::unique_ptr<ContactModel> contact;
  CartesianImpedance* law = nullptr;
  SimTK::State s;

  FingerAtWall(double x0, double xe, double Ke, double Be, std::shared_ptr<const CartesianReference> ref,
               const ImpedanceGains& gains) {
    ContactOptions copt;
    copt.friction = false;
    contact = std::make_unique<ContactModel>(
        model, std::vector<ContactObjectSpec>{makeWall("wall", SimTK::Vec3(xe, 0, 0), SimTK::UnitVec3(-1, 0, 0),
                                                       handsim::testing::material(Ke, Be))},
        std::vector<ContactPointSpec>{fingertipPoint("tip")}, copt);
    const ContactModel* cm = contact.get();
    TipForceSensor sensor = [cm](const SimTK::State& st) { return -cm->report(st).at(0).F_Hand_W; };
    law = &addCartesianImpedance(model, fingertipTask(model, "tip"), std::move(ref), gains, sensor);
    model.finalize();
    s = model.makeState();
    const PlanarIkResult ik = planarIk(PlanarFingerGeometry{}, Eigen::Vector2d(x0, kZ0), 1);
    handsim::testing::setPlanarState(model, s, ik.q_rad, Eigen::Vector2d::Zero());
  }
  double force_N(const SimTK::State& st) const { return contact->report(st).at(0).normal_force_N; }
};

// RK-Merson from `state` to t_end, calling f every sample_s (stepTo may return early at
// the contact's events: each sample time is reached by repeated calls).
void simulate(HandModel& model, SimTK::State& state, double t_end, double sample_s,
              const std::function<void(const SimTK::State&)>& f, double accuracy = kAccuracy) {
  SimTK::RungeKuttaMersonIntegrator integ(model.system());
  integ.setAccuracy(accuracy);
  integ.initialize(state);
  const int n = static_cast<int>(std::lround(t_end / sample_s));
  for (int k = 1; k <= n; ++k) {
    while (integ.getTime() < k * sample_s) integ.stepTo(k * sample_s);
    model.system().realize(integ.getState(), SimTK::Stage::Velocity);
    f(integ.getState());
  }
  state = integ.getState();
}

TEST(ImpedanceControl, SteadyForceIsSpringsInSeriesAndInStaticEquilibrium) {
  const double xe = 0.062, Ke = 1000, Be = 5, Kd = 400, delta = 0.005;
  ImpedanceGains g;
  g.stiffness_N_per_m = {Kd};
  g.damping_Ns_per_m = {6};
  const SimTK::Vec3 p0(xe - 0.002, 0, kZ0), pd(xe + delta, 0, kZ0);
  FingerAtWall f(p0[0], xe, Ke, Be, makeCartesianStep(pd, pd, 0.0), g);
  simulate(f.model, f.s, 0.5, 0.5, [](const SimTK::State&) {});
  f.model.system().realize(f.s, SimTK::Stage::Velocity);
  const double F = f.force_N(f.s), F_cf = seriesSpringForce(Kd, Ke, delta);
  EXPECT_NEAR(F, F_cf, kSteadyRelTol * F_cf) << "K_d K_e Δ / (K_d + K_e) = " << F_cf;
  ::testing::Test::RecordProperty("steady_rel_error", test::sci(std::abs(F - F_cf) / F_cf));
  // Static equilibrium on the closed-form finger: τ = G(q) + Jᵀ (F, 0) (plane x, z).
  const ControlSample cs = f.law->sample(f.s);
  const Eigen::Vector2d q = handsim::testing::planarQ(f.model, f.s), tau(cs.tau[0], cs.tau[1]);
  const Eigen::Vector2d G = planarGravity(handsim::testing::planarFingerInertia(9.80665), q);
  const Eigen::Vector2d JtF = planarJacobian(PlanarFingerGeometry{}, q).transpose() * Eigen::Vector2d(F, 0);
  EXPECT_LT((JtF - (tau - G)).norm(), kEquilibriumRelTol * tau.norm()) << "Jᵀ F vs τ - G";
  ::testing::Test::RecordProperty("equilibrium_rel_error", test::sci((JtF - (tau - G)).norm() / tau.norm()));
}

// Force tracking with inertia shaping from rest at the wall: e = x - x_ss obeys
// m ë + (B + (1 + kf) Be) ė + (K + (1 + kf) Ke) e = 0, e(0) = -F_d / Ke, and F = F_d + Ke e + Be ė.
void expectClosedFormTransient(double Kx, double kf) {
  const double xe = 0.062, Ke = 2e4, Be = 2, Fd = 3, m = 0.05, B = 20;
  ImpedanceGains g;
  g.stiffness_N_per_m = {Kx, 1000};
  g.damping_Ns_per_m = {B, 20};
  g.inertia_kg = {m};
  g.force_gain = {kf, 0};
  g.F_Tip_W_desired = SimTK::Vec3(Fd, 0, 0);
  const SimTK::Vec3 pr(forceTrackingReference(xe, Fd, Ke), 0, kZ0);  // known stiffness ([Seraji1997])
  FingerAtWall f(xe, xe, Ke, Be, makeCartesianStep(pr, pr, 0.0), g);
  const double b = B + (1 + kf) * Be, k = Kx + (1 + kf) * Ke;
  double worst = 0, t_worst = 0;
  simulate(f.model, f.s, 0.03, 5e-4, [&](const SimTK::State& st) {
    double e, ed;
    dampedOscillatorResponse(m, b, k, -Fd / Ke, 0, st.getTime(), e, ed);
    const double err = std::abs(f.force_N(st) - (Fd + Ke * e + Be * ed));
    if (err > worst) worst = err, t_worst = st.getTime();
  });
  EXPECT_LT(worst, kTransientTol_N) << "Kx " << Kx << " kf " << kf << " at t = " << t_worst;
  ::testing::Test::RecordProperty("max_force_error_N", test::sci(worst));
  f.model.system().realize(f.s, SimTK::Stage::Velocity);
  EXPECT_NEAR(f.force_N(f.s), Fd, 1e-3 * Fd);
}

TEST(ForceTracking, KnownStiffnessFollowsClosedFormErrorDynamics) { expectClosedFormTransient(1000, 0); }

TEST(ForceTracking, IntegralSchemeFollowsClosedFormErrorDynamics) { expectClosedFormTransient(0, 1); }

TEST(ForceTracking, ClosedFormsOfTheHelpers) {
  EXPECT_DOUBLE_EQ(seriesSpringForce(400, 1000, 0.005), 400.0 * 1000 * 0.005 / 1400);
  EXPECT_EQ(seriesSpringForce(400, 1000, -0.001), 0);
  EXPECT_DOUBLE_EQ(forceTrackingReference(0.062, 5, 1e7), 0.062 + 5e-7);
  EXPECT_THROW(forceTrackingReference(0.062, 5, 0), std::invalid_argument);
  // the three damping cases satisfy m ë + b ė + k e = 0 (central differences) and the initial values
  for (double b : {0.2, 2.0, 20.0}) {
    const double m = 0.1, k = 10, h = 1e-5, t = 0.37;
    double e0, v0, em, vm, ep, vp, e, v;
    dampedOscillatorResponse(m, b, k, 0.01, -0.3, 0, e0, v0);
    EXPECT_NEAR(e0, 0.01, 1e-15);
    EXPECT_NEAR(v0, -0.3, 1e-14);
    dampedOscillatorResponse(m, b, k, 0.01, -0.3, t - h, em, vm);
    dampedOscillatorResponse(m, b, k, 0.01, -0.3, t, e, v);
    dampedOscillatorResponse(m, b, k, 0.01, -0.3, t + h, ep, vp);
    EXPECT_NEAR((ep - em) / (2 * h), v, 1e-8) << "b " << b;
    EXPECT_NEAR(m * (vp - vm) / (2 * h) + b * v + k * e, 0, 1e-6) << "b " << b;
  }
}

TEST(ForceTracking, RefusesShapingWithoutSensor) {
  HandModel model(handsim::testing::planarFinger(), handsim::testing::planarOptions(true));
  ImpedanceGains g;
  g.stiffness_N_per_m = {100};
  g.damping_Ns_per_m = {1};
  g.inertia_kg = {0.1};
  const SimTK::Vec3 p(0.06, 0, kZ0);
  EXPECT_THROW(CartesianImpedance(model, fingertipTask(model, "tip"), makeCartesianStep(p, p, 0), g, {}),
               std::invalid_argument);
  g.inertia_kg = {0};
  EXPECT_THROW(CartesianImpedance(model, fingertipTask(model, "tip"), makeCartesianStep(p, p, 0), g,
                                  [](const SimTK::State&) { return SimTK::Vec3(0); }),
               std::invalid_argument);
}

// barrett_paper_force.yaml (Ke unknown to the controller) with Ke = 1e3, 1e5, 1e7 N/m, the
// tip starting 2 mm from the wall (q = 27°, 45°; the approach at the guard speed is the
// config's): the located peak stays below 2 F_d and the force ends within 1 % of F_d.
TEST(GuardedApproach, NeverExceedsItsForceLimitOverKeSweep) {
  for (double Ke : {1e3, 1e5, 1e7}) {
    YAML::Node root = readConfigYaml(test::shippedConfig("barrett_paper_force.yaml"));
    setConfigPath(root, "objects.0.stiffness_N_per_m", YAML::Node(Ke));
    setConfigPath(root, "sample_interval_s", YAML::Node(1e-3));
    setConfigPath(root, "duration_s", YAML::Node(0.8));
    setConfigPath(root, "initial.q_deg.j1", YAML::Node(27));
    setConfigPath(root, "initial.q_deg.j2", YAML::Node(45));
    const Config cfg = parseConfig(root, test::shippedConfig("barrett_paper_force.yaml"));
    const RunOutcome r = runExperiment(cfg, test::freshDir("ke" + test::sci(Ke)));
    ASSERT_TRUE(r.ok) << r.reason;
    const double Fd = r.metric("fn_target_N");
    EXPECT_LE(r.metric("peak_fn_N"), kForceLimitFactor * Fd) << "Ke " << Ke;
    EXPECT_LE(r.metric("fn_final_error_pct"), 100 * kTrackingRelTol) << "Ke " << Ke;
    ::testing::Test::RecordProperty("peak_N_at_Ke_" + test::sci(Ke), test::sci(r.metric("peak_fn_N")));
  }
}

// Hybrid force/position control: a force axis along the wall normal (x), a position axis
// along the wall (z). From rest at F = F_d the tip slides 10 mm down the wall in 0.2 s
// (minimum jerk) while pushing. With an exact model and a frictionless wall the closed loop
// Λ (ẍ - a_ff) = w - F has the exact solution z = z_r, F = F_d (no inertia shaping needed):
// the errors are the integrator's.
TEST(HybridControl, SlidesAlongTheWallWhileTrackingTheNormalForce) {
  constexpr double kTangentialBound_m = 1e-6, kNormalForceRelBound = 1e-4, kFinalTangential_m = 1e-6;
  const double xe = 0.062, Ke = 1e5, Be = 50, Fd = 5;
  ImpedanceGains g;
  g.stiffness_N_per_m = {0, 300};
  g.damping_Ns_per_m = {400, 8};
  g.force_gain = {4, 0};
  g.F_Tip_W_desired = SimTK::Vec3(Fd, 0, 0);
  const SimTK::Vec3 p0(xe, 0, kZ0), p1(xe, 0, kZ0 - 0.01);
  auto ref = makeCartesianMinimumJerk(p0, p1, 0.05, 0.2);
  FingerAtWall f(xe + Fd / Ke, xe, Ke, Be, ref, g);
  double worst_z = 0, worst_F = 0;
  simulate(f.model, f.s, 0.45, 1e-3, [&](const SimTK::State& st) {
    const ControlSample c = f.law->sample(st);
    worst_z = std::max(worst_z, std::abs(c.p_des_W[0][2] - c.p_W[0][2]));
    worst_F = std::max(worst_F, std::abs(f.force_N(st) - Fd));
  }, 1e-8);
  ::testing::Test::RecordProperty("max_height_error_m", test::sci(worst_z));
  ::testing::Test::RecordProperty("max_force_error_N", test::sci(worst_F));
  EXPECT_LT(worst_z, kTangentialBound_m);
  EXPECT_LT(worst_F, kNormalForceRelBound * Fd);
  f.model.system().realize(f.s, SimTK::Stage::Velocity);
  const ControlSample c = f.law->sample(f.s);
  EXPECT_LT(std::abs(c.p_W[0][2] - p1[2]), kFinalTangential_m);
  EXPECT_NEAR(f.force_N(f.s), Fd, kTrackingRelTol * Fd);
}

TEST(ForceTracking, ImpedanceKeysBelongToKindImpedance) {
  YAML::Node root = readConfigYaml(test::shippedConfig("barrett_paper_force.yaml"));
  EXPECT_NO_THROW(parseConfig(root, test::shippedConfig("barrett_paper_force.yaml")));
  setConfigPath(root, "controller.kind", YAML::Node("jacobian_transpose"));
  try {
    parseConfig(root, test::shippedConfig("barrett_paper_force.yaml"));
    ADD_FAILURE() << "force_gain accepted for kind jacobian_transpose";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("only for kind 'impedance'"), std::string::npos) << e.what();
  }
}

}  // namespace
