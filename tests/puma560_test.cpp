// Puma 560 kinematics (model/puma560.h): FK at q = 0 against the published
// flange position of [Puma1986]'s model (Corke: (0.4521, -0.1500, 0.4318) m),
// FK against the DH product written out for the position at random q (a second
// derivation: the closed-form wrist-centre position), the geometric Jacobian
// against finite differences, and the IK round trip over random poses.
#include "model/puma560.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace handsim {
namespace {

constexpr double kTol = 1e-12;

TEST(Puma560, ZeroPoseFlangeIsThePublishedOne) {
  const SimTK::Transform X = puma560Fk({0, 0, 0, 0, 0, 0});
  EXPECT_NEAR(X.p()[0], 0.4521, kTol);
  EXPECT_NEAR(X.p()[1], -0.15005, kTol);
  EXPECT_NEAR(X.p()[2], 0.4318, kTol);
  // at q = 0 the flange axes are the base's
  EXPECT_NEAR((X.R().asMat33() - SimTK::Mat33(1)).norm(), 0, kTol);
}

TEST(Puma560, WristCentreMatchesItsClosedForm) {
  // the wrist centre (frames 4-6 share an origin; here the flange, a5 = a6 = d5 = d6 = 0),
  // written out from the DH product: in frame 1, (r, a2 s2 + a3 s23 + d4 c23, d3) with
  // r = a2 c2 + a3 c23 - d4 s23; Rx(π/2) then Rz(θ1) give
  // p = (c1 r + s1 d3, s1 r - c1 d3, a2 s2 + a3 s23 + d4 c23)
  const double a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (int k = 0; k < 200; ++k) {
    const Joints6 q{u(rng), u(rng), u(rng), u(rng), u(rng), u(rng)};
    const double c1 = std::cos(q[0]), s1 = std::sin(q[0]), c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    const double c23 = std::cos(q[1] + q[2]), s23 = std::sin(q[1] + q[2]);
    const double r = a2 * c2 + a3 * c23 - d4 * s23;
    const SimTK::Vec3 p(c1 * r + s1 * d3, s1 * r - c1 * d3, a2 * s2 + a3 * s23 + d4 * c23);
    EXPECT_NEAR((puma560Fk(q).p() - p).norm(), 0, kTol) << k;
  }
}

TEST(Puma560, JacobianMatchesFiniteDifferences) {
  const Joints6 q{0.3, -0.7, 0.4, 1.1, -0.6, 0.9};
  const SimTK::Mat66 J = puma560Jacobian(q);
  constexpr double h = 1e-6, kFdTol = 1e-8;  // central differences: O(h²)
  for (int i = 0; i < 6; ++i) {
    Joints6 qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    const SimTK::Transform Xp = puma560Fk(qp), Xm = puma560Fk(qm);
    const SimTK::Vec3 v = (Xp.p() - Xm.p()) / (2 * h);
    const SimTK::Vec4 aa = (Xp.R() * ~Xm.R()).convertRotationToAngleAxis();
    const SimTK::Vec3 w = aa[0] / (2 * h) * SimTK::Vec3(aa[1], aa[2], aa[3]);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(J(k, i), w[k], kFdTol) << "omega " << k << " joint " << i;
      EXPECT_NEAR(J(k + 3, i), v[k], kFdTol) << "v " << k << " joint " << i;
    }
  }
}

TEST(Puma560, InverseKinematicsRoundTrips) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.2, 1.2), du(-0.3, 0.3);
  int solved = 0;
  for (int k = 0; k < 100; ++k) {
    const Joints6 q{u(rng), u(rng), u(rng), u(rng), u(rng) + 1.5, u(rng)};  // θ5 away from the wrist singularity
    Joints6 q0 = q, sol{};
    for (double& v : q0) v += du(rng);
    const SimTK::Transform X = puma560Fk(q);
    if (!puma560Ik(X, q0, sol)) continue;
    ++solved;
    const SimTK::Transform Xs = puma560Fk(sol);
    EXPECT_LT((Xs.p() - X.p()).norm(), 1e-11) << k;
    EXPECT_LT((Xs.R().asMat33() - X.R().asMat33()).norm(), 1e-11) << k;
  }
  EXPECT_GE(solved, 95);  // from 0.3 rad away the damped Newton converges
  // an unreachable target (3 m away) is reported, not claimed
  Joints6 sol{};
  EXPECT_FALSE(puma560Ik(SimTK::Transform(SimTK::Vec3(3, 0, 0)), Joints6{}, sol));
}

}  // namespace
}  // namespace handsim
