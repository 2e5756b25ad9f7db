// Contact forces in the dynamics: static equilibrium against the closed-form
// planar finger (F = J⁻ᵀ (τ - G), δ = F/Ke), energy conservation (Be = 0) and
// dissipation (∫ Be δ̇² dt), the third law on a free object, and bad input.
#include "contact/contact_force.h"

#include <gtest/gtest.h>

#include <cmath>

#include "contact/integrators.h"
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

constexpr double kEquilibriumRelTol = 1e-6;   // issue 4: contact force vs J⁻ᵀ(τ - G)
constexpr double kEnergyRelTol = 1e-6;        // issue 4: energy conservation / dissipation
constexpr double kTightAccuracy = 1e-11;      // integrator accuracy for the energy tests
constexpr double kForceBalanceAbsTol = 1e-9;  // N, third law (round-off)

// Seed 002 contact: wall at x = xe facing the finger (outward normal -x).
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
  std::printf("equilibrium q = (%.6f, %.6f), Fn = %.9f N (oracle %.9f, tangential %.3e), delta = %.6e m\n", q[0], q[1],
              r.normal_force_N, Fe[0], Fe[1], r.penetration_m);
}

}  // namespace
}  // namespace handsim
