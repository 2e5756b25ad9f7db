// Cartesian impedance and force tracking (control/impedance_control.h) on the
// planar finger against a wall: the steady force against the springs-in-series
// closed form and against static equilibrium on the closed-form finger
// (model/planar_dynamics.h); the force transient under inertia shaping against
// the closed-form error dynamics (known stiffness and the integral scheme); the
// guarded approach of barrett_paper_force.yaml over a Ke sweep. Sensing
// (control/force_sensor.h): J⁻ᵀ τ_ext against the contact model's force, the
// sensor lag against its first-order closed form, noisy tracking within the
// loop's filtered-noise band; the adaptive stiffness estimate against the
// gradient law's closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

// before contact_test_util.h (its handsim::testing would hide gtest's ::testing)
#include "tests/experiments_test_util.h"

#include "contact_test_util.h"
#include "control/force_sensor.h"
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

// How the law of FingerAtWall senses the tip force.
struct Sensing {
  bool joint_torque = false;     // J⁻ᵀ τ_ext instead of the contact model's force
  double noise_N = 0, period_s = 1e-3;
  std::uint64_t seed = 1;
};

// The finger with its tip at (x, kZ0) at rest, a wall at xe (no friction) and an impedance law.
struct FingerAtWall {
  HandModel model{handsim::testing::planarFinger(), handsim::testing::planarOptions(true)};
  std::unique_ptr<ContactModel> contact;
  CartesianImpedance* law = nullptr;
  TipForceSensor contact_force, joint_torque_force;  // the two sources, noise-free (F_Tip_W, N)
  SimTK::State s;

