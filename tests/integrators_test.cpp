// Integrators on contact runs: exact sample times, event location against a
// closed-form crossing time, agreement of CVODE / CPodes / RK-Merson,
// stiffness sweep Ke = 1e3..1e8, Barrett mimic couplings under CVODE,
// failure reporting and bad options.
#include "sim/integrators.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "contact_test_util.h"
#include "model/urdf_loader.h"

namespace handsim {
namespace {

using testing::addJointTorque;
using testing::material;
using testing::planarFinger;
using testing::planarOptions;
using testing::planarQ;
using testing::planarU;
using testing::setPlanarState;

constexpr double kEventTimeTol_s = 1e-9;        // acceptance bound on event times
constexpr double kCouplingTol_rad = 1e-8;       // acceptance bound on the couplings
constexpr double kAgreementTol = 2e-5;          // rad, rad/s: runs at accuracy 1e-8 over 0.3 s with contact
constexpr double kSampleTimeTol_s = 1e-12;
const char* const kIntegrators[] = {"rk-merson", "cpodes", "cvode"};

// Planar finger with gravity pushed by constant joint torques into a wall at
// x = xe (outward normal -x), starting at rest at q = (-0.3, 0.6): tip at x = 0.09553 m.
struct PushRun {
  SimulationResult result;
  Eigen::Vector2d q_end, u_end;
  double max_penetration_m = 0;
  std::vector<double> sample_times;
};

PushRun runPush(const std::string& integrator, double Ke, double t_final, double accuracy) {
  HandModel model(planarFinger(), planarOptions(true));
  ContactOptions copt;
  ContactModel contact(model,
                       {makeWall("wall", SimTK::Vec3(0.0975, 0, 0), SimTK::UnitVec3(-1, 0, 0),
                                 material(Ke, 2 * std::sqrt(Ke * 0.01) * 0.2, 0.3))},
                       {fingertipPoint("tip")}, copt);
  addJointTorque(model, "j1", 0.05);
  addJointTorque(model, "j2", -0.06);
  model.finalize();
  SimTK::State s = model.makeState();
  setPlanarState(model, s, Eigen::Vector2d(-0.3, 0.6), Eigen::Vector2d(0, 0));
  contact.checkInitialState(s);
  SimulationOptions sim;
  sim.integrator = integratorFromName(integrator);
  sim.t_final_s = t_final;
  sim.sample_dt_s = 0.01;
  sim.accuracy = accuracy;
  sim.events = contact.eventFunctions();
  PushRun run;
  run.result = simulate(model, s, sim, [&](const SimTK::State& st) {
    run.sample_times.push_back(st.getTime());
    run.max_penetration_m = std::max(run.max_penetration_m, contact.report(st)[0].penetration_m);
  });
  run.q_end = planarQ(model, s);
  run.u_end = planarU(model, s);
  return run;
}

TEST(Integrators, SamplesAreDeliveredExactlyAtSampleTimes) {
  for (const char* name : kIntegrators) {
    const PushRun run = runPush(name, 1e4, 0.1, 1e-6);
    ASSERT_EQ(run.result.status, RunStatus::Ok) << name << ": " << run.result.reason;
    ASSERT_EQ(run.sample_times.size(), 11u) << name;
    for (size_t k = 0; k < run.sample_times.size(); ++k)
      EXPECT_NEAR(run.sample_times[k], 0.01 * k, kSampleTimeTol_s) << name;
    EXPECT_GT(run.result.stats.steps, 0) << name;
    EXPECT_GT(run.result.stats.rhs_evaluations, run.result.stats.steps) << name;
  }
}

TEST(Integrators, CvodeLocatesContactOnsetAtTheAnalyticTime) {
  // No gravity: the straight finger spins about j1 at ω (q2 = 0 stays an exact
  // solution: link 2's centripetal load passes through j2). The tip (radius
  // l1 + l2) reaches the wall z = zw at t* = asin(zw / (l1 + l2)) / ω.
  const double omega = 1.3, zw = 0.05, L = 0.1;
  HandModel model(planarFinger(), planarOptions(false));
  ContactModel contact(model, {makeWall("wall", SimTK::Vec3(0, 0, zw), SimTK::UnitVec3(0, 0, -1), material(1e5, 10))},
                       {fingertipPoint("tip")});
  model.finalize();
  SimTK::State s = model.makeState();
  setPlanarState(model, s, Eigen::Vector2d(0, 0), Eigen::Vector2d(omega, 0));
  SimulationOptions sim;
  sim.integrator = IntegratorKind::Cvode;
  sim.t_final_s = 0.5;
  sim.sample_dt_s = 0.05;
  sim.accuracy = 1e-10;
  sim.events = contact.eventFunctions();
  const SimulationResult res = simulate(model, s, sim, [](const SimTK::State&) {});
  ASSERT_EQ(res.status, RunStatus::Ok) << res.reason;
  ASSERT_GE(res.root_times_s.size(), 1u);
  const double t_star = std::asin(zw / L) / omega;
  EXPECT_NEAR(res.root_times_s[0], t_star, kEventTimeTol_s);
  std::printf("first contact: CVODE %.12f s, analytic %.12f s, diff %.2e s\n", res.root_times_s[0], t_star,
              res.root_times_s[0] - t_star);
}

// A slider of mass m (one prismatic joint along x, no gravity) moving at v0
// hits a wall Ke, Be at x = xw. In contact m δ̈ = -Ke δ - Be δ̇, δ(0) = 0,
// δ̇(0) = v0: δ = (v0/ωd) e^{-ζωn t} sin ωd t, and the force F = Ke δ + Be δ̇.
struct SliderImpact {
  double mass_kg = 0.05, v0_m_per_s = 0.5, Ke_N_per_m = 1e7, Be_N_s_per_m = 0;
  double x_wall_m = 0.0101;  // the slider starts at x = 0
  // closed form F(τ), τ = time since contact
  double force_N(double tau_s) const {
    const double wn = std::sqrt(Ke_N_per_m / mass_kg), zeta = Be_N_s_per_m / (2 * std::sqrt(Ke_N_per_m * mass_kg));
    const double wd = wn * std::sqrt(1 - zeta * zeta), a = zeta * wn;
    const double d = v0_m_per_s / wd * std::exp(-a * tau_s) * std::sin(wd * tau_s);
    const double dd = v0_m_per_s / wd * std::exp(-a * tau_s) * (wd * std::cos(wd * tau_s) - a * std::sin(wd * tau_s));
    return Ke_N_per_m * d + Be_N_s_per_m * dd;
  }
  // max of F over the first half period, by golden-section search on the closed form
  double closedFormPeak_N() const {
    const double half_period_s = M_PI * std::sqrt(mass_kg / Ke_N_per_m);
    double lo = 0, hi = half_period_s;
    const double r = (std::sqrt(5.0) - 1) / 2;
    for (int i = 0; i < 200; ++i) {
      const double m1 = hi - r * (hi - lo), m2 = lo + r * (hi - lo);
      (force_N(m1) < force_N(m2) ? lo : hi) = force_N(m1) < force_N(m2) ? m1 : m2;
    }
    return force_N(0.5 * (lo + hi));
  }
  // ∫ min(F, 0) dt over the contact: F < 0 from t0 (F(t0) = 0, found by
  // bisection on the closed form) to the release at π/ωd, where δ = 0 again.
  // By momentum, m δ̈ = -F: the impulse is m [δ̇(t0) - δ̇(π/ωd)].
  double closedFormPullImpulse_Ns() const {
    if (Be_N_s_per_m == 0) return 0;
    const double wn = std::sqrt(Ke_N_per_m / mass_kg), zeta = Be_N_s_per_m / (2 * std::sqrt(Ke_N_per_m * mass_kg));
    const double wd = wn * std::sqrt(1 - zeta * zeta), a = zeta * wn;
    auto rate = [&](double t) {
      return v0_m_per_s / wd * std::exp(-a * t) * (wd * std::cos(wd * t) - a * std::sin(wd * t));
    };
    double lo = 0.5 * M_PI / wd, hi = M_PI / wd;  // F > 0 at the quarter period, < 0 at release
    for (int i = 0; i < 200; ++i) (force_N(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
    return mass_kg * (rate(0.5 * (lo + hi)) - rate(M_PI / wd));
  }
};

// The located peak of a sampled-at-1-ms run, and the largest sampled force.
struct PeakRun {
  double located_peak_N = 0, sampled_peak_N = 0;
  double pull_impulse_Ns = 0;  // ContactModel::pullingImpulse at the end
  long extrema_located = 0;
};

PeakRun runSliderImpact(const SliderImpact& sc, double sample_dt_s) {
  const std::string urdf =
      "<robot name='slider'><link name='base'/>"
      "<link name='slider'><inertial><mass value='" + std::to_string(sc.mass_kg) +
      "'/><inertia ixx='1e-5' iyy='1e-5' izz='1e-5' ixy='0' ixz='0' iyz='0'/></inertial></link>"
      "<joint name='x' type='prismatic'><parent link='base'/><child link='slider'/><axis xyz='1 0 0'/>"
      "<limit lower='-1' upper='1' effort='10' velocity='10'/></joint></robot>";
  ModelOptions mo;
  mo.gravity_W = SimTK::Vec3(0);
  mo.joint_limit_stops = false;
  HandModel model(parseUrdfString(urdf, "slider.urdf"), mo);
  ContactOptions copt;
  copt.law.clamp_nonnegative = false;  // the paper's law
  copt.friction = false;
  ContactModel contact(model, {makeWall("wall", SimTK::Vec3(sc.x_wall_m, 0, 0), SimTK::UnitVec3(-1, 0, 0),
                                        material(sc.Ke_N_per_m, sc.Be_N_s_per_m))},
                       {fingertipPoint("slider")}, copt);
  model.finalize();
  SimTK::State s = model.makeState();
  setActuatedU(model, s, SimTK::Vector(1, sc.v0_m_per_s));
  PeakRun run;
  SimulationOptions sim;
  sim.integrator = IntegratorKind::Cvode;
  sim.t_final_s = 0.05;
  sim.sample_dt_s = sample_dt_s;
  sim.accuracy = 1e-8;
  sim.events = contact.eventFunctionsWithForceMonitor(
      [&](double, int, double fn_N) { run.located_peak_N = std::max(run.located_peak_N, fn_N); });
  const SimulationResult res = simulate(model, s, sim, [&](const SimTK::State& st) {
    run.sampled_peak_N = std::max(run.sampled_peak_N, contact.report(st)[0].normal_force_N);
  });
  EXPECT_EQ(res.status, RunStatus::Ok) << res.reason;
  run.extrema_located = res.stats.monitor_roots;
  run.pull_impulse_Ns = contact.pullingImpulse(s);
  return run;
}

TEST(Integrators, CvodeLocatesTheImpactPeakForceBetweenSamples) {
  // undamped: the closed form v0 sqrt(Ke m) = 353.6 N, twice (golden search and formula)
  SliderImpact undamped;
  EXPECT_NEAR(undamped.closedFormPeak_N(), undamped.v0_m_per_s * std::sqrt(undamped.Ke_N_per_m * undamped.mass_kg),
              1e-9 * undamped.closedFormPeak_N());
  SliderImpact damped = undamped;
  damped.Be_N_s_per_m = 100;  // ζ = 0.07
  // the impact lasts π sqrt(m/Ke) = 0.22 ms: 1 ms samples never see it
  constexpr double kPeakRelTol = 1e-6;  // accuracy 1e-8: located on CVODE's continuous solution
  for (const SliderImpact& sc : {undamped, damped}) {
    const double oracle_N = sc.closedFormPeak_N();
    const PeakRun coarse = runSliderImpact(sc, 1e-3), fine = runSliderImpact(sc, 1e-5);
    EXPECT_NEAR(coarse.located_peak_N, oracle_N, kPeakRelTol * oracle_N) << "Be " << sc.Be_N_s_per_m;
    EXPECT_NEAR(fine.located_peak_N, oracle_N, kPeakRelTol * oracle_N) << "Be " << sc.Be_N_s_per_m;
    EXPECT_LT(coarse.sampled_peak_N, 0.5 * oracle_N);  // what samples alone would report
    EXPECT_GE(coarse.extrema_located, 1);
    std::printf("Be %g: closed form %.9f N, located (1 ms samples) %.9f N, (10 us) %.9f N, sampled max %.3f N\n",
                sc.Be_N_s_per_m, oracle_N, coarse.located_peak_N, fine.located_peak_N, coarse.sampled_peak_N);
  }
}

TEST(Integrators, PullingImpulseOfTheUnclampedLawMatchesMomentumClosedForm) {
  SliderImpact damped;
  damped.Be_N_s_per_m = 100;  // ζ = 0.07: F < 0 for the last ~5% of the contact
  const double oracle_Ns = damped.closedFormPullImpulse_Ns();
  ASSERT_LT(oracle_Ns, 0);
  // the same impulse a second way: trapezoid rule on the closed-form force
  const double wd = std::sqrt(damped.Ke_N_per_m / damped.mass_kg) *
                    std::sqrt(1 - std::pow(damped.Be_N_s_per_m / (2 * std::sqrt(damped.Ke_N_per_m * damped.mass_kg)), 2));
  const int n = 200000;
  double trapezoid_Ns = 0;
  for (int i = 0; i < n; ++i) {
    const double t0 = M_PI / wd * i / n, t1 = M_PI / wd * (i + 1) / n;
    trapezoid_Ns += 0.5 * (std::min(damped.force_N(t0), 0.0) + std::min(damped.force_N(t1), 0.0)) * (t1 - t0);
  }
  constexpr double kQuadratureRelTol = 1e-6;  // trapezoid with a kink at F = 0, h = T/2e5
  EXPECT_NEAR(trapezoid_Ns, oracle_Ns, kQuadratureRelTol * std::abs(oracle_Ns));
  constexpr double kImpulseRelTol = 1e-5;  // accuracy 1e-8 on q, u, z
  const PeakRun run = runSliderImpact(damped, 1e-3);
  EXPECT_NEAR(run.pull_impulse_Ns, oracle_Ns, kImpulseRelTol * std::abs(oracle_Ns));
  // undamped, Ke δ >= 0 throughout: no pull, up to the integration error
  // (accuracy 1e-8 times the contact's whole impulse 2 m v0)
  SliderImpact undamped;
  const double no_pull_tol_Ns = 1e-8 * 2 * undamped.mass_kg * undamped.v0_m_per_s;
  EXPECT_NEAR(runSliderImpact(undamped, 1e-3).pull_impulse_Ns, 0.0, no_pull_tol_Ns);
  std::printf("pulling impulse: closed form %.9e N s, trapezoid %.9e, CVODE z %.9e\n", oracle_Ns, trapezoid_Ns,
              run.pull_impulse_Ns);
}

TEST(Integrators, CvodeCpodesAndRkMersonAgreeOnAContactRun) {
  const PushRun ref = runPush("rk-merson", 1e5, 0.3, 1e-8);
  ASSERT_EQ(ref.result.status, RunStatus::Ok) << ref.result.reason;
  ASSERT_GT(ref.max_penetration_m, 0) << "the finger never reached the wall";
  for (const char* name : {"cpodes", "cvode"}) {
    const PushRun run = runPush(name, 1e5, 0.3, 1e-8);
    ASSERT_EQ(run.result.status, RunStatus::Ok) << name << ": " << run.result.reason;
    EXPECT_LT((run.q_end - ref.q_end).lpNorm<Eigen::Infinity>(), kAgreementTol) << name;
    EXPECT_LT((run.u_end - ref.u_end).lpNorm<Eigen::Infinity>(), kAgreementTol) << name;
    std::printf("%s vs rk-merson: |dq| = %.2e rad, |du| = %.2e rad/s\n", name,
                (run.q_end - ref.q_end).lpNorm<Eigen::Infinity>(), (run.u_end - ref.u_end).lpNorm<Eigen::Infinity>());
  }
}

TEST(Integrators, EachIntegratorPassesStiffnessFrom1e3To1e8) {
  for (const char* name : kIntegrators) {
    for (double Ke : {1e3, 1e4, 1e5, 1e6, 1e7, 1e8}) {
      const PushRun run = runPush(name, Ke, 0.08, 1e-5);
      EXPECT_EQ(run.result.status, RunStatus::Ok) << name << " Ke = " << Ke << ": " << run.result.reason;
      EXPECT_GT(run.max_penetration_m, 0) << name << " Ke = " << Ke;
      EXPECT_TRUE(std::isfinite(run.q_end.norm())) << name << " Ke = " << Ke;
    }
  }
}

TEST(Integrators, CvodeKeepsBarrettMimicCouplings) {
  HandModel model(testing::barrettHand(), ModelOptions{});
  ASSERT_GT(model.numCouplings(), 0);
  for (const char* j : {"f1_j2", "f2_j2", "f3_j2"}) addJointTorque(model, j, 0.05);
  addJointTorque(model, "f1_spread", 0.02);
  model.finalize();
  SimTK::State s = model.makeState();
  SimulationOptions sim;
  sim.integrator = IntegratorKind::Cvode;
  sim.t_final_s = 0.5;
  sim.sample_dt_s = 0.01;
  sim.accuracy = 1e-6;
  double max_err = 0, max_motion = 0;
  const SimulationResult res = simulate(model, s, sim, [&](const SimTK::State& st) {
    for (const JointInfo& ji : model.joints()) {
      if (!ji.coupled) continue;
      const double q_l = st.getQ()[model.joints()[ji.leader].q_index];
      // q_f = m q_l + o
      max_err = std::max(max_err, std::abs(st.getQ()[ji.q_index] - (ji.multiplier * q_l + ji.offset)));
      max_motion = std::max(max_motion, std::abs(q_l));
    }
  });
  ASSERT_EQ(res.status, RunStatus::Ok) << res.reason;
  EXPECT_GT(max_motion, 0.1) << "the fingers should have closed";
  EXPECT_LT(max_err, kCouplingTol_rad);
  EXPECT_GT(res.stats.projections, 0);
  std::printf("Barrett under cvode: max coupling error %.2e rad, proximal travel %.3f rad\n", max_err, max_motion);
}

// A force that turns NaN at t >= t_bad: every integrator must stop with Failed.
class NanAfter : public SimTK::Force::Custom::Implementation {
 public:
  explicit NanAfter(double t_bad) : t_bad_(t_bad) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobilityForces) const override {
    if (s.getTime() >= t_bad_) mobilityForces[0] += std::numeric_limits<double>::quiet_NaN();
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  double t_bad_;
};

TEST(Integrators, NonFiniteForcesEndTheRunAsFailed) {
  const double t_bad = 0.1;
  for (const char* name : kIntegrators) {
    HandModel model(planarFinger(), planarOptions(true));
    SimTK::Force::Custom(model.forces(), new NanAfter(t_bad));
    model.finalize();
    SimTK::State s = model.makeState();
    SimulationOptions sim;
    sim.integrator = integratorFromName(name);
    sim.t_final_s = 0.3;
    sim.sample_dt_s = 0.01;
    double last_sample = -1;
    const SimulationResult res = simulate(model, s, sim, [&](const SimTK::State& st) { last_sample = st.getTime(); });
    EXPECT_EQ(res.status, RunStatus::Failed) << name;
    EXPECT_FALSE(res.reason.empty()) << name;
    EXPECT_LE(res.t_end_s, t_bad + 1e-6) << name << ": " << res.reason;
    EXPECT_NEAR(last_sample, 0.1, 0.01 + 1e-9) << name;  // samples before the failure were delivered
    std::printf("%s: failed at t = %.6f s: %s\n", name, res.t_end_s, res.reason.c_str());
  }
}

// A constraint that stops being satisfiable mid-run. Planar finger (l1 = l2 =
// 50 mm), no gravity; j1 driven at constant speed w (Constraint::ConstantSpeed)
// and a rod of length L = 20 mm from the tip to the ground point P = (100, 0) mm.
// The tip lies on the circle of radius l2 about the j2 axis at
// l1 (cos q1, sin q1), so the rod can be met only while
// d = |P - p_j2| <= l2 + L, d² = |P|² + l1² - 2 |P| l1 cos q1: up to
// q1* = acos((|P|² + l1² - (l2 + L)²) / (2 |P| l1)) = 40.54°, t* = q1* / w.
// Start: q1 = 0 and q2 from (2 - 2 cos q2) l2² = L², on the rod.
TEST(Integrators, UnsatisfiableConstraintEndsTheRunAsFailedAtTheAnalyticTime) {
  const double w = 1.0, l = 0.05, L = 0.02, P = 0.1;
  const double t_star = std::acos((P * P + l * l - (l + L) * (l + L)) / (2 * P * l)) / w;
  // the failure time: the integrators stop within their last few (shrinking) steps before t*
  const double kConstraintLimitTimeTol_s = 1e-3;
  for (const char* name : kIntegrators) {
    HandModel model(planarFinger(), planarOptions(false));
    SimTK::MobilizedBody& b1 = model.matter().updMobilizedBody(model.link("link1").mobod);
    SimTK::MobilizedBody& b2 = model.matter().updMobilizedBody(model.link("link2").mobod);
    SimTK::Constraint::ConstantSpeed(b1, w);
    const SimTK::Vec3 p_tip_B2 = model.link("link2").X_BL * SimTK::Vec3(l, 0, 0);
    SimTK::Constraint::Rod(model.matter().updGround(), SimTK::Vec3(P, 0, 0), b2, p_tip_B2, L);
    model.finalize();
    SimTK::State s = model.makeState();
    s.updQ()[model.joints()[model.jointIndex("j2")].q_index] = std::acos(1 - L * L / (2 * l * l));
    s.updU()[model.joints()[model.jointIndex("j1")].q_index] = w;
    SimulationOptions sim;
    sim.integrator = integratorFromName(name);
    sim.t_final_s = 1.0;
    sim.sample_dt_s = 0.01;
    sim.accuracy = 1e-6;
    double last_sample = -1, worst_rod_error_m = 0;
    const SimulationResult res = simulate(model, s, sim, [&](const SimTK::State& st) {
      last_sample = st.getTime();
      const SimTK::Vec3 p_tip_W = b2.findStationLocationInGround(st, p_tip_B2);
      worst_rod_error_m = std::max(worst_rod_error_m, std::abs((p_tip_W - SimTK::Vec3(P, 0, 0)).norm() - L));
    });
    std::printf("%s: t* = %.6f s, failed at t = %.6f s: %s\n", name, t_star, res.t_end_s, res.reason.c_str());
    EXPECT_EQ(res.status, RunStatus::Failed) << name;
    EXPECT_FALSE(res.reason.empty()) << name;
    // it fails at the geometric limit (regression: rk-merson used to creep toward
    // t* in steps of min_step_s for 2e7 steps; the stall check now ends it)
    EXPECT_NEAR(res.t_end_s, t_star, kConstraintLimitTimeTol_s) << name;
    EXPECT_GT(last_sample, t_star - sim.sample_dt_s) << name;  // samples up to it were delivered
    EXPECT_LT(worst_rod_error_m, 1e-6) << name;  // every delivered sample satisfied the rod
  }
}

TEST(Integrators, BadOptionsAreErrors) {
  HandModel model(planarFinger(), planarOptions(true));
  model.finalize();
  SimTK::State s = model.makeState();
  SimulationOptions sim;
  try {
    integratorFromName("euler");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("euler"), std::string::npos);
  }
  sim.integrator = IntegratorKind::Cvode;
  sim.sample_dt_s = 0;
  try {
    simulate(model, s, sim, [](const SimTK::State&) {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sample_dt_s"), std::string::npos);
  }
}

}  // namespace
}  // namespace handsim
