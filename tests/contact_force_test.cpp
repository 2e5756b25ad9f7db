// Contact forces in the dynamics: static equilibrium against the closed-form
// planar finger (F = J⁻ᵀ (τ - G), δ = F/Ke), energy conservation (Be = 0) and
// dissipation (∫ Be δ̇² dt), the third law on a free object, and bad input.
#include "contact/contact_force.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/integrators.h"
#include "contact_test_util.h"

namespace handsim {
namespace {

using testing::addJointDamper;
using testing::addJointTorque;
using testing::material;
using testing::planarFinger;
using testing::planarFingerInertia;
using testing::planarOptions;
using testing::planarQ;
using testing::planarU;
using testing::planeToWorld;
using testing::setPlanarState;

constexpr double kEquilibriumRelTol = 1e-6;   // acceptance bound: contact force vs J⁻ᵀ(τ - G)
constexpr double kEnergyRelTol = 1e-6;        // acceptance bound: energy conservation / dissipation
constexpr double kTightAccuracy = 1e-11;      // integrator accuracy for the energy tests
constexpr double kForceBalanceAbsTol = 1e-9;  // N, third law (round-off)

// [Barrett2013] contact: wall at x = xe facing the finger (outward normal -x).
ContactObjectSpec wallAtX(double xe, const ContactMaterial& m) {
  return makeWall("wall", SimTK::Vec3(xe, 0, 0), SimTK::UnitVec3(-1, 0, 0), m);
}

TEST(ContactForce, StaticEquilibriumMatchesClosedForm) {
  const double Ke = 1e4, Be = 20;
  const PlanarFingerInertia inertia = planarFingerInertia(9.80665);
  const PlanarFingerGeometry geom;
  // Target configuration q*, tip pressed δ* = Fn/Ke into the wall; τ = G + Jᵀ Fe.
  const Eigen::Vector2d q_star(-0.3, 0.6);
  const double Fn_star = 2.0;
  const Eigen::Vector2d p_star = planarFk(geom, q_star);
  const double xe = p_star[0] - Fn_star / Ke;
  const Eigen::Vector2d tau = planarGravity(inertia, q_star) +
                              planarJacobian(geom, q_star).transpose() * Eigen::Vector2d(Fn_star, 0);

  HandModel model(planarFinger(), planarOptions(true));
  ContactOptions copt;
  copt.friction = false;
  ContactModel contact(model, {wallAtX(xe, material(Ke, Be))}, {fingertipPoint("tip")}, copt);
  addJointTorque(model, "j1", tau[0]);
  addJointTorque(model, "j2", tau[1]);
  model.finalize();
  SimTK::State s = model.makeState();

  // Static problem solved on the Simbody model: u = 0, find q with u̇(q) = 0
  // (Newton, central-difference Jacobian), starting off q*.
  auto udot = [&](const Eigen::Vector2d& q) {
    setPlanarState(model, s, q, Eigen::Vector2d::Zero());
    const SimTK::Vector& ud = s.getUDot();
    return Eigen::Vector2d(ud[0], ud[1]);
  };
  Eigen::Vector2d q = q_star + Eigen::Vector2d(2e-4, -3e-4);
  for (int it = 0; it < 30 && udot(q).norm() > 1e-11; ++it) {
    Eigen::Matrix2d Jr;
    const double h = 1e-7;
    for (int j = 0; j < 2; ++j) {
      Eigen::Vector2d dq = Eigen::Vector2d::Zero();
      dq[j] = h;
      Jr.col(j) = (udot(q + dq) - udot(q - dq)) / (2 * h);
    }
    q -= Jr.lu().solve(udot(q));
  }
  ASSERT_LT(udot(q).norm(), 1e-9) << "static problem did not converge";
  EXPECT_NEAR((q - q_star).norm(), 0, 1e-9);

  // Oracle at the equilibrium: Fe = J⁻ᵀ (τ - G), penetration Fe_x / Ke.
  setPlanarState(model, s, q, Eigen::Vector2d::Zero());
  const Eigen::Vector2d Fe = planarJacobian(geom, q).transpose().lu().solve(tau - planarGravity(inertia, q));
  const ContactReport r = contact.report(s).at(0);
  ASSERT_TRUE(r.active);
  // Fe is the force on the wall: -F_hand; along the normal (x), no tangential part.
  EXPECT_NEAR(r.normal_force_N, Fe[0], kEquilibriumRelTol * Fe[0]);
  EXPECT_NEAR(-r.F_Hand_W[0], Fe[0], kEquilibriumRelTol * Fe[0]);
  EXPECT_NEAR(-r.F_Hand_W[2], Fe[1], kEquilibriumRelTol * Fe[0]);
  EXPECT_NEAR(r.penetration_m, Fe[0] / Ke, kEquilibriumRelTol * Fe[0] / Ke);
  // the contact's joint torques two ways: static balance f = G - τ (u̇ = 0), and
  // the closed-form Jᵀ F_hand with the contact's own force
  const SimTK::Vector f = contact.handGeneralizedForces(s);
  const Eigen::Vector2d f_balance = planarGravity(inertia, q) - tau;
  const Eigen::Vector2d f_jacobian = planarJacobian(geom, q).transpose() * Eigen::Vector2d(r.F_Hand_W[0], r.F_Hand_W[2]);
  const double torque_scale_Nm = tau.norm();
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(f[j], f_balance[j], kEquilibriumRelTol * torque_scale_Nm) << j;
    EXPECT_NEAR(f[j], f_jacobian[j], 1e-12 * torque_scale_Nm) << j;
  }
  std::printf("equilibrium q = (%.6f, %.6f), Fn = %.9f N (oracle %.9f, tangential %.3e), delta = %.6e m\n", q[0], q[1],
              r.normal_force_N, Fe[0], Fe[1], r.penetration_m);
}

// No gravity, no control: the finger swings about j1 at 2 rad/s and hits a
// wall at z = 3 cm (outward normal -z); the tip is the contact point.
struct SwingRun {
  double ke0 = 0, ke_end = 0, e_end = 0, dissipated_end = 0;
  double max_rel_energy_error = 0;  // max |E(t) + W_diss(t) - E0| / E0 over samples
  double max_penetration_m = 0;
  bool active_at_end = true;
  SimulationResult result;
};

SwingRun runSwing(double Be, bool clamp) {
  HandModel model(planarFinger(), planarOptions(false));
  ContactOptions copt;
  copt.friction = false;
  copt.law.clamp_nonnegative = clamp;
  ContactModel contact(model,
                       {makeWall("wall", SimTK::Vec3(0, 0, 0.03), SimTK::UnitVec3(0, 0, -1), material(1e4, Be))},
                       {fingertipPoint("tip")}, copt);
  model.finalize();
  SimTK::State s = model.makeState();
  setPlanarState(model, s, Eigen::Vector2d(0, 0), Eigen::Vector2d(2, 0));
  contact.checkInitialState(s);
  SwingRun run;
  run.ke0 = model.system().calcKineticEnergy(s);
  const double e0 = model.system().calcEnergy(s);
  SimulationOptions sim;
  sim.integrator = IntegratorKind::Cvode;
  sim.t_final_s = 0.4;
  sim.sample_dt_s = 1e-3;
  sim.accuracy = kTightAccuracy;
  sim.events = contact.eventFunctions();
  run.result = simulate(model, s, sim, [&](const SimTK::State& st) {
    // E(t) + W_diss(t) = E0
    const double err = std::abs(model.system().calcEnergy(st) + contact.dissipatedEnergy(st) - e0) / e0;
    run.max_rel_energy_error = std::max(run.max_rel_energy_error, err);
    run.max_penetration_m = std::max(run.max_penetration_m, contact.report(st)[0].penetration_m);
  });
  run.ke_end = model.system().calcKineticEnergy(s);
  run.e_end = model.system().calcEnergy(s);
  run.dissipated_end = contact.dissipatedEnergy(s);
  run.active_at_end = contact.report(s)[0].active;
  return run;
}

TEST(ContactForce, ElasticReboundConservesKineticEnergy) {
  const SwingRun run = runSwing(0, true);
  ASSERT_EQ(run.result.status, RunStatus::Ok) << run.result.reason;
  ASSERT_GT(run.max_penetration_m, 0) << "the finger never reached the wall";
  ASSERT_FALSE(run.active_at_end) << "the finger did not rebound";
  EXPECT_GE(run.result.stats.root_events, 2);  // onset and release
  EXPECT_NEAR(run.ke_end, run.ke0, kEnergyRelTol * run.ke0);
  EXPECT_LT(run.max_rel_energy_error, kEnergyRelTol);
  EXPECT_NEAR(run.dissipated_end, 0, kEnergyRelTol * run.ke0);
  std::printf("Be = 0: KE0 = %.12e J, KE_end = %.12e J, rel %.2e, max |dE|/E0 = %.2e, max delta = %.3e m\n",
              run.ke0, run.ke_end, (run.ke_end - run.ke0) / run.ke0, run.max_rel_energy_error, run.max_penetration_m);
}

TEST(ContactForce, DissipatedEnergyEqualsIntegralOfDampingPower) {
  // unclamped paper law: P_diss = Be δ̇² exactly
  const SwingRun run = runSwing(5, false);
  ASSERT_EQ(run.result.status, RunStatus::Ok) << run.result.reason;
  ASSERT_FALSE(run.active_at_end);
  const double lost = run.ke0 - run.ke_end;
  EXPECT_GT(lost, 0.01 * run.ke0) << "damping should remove a visible part of the energy";
  EXPECT_NEAR(lost, run.dissipated_end, kEnergyRelTol * lost);
  EXPECT_LT(run.max_rel_energy_error, kEnergyRelTol);
  std::printf("Be = 5: KE lost = %.12e J, integral Be ddelta^2 = %.12e J, rel %.2e\n", lost, run.dissipated_end,
              (lost - run.dissipated_end) / lost);
}

TEST(ContactForce, ClampedLawEnergyBalanceIncludesClampLoss) {
  // clamped law: P_diss = (Fn - Ke δ) δ̇, also while the clamp holds Fn at 0
  const SwingRun run = runSwing(5, true);
  ASSERT_EQ(run.result.status, RunStatus::Ok) << run.result.reason;
  ASSERT_FALSE(run.active_at_end);
  const double lost = run.ke0 - run.ke_end;
  EXPECT_NEAR(lost, run.dissipated_end, kEnergyRelTol * lost);
}

TEST(ContactForce, FreeObjectReceivesTheReaction) {
  HandModel model(planarFinger(), planarOptions(false));
  ContactObjectSpec ball;
  ball.name = "ball";
  ball.shape = ObjectShape::Sphere;
  ball.radius_m = 0.02;
  ball.free = true;
  ball.mass_kg = 0.05;
  // tip at (0.1, 0, 0) sits 1 mm inside the ball, off its centre line
  ball.X_WO = SimTK::Transform(SimTK::Vec3(0.1 + 0.019 * std::cos(0.3), 0, 0.019 * std::sin(0.3)));
  ball.material = material(1e4, 3, 0.5);
  ContactModel contact(model, {ball}, {fingertipPoint("tip")});
  model.finalize();
  SimTK::State s = model.makeState();
  setPlanarState(model, s, Eigen::Vector2d(0, 0), Eigen::Vector2d(0.5, -0.3));
  const ContactReport r = contact.report(s).at(0);
  ASSERT_TRUE(r.active);
  EXPECT_NEAR(r.penetration_m, 1e-3, 1e-12);
  EXPECT_GT(r.tangential_force_W.norm(), 0);
  // the ball's applied force is -F_hand at the contact point (third law)
  const SimTK::Vector_<SimTK::SpatialVec>& F = model.system().getRigidBodyForces(s, SimTK::Stage::Dynamics);
  const SimTK::MobilizedBody& ballBody = model.matter().getMobilizedBody(contact.objects()[0].mobod);
  const SimTK::SpatialVec F_ball = F[ballBody.getMobilizedBodyIndex()];
  const SimTK::Vec3 p_WBall = ballBody.getBodyOriginLocation(s);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(F_ball[1][i], -r.F_Hand_W[i], kForceBalanceAbsTol);
    EXPECT_NEAR(F_ball[0][i], SimTK::cross(r.p_WContact - p_WBall, -r.F_Hand_W)[i], kForceBalanceAbsTol);
  }
  // the hand body carrying the tip gets +F_hand
  const SimTK::SpatialVec F_tip = F[model.link("tip").mobod];
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(F_tip[1][i], r.F_Hand_W[i], kForceBalanceAbsTol);
}