  FingerAtWall(double x0, double xe, double Ke, double Be, std::shared_ptr<const CartesianReference> ref,
               const ImpedanceGains& gains, const Sensing& sensing = {}, const ForceTrackingOptions& tracking = {}) {
    ContactOptions copt;
    copt.friction = false;
    contact = std::make_unique<ContactModel>(
        model, std::vector<ContactObjectSpec>{makeWall("wall", SimTK::Vec3(xe, 0, 0), SimTK::UnitVec3(-1, 0, 0),
                                                       handsim::testing::material(Ke, Be))},
        std::vector<ContactPointSpec>{fingertipPoint("tip")}, copt);
    const ContactModel* cm = contact.get();
    const StationTask task = fingertipTask(model, "tip");
    contact_force = [cm](const SimTK::State& st) { return -cm->report(st).at(0).F_Hand_W; };
    joint_torque_force = makeJointTorqueTipForceSensor(
        model, task, [cm](const SimTK::State& st) { return cm->handGeneralizedForces(st); });
    TipForceSensor sensor = withSensorNoise(sensing.joint_torque ? joint_torque_force : contact_force, sensing.noise_N,
                                            sensing.period_s, sensing.seed);
    law = &addCartesianImpedance(model, task, std::move(ref), gains, sensor, {}, tracking);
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
// With `joint_torque` the law senses J⁻ᵀ τ_ext, which also is compared with the contact force.
void expectClosedFormTransient(double Kx, double kf, bool joint_torque = false) {
  constexpr double kSensorTol_N = 1e-9;  // J⁻ᵀ τ_ext vs the contact model's force (round-off of J⁻ᵀ)
  const double xe = 0.062, Ke = 2e4, Be = 2, Fd = 3, m = 0.05, B = 20;
  ImpedanceGains g;
  g.stiffness_N_per_m = {Kx, 1000};
  g.damping_Ns_per_m = {B, 20};
  g.inertia_kg = {m};
  g.force_gain = {kf, 0};
  g.F_Tip_W_desired = SimTK::Vec3(Fd, 0, 0);
  const SimTK::Vec3 pr(forceTrackingReference(xe, Fd, Ke), 0, kZ0);  // known stiffness ([Seraji1997])
  Sensing sensing;
  sensing.joint_torque = joint_torque;
  FingerAtWall f(xe, xe, Ke, Be, makeCartesianStep(pr, pr, 0.0), g, sensing);
  const double b = B + (1 + kf) * Be, k = Kx + (1 + kf) * Ke;
  double worst = 0, t_worst = 0, worst_sensor = 0;
  simulate(f.model, f.s, 0.03, 5e-4, [&](const SimTK::State& st) {
    double e, ed;
    dampedOscillatorResponse(m, b, k, -Fd / Ke, 0, st.getTime(), e, ed);
    const double err = std::abs(f.force_N(st) - (Fd + Ke * e + Be * ed));
    if (err > worst) worst = err, t_worst = st.getTime();
    worst_sensor = std::max(worst_sensor, (f.law->sensedForce(st) - f.contact_force(st)).norm());
  });
  EXPECT_LT(worst, kTransientTol_N) << "Kx " << Kx << " kf " << kf << " at t = " << t_worst;
  EXPECT_LT(worst_sensor, kSensorTol_N) << "sensed vs contact force";
  ::testing::Test::RecordProperty("max_force_error_N", test::sci(worst));
  ::testing::Test::RecordProperty("max_sensor_error_N", test::sci(worst_sensor));
  f.model.system().realize(f.s, SimTK::Stage::Velocity);
  EXPECT_NEAR(f.force_N(f.s), Fd, 1e-3 * Fd);
}

TEST(ForceTracking, KnownStiffnessFollowsClosedFormErrorDynamics) { expectClosedFormTransient(1000, 0); }

TEST(ForceTracking, IntegralSchemeFollowsClosedFormErrorDynamics) { expectClosedFormTransient(0, 1); }

// The same two transients with the law sensing F = (P J)ᵀ⁺ (-τ_ext) from the contact's joint
// torques: equal to the contact force (the contact is at the station, J is square) to round-off.
TEST(ForceSensing, JointTorqueSensingEqualsContactForceInTheLoop) {
  expectClosedFormTransient(1000, 0, true);
  expectClosedFormTransient(0, 1, true);
}

// tipForceFromJointTorques against a hand-made planar case: J = [[a, b], [c, d]] on (x, z),
// τ = Jᵀ F_Hand; and the least-squares case of one task axis of two joints.
TEST(ForceSensing, JointTorqueInversionClosedForm) {
  constexpr double kTol_N = 1e-12;
  SimTK::Matrix J(3, 2, 0.0);
  J(0, 0) = 0.07, J(0, 1) = 0.02, J(2, 0) = -0.05, J(2, 1) = 0.04;
  const SimTK::Vec3 F_Hand_W(-3, 0, 1.5);
  SimTK::Vector tau(2);
  for (int u = 0; u < 2; ++u) tau[u] = J(0, u) * F_Hand_W[0] + J(2, u) * F_Hand_W[2];
  Eigen::MatrixXd P(2, 3);
  P << 1, 0, 0, 0, 0, 1;
  EXPECT_LT((tipForceFromJointTorques(J, P, tau) + F_Hand_W).norm(), kTol_N);
  // one axis (x), two joints: f = -(j · τ) / |j|², j = (J(0,0), J(0,1)) (the normal equations)
  Eigen::MatrixXd Px(1, 3);
  Px << 1, 0, 0;
  const double jj = J(0, 0) * J(0, 0) + J(0, 1) * J(0, 1), f = -(J(0, 0) * tau[0] + J(0, 1) * tau[1]) / jj;
  EXPECT_NEAR(tipForceFromJointTorques(J, Px, tau)[0], f, kTol_N);
  EXPECT_THROW(tipForceFromJointTorques(J, P, SimTK::Vector(3, 0.0)), std::invalid_argument);
}

// Seeded noise: the same (seed, sample, component) gives the same draw; the sample mean and
// variance of 20000 draws are those of a standard normal within 5 standard errors.
TEST(ForceSensing, SensorGaussianIsSeededStandardNormal) {
  const int n = 20000;
  double sum = 0, sum2 = 0;
  for (int k = 0; k < n; ++k) {
    const double x = sensorGaussian(7, k, 1);
    sum += x, sum2 += x * x;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_LT(std::abs(mean), 5 / std::sqrt(n));
  EXPECT_LT(std::abs(var - 1), 5 * std::sqrt(2.0 / n));
  EXPECT_EQ(sensorGaussian(7, 12, 2), sensorGaussian(7, 12, 2));
  EXPECT_NE(sensorGaussian(7, 12, 2), sensorGaussian(8, 12, 2));
  EXPECT_THROW(withSensorNoise([](const SimTK::State&) { return SimTK::Vec3(0); }, 0.1, 0, 1), std::invalid_argument);
}

// A lagged sensor on a finger resting at the springs-in-series equilibrium (the law uses no
// sensed force: no force gain, no shaping, so the true force stays F_ss): the sensed force is
// the first-order closed form F_s(t) = F_ss (1 - e^(-t/T)), from F_s(0) = 0.
TEST(ForceSensing, LaggedSensorFollowsFirstOrderClosedForm) {
  constexpr double kLagRelTol = 1e-6;  // vs F_ss (integrator accuracy 1e-10)
  const double xe = 0.062, Ke = 1000, Be = 5, Kd = 400, delta = 0.005, T = 0.02;
  const double F_ss = seriesSpringForce(Kd, Ke, delta);
  ImpedanceGains g;
  g.stiffness_N_per_m = {Kd};
  g.damping_Ns_per_m = {6};
  g.sensor_lag_s = T;
  const SimTK::Vec3 pd(xe + delta, 0, kZ0);
  FingerAtWall f(xe + F_ss / Ke, xe, Ke, Be, makeCartesianStep(pd, pd, 0.0), g);
  double worst = 0;
  simulate(f.model, f.s, 0.1, 1e-3, [&](const SimTK::State& st) {
    const double cf = F_ss * (1 - std::exp(-st.getTime() / T));
    worst = std::max(worst, std::abs(f.law->sensedForce(st)[0] - cf));
  });
  EXPECT_LT(worst, kLagRelTol * F_ss);
  ::testing::Test::RecordProperty("max_lag_error_N", test::sci(worst));
}

// Noisy, lagged joint-torque sensing in the integral scheme (force axis x, inertia shaping):
// the loop (m s² + B s)(1 + T s) + (1 + kf)(Ke + Be s) has its slow pole at about
// 1 / τ_c, τ_c = (B + (1 + kf) Be) / ((1 + kf) Ke); noise of std σ held over periods h reaches
// the force (1:1 at low frequency) as an AR(1) process of std σ_F = σ √((1 - a) / (1 + a)),
// a = e^(-h/τ_c) (the lag only filters more). After 10 τ_c every sample is within 5 σ_F of F_d.
TEST(ForceSensing, NoisyLaggedTrackingStaysWithinTheFilteredNoiseBand) {
  constexpr double kBandSigmas = 5;
  const double xe = 0.062, Ke = 2e4, Be = 2, Fd = 3, m = 0.05, B = 200, kf = 1, T = 0.002;
  const double sigma = 0.2, h = 1e-3;
  ImpedanceGains g;
  g.stiffness_N_per_m = {0, 1000};
  g.damping_Ns_per_m = {B, 20};
  g.inertia_kg = {m};
  g.force_gain = {kf, 0};
  g.F_Tip_W_desired = SimTK::Vec3(Fd, 0, 0);
  g.sensor_lag_s = T;
  Sensing sensing;
  sensing.joint_torque = true;
  sensing.noise_N = sigma;
  sensing.period_s = h;
  sensing.seed = 3;
  const SimTK::Vec3 p(xe, 0, kZ0);
  FingerAtWall f(xe, xe, Ke, Be, makeCartesianStep(p, p, 0.0), g, sensing);
  const double tau_c = (B + (1 + kf) * Be) / ((1 + kf) * Ke), a = std::exp(-h / tau_c);
  const double sigma_F = sigma * std::sqrt((1 - a) / (1 + a)), band = kBandSigmas * sigma_F;
  double worst = 0, sum = 0;
  int n = 0;
  simulate(f.model, f.s, 0.3, 5e-4, [&](const SimTK::State& st) {
    if (st.getTime() < 10 * tau_c) return;
    const double err = f.force_N(st) - Fd;
    worst = std::max(worst, std::abs(err));
    sum += err, ++n;
  }, 1e-8);
  EXPECT_LT(worst, band) << "band 5 σ_F = " << band << " N (σ_F = " << sigma_F << " N)";
  ::testing::Test::RecordProperty("max_force_error_N", test::sci(worst));
  ::testing::Test::RecordProperty("mean_force_error_N", test::sci(sum / n));
  ::testing::Test::RecordProperty("band_N", test::sci(band));
}

// Adaptive stiffness ([Seraji1997]) on a spring wall (Be = 0: F = Ke δ exactly, frictionless)
// from rest at the equilibrium of the initial estimate K̂0 = Ke / 4, δ(0) = F_d (K/K̂0 + 1)/(K + Ke)
// (the feed-forward F_d with p_r = x_e + F_d / K̂0): the tip stays in contact, δ >> δ0, so the
// gradient law is dK̂/dt = γ (Ke - K̂): K̂(t) = Ke + (K̂0 - Ke) e^(-γ t), within 1 % of the
// initial error from ln(100) / γ on; the force ends at F_d.
TEST(AdaptiveStiffness, EstimateConvergesAtTheGradientLawRate) {
  constexpr double kEstimateRelTol = 1e-6;  // K̂ vs its closed form, relative to Ke
  const double xe = 0.062, Ke = 2e4, Fd = 3, K = 1000, gamma = 20, K0 = Ke / 4;
  ImpedanceGains g;
  g.stiffness_N_per_m = {K, 1000};
  g.damping_Ns_per_m = {20, 20};
  g.F_Tip_W_desired = SimTK::Vec3(Fd, 0, 0);
  ForceTrackingOptions t;
  t.mode = ForceTracking::Adaptive;
  t.environment_position_m = xe;
  t.environment_stiffness_N_per_m = K0;
  t.adaptation_rate_per_s = gamma;
  t.adaptation_deadband_m = 1e-9;
  const SimTK::Vec3 p(xe, 0, kZ0);  // x: replaced by the force axis' reference
  const double delta0 = Fd * (K / K0 + 1) / (K + Ke);
  FingerAtWall f(xe + delta0, xe, Ke, 0, makeCartesianStep(p, p, 0.0), g, {}, t);
  const double t_conv = std::log(100.0) / gamma, t_end = 2 * t_conv;
  double worst = 0;
  simulate(f.model, f.s, t_end, 1e-3, [&](const SimTK::State& st) {
    const double cf = Ke + (K0 - Ke) * std::exp(-gamma * st.getTime());
    worst = std::max(worst, std::abs(f.law->stiffnessEstimate(st) - cf));
    if (st.getTime() >= t_conv) {
      EXPECT_LE(std::abs(f.law->stiffnessEstimate(st) - Ke), 0.01 * std::abs(K0 - Ke)) << "t " << st.getTime();
    }
  });
  EXPECT_LT(worst, kEstimateRelTol * Ke);
  f.model.system().realize(f.s, SimTK::Stage::Velocity);
  EXPECT_NEAR(f.force_N(f.s), Fd, kTrackingRelTol * Fd);
  ::testing::Test::RecordProperty("max_estimate_error_N_per_m", test::sci(worst));
  ::testing::Test::RecordProperty("t_convergence_1pct_s", test::sci(t_conv));
  ::testing::Test::RecordProperty("final_force_N", test::sci(f.force_N(f.s)));
}

TEST(AdaptiveStiffness, RefusesBadOptions) {
  HandModel model(handsim::testing::planarFinger(), handsim::testing::planarOptions(true));
  ImpedanceGains g;
  g.stiffness_N_per_m = {1000};
  g.damping_Ns_per_m = {20};
  g.F_Tip_W_desired = SimTK::Vec3(3, 0, 0);
  ForceTrackingOptions t;
  t.mode = ForceTracking::Adaptive;
  t.environment_position_m = 0.062;
  t.environment_stiffness_N_per_m = 1e4;
  t.adaptation_rate_per_s = 10;
  const SimTK::Vec3 p(0.06, 0, kZ0);
  const TipForceSensor zero = [](const SimTK::State&) { return SimTK::Vec3(0); };
  const auto make = [&](const ImpedanceGains& gg, const ForceTrackingOptions& tt, TipForceSensor sensor) {
    CartesianImpedance law(model, fingertipTask(model, "tip"), makeCartesianStep(p, p, 0), gg, sensor, {}, tt);
  };
  EXPECT_NO_THROW(make(g, t, zero));
  EXPECT_THROW(make(g, t, {}), std::invalid_argument);  // adaptive needs a sensor
  ForceTrackingOptions bad = t;
  bad.adaptation_rate_per_s = 0;
  EXPECT_THROW(make(g, bad, zero), std::invalid_argument);
  bad = t;
  bad.environment_position_m = NAN;
  EXPECT_THROW(make(g, bad, zero), std::invalid_argument);
  ImpedanceGains g0 = g;
  g0.stiffness_N_per_m = {0};  // a force axis cannot follow a reference
  EXPECT_THROW(make(g0, t, zero), std::invalid_argument);
  g0 = g;
  g0.F_Tip_W_desired = SimTK::Vec3(0);
  EXPECT_THROW(make(g0, t, zero), std::invalid_argument);
  g0 = g;
  g0.sensor_lag_s = 0.01;
  EXPECT_THROW(make(g0, {}, {}), std::invalid_argument);  // a lag needs a sensor
}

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

namespace {

// barrett_paper_force.yaml shortened (0.8 s, 1 ms samples) with `edit` applied.
RunOutcome runPaperForce(const std::string& dir, const std::function<void(YAML::Node&)>& edit) {
  YAML::Node root = readConfigYaml(test::shippedConfig("barrett_paper_force.yaml"));
  setConfigPath(root, "sample_interval_s", YAML::Node(1e-3));
  setConfigPath(root, "duration_s", YAML::Node(0.8));
  edit(root);
  const Config cfg = parseConfig(root, test::shippedConfig("barrett_paper_force.yaml"));
  return runExperiment(cfg, test::freshDir(dir));
}

// controller.force_sensor.source joint_torque in the shipped guarded approach: the sensed force
// (J⁻ᵀ τ_ext, logged) equals the contact model's at every sample, and the run tracks F_d.
TEST(ForceSensing, ConfigJointTorqueSensorEqualsContactForce) {
  constexpr double kSensorTol_N = 1e-9;
  const RunOutcome r = runPaperForce("jt_sensor", [](YAML::Node& root) {
    setConfigPath(root, "controller.force_sensor.source", YAML::Node("joint_torque"));
    setConfigPath(root, "controller.force_tracking", YAML::Node("integral"));
  });
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_LT(r.metric("sensed_force_error_max_N"), kSensorTol_N);
  EXPECT_LE(r.metric("fn_final_error_pct"), 100 * kTrackingRelTol);
  ::testing::Test::RecordProperty("sensed_force_error_max_N", test::sci(r.metric("sensed_force_error_max_N")));
}

// The shipped adaptive config (barrett_paper_force_adaptive.yaml): a position axis with
// p_r = x_e + F_d / K̂e from K̂e(0) = Ke / 4 on a 1e4 N/m wall; once the contact has settled
// (Be δ̇ -> 0) K̂e approaches Ke at the rate γ = 20 1/s: at the end (1.5 s, 1.49 s of contact,
// e^(-γ t) ~ 1e-13) it is within 1 % of Ke and the force within 1 % of F_d; known_stiffness with
// the true Ke reaches F_d as well.
TEST(AdaptiveStiffness, ShippedConfigConvergesToTheWallStiffness) {
  YAML::Node root = readConfigYaml(test::shippedConfig("barrett_paper_force_adaptive.yaml"));
  const Config cfg = parseConfig(root, test::shippedConfig("barrett_paper_force_adaptive.yaml"));
  const double Ke = cfg.objects.at(0).stiffness_N_per_m;
  RunOutcome r = runExperiment(cfg, test::freshDir("adaptive"));
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_NEAR(r.metric("stiffness_estimate_final_N_per_m"), Ke, 0.01 * Ke);
  EXPECT_LE(r.metric("fn_final_error_pct"), 100 * kTrackingRelTol);
  ::testing::Test::RecordProperty("stiffness_estimate_final_N_per_m", test::sci(r.metric("stiffness_estimate_final_N_per_m")));
  setConfigPath(root, "controller.force_tracking", YAML::Node("known_stiffness"));
  setConfigPath(root, "controller.environment_stiffness_N_per_m", YAML::Node(Ke));
  root["controller"].remove("adaptation_rate_per_s");
  r = runExperiment(parseConfig(root, test::shippedConfig("barrett_paper_force_adaptive.yaml")), test::freshDir("known"));
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_LE(r.metric("fn_final_error_pct"), 100 * kTrackingRelTol);
}

TEST(ForceTracking, ConfigErrorNamesTheMissingEnvironmentKey) {
  YAML::Node root = readConfigYaml(test::shippedConfig("barrett_paper_force.yaml"));
  setConfigPath(root, "controller.force_tracking", YAML::Node("adaptive"));
  setConfigPath(root, "controller.environment_position_mm", YAML::Node(62));
  try {
    parseConfig(root, test::shippedConfig("barrett_paper_force.yaml"));
    ADD_FAILURE() << "adaptive force tracking accepted without environment_stiffness_N_per_m";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("barrett_paper_force.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("controller.environment_stiffness_N_per_m"), std::string::npos) << what;
    EXPECT_NE(what.find("required for force_tracking 'adaptive'"), std::string::npos) << what;
  }
  root = readConfigYaml(test::shippedConfig("barrett_paper_force.yaml"));
  setConfigPath(root, "controller.force_sensor.source", YAML::Node("strain_gauge"));
  EXPECT_THROW(parseConfig(root, test::shippedConfig("barrett_paper_force.yaml")), ConfigError);
}

}  // namespace