TEST(ContactForce, WallStartingInsideTheHandIsAnError) {
  HandModel model(planarFinger(), planarOptions(true));
  ContactModel contact(model, {wallAtX(0.08, material(1e5, 1))}, {fingertipPoint("tip"), {"knuckle", "link2", {0, 0, 0}, 0.006}});
  model.finalize();
  SimTK::State s = model.makeState();  // tip at x = 0.1: 2 cm inside
  try {
    contact.checkInitialState(s);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'wall'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'tip'"), std::string::npos) << e.what();
  }
}

TEST(ContactForce, BadPointsAreErrors) {
  auto expectError = [](const std::vector<ContactPointSpec>& points, const std::string& needle) {
    HandModel model(planarFinger(), planarOptions(true));
    try {
      ContactModel contact(model, {wallAtX(0.2, material(1e5, 1))}, points);
      FAIL() << "expected an error mentioning " << needle;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectError({{"p", "no_such_link", {0, 0, 0}, 0}}, "no_such_link");
  expectError({{"p", "tip", {0, 0, 0}, -1}}, "radius_m");
  expectError({{"p", "tip", {0, 0, 0}, 0}, {"p", "link2", {0, 0, 0}, 0}}, "duplicate");
  // an object error is reported before anything is added
  HandModel model(planarFinger(), planarOptions(true));
  ContactObjectSpec bad = wallAtX(0.2, material(-1, 0));
  EXPECT_THROW(ContactModel(model, {bad}, {fingertipPoint("tip")}), std::invalid_argument);
}

}  // namespace
}  // namespace handsim
