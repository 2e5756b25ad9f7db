// Tendon-driven finger statics ([JamiaHand]): closed-form contact forces vs the moment balances
// and vs virtual work (τ = Σ J_ciᵀ n_i f_i from the planar geometry); the JAMIA hand URDF.
#include "model/tendon_statics.h"

#include <gtest/gtest.h>

#include "model/urdf_loader.h"
#include "tests/test_util.h"
#include "model/units.h"

using namespace handsim;

namespace {

constexpr double kBalanceRelTol = 1e-12;   // moment balances, relative to the largest term
constexpr double kVirtualWorkTol = 1e-9;   // closed form vs Jacobian-transpose solve, relative to |f|∞

// Independent statics: planar chain with base direction phi0; phalanx i at absolute angle
// φi = phi0 + θ1 + ... + θi, contact ci = oi + ri ei; the finger pushes the object along the
// palmar normal ni = (-sin φi, cos φi). Static equilibrium: τ = Σ J_ciᵀ ni fi, with
// J_ci(:, j) = ẑ × (ci - oj) for j <= i. Solve G f = τ, G(:, i) = J_ciᵀ ni (Eigen LU).
Eigen::VectorXd forcesByVirtualWork(const TendonFinger& f, const Eigen::VectorXd& theta, const Eigen::VectorXd& r,
                                    double T, double phi0) {
  const int n = f.phalanges();
  std::vector<Eigen::Vector2d> o(n), e(n), nrm(n);
  double phi = phi0;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    phi += theta[i];
    o[i] = p;
    e[i] = {std::cos(phi), std::sin(phi)};
    nrm[i] = {-std::sin(phi), std::cos(phi)};
    p += f.length_m[i] * e[i];
  }
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d c = o[i] + r[i] * e[i];
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(2, n);
    for (int j = 0; j <= i; ++j) {
      const Eigen::Vector2d d = c - o[j];
      J(0, j) = -d.y();  // ẑ × d
      J(1, j) = d.x();
    }
    G.col(i) = J.transpose() * nrm[i];
  }
  // actuation: tendon T bj minus springs Kj θj
  Eigen::VectorXd tau(n);
  for (int j = 0; j < n; ++j) tau[j] = T * f.tendon_moment_arm_m[j] - f.spring_stiffness_Nm_per_rad[j] * theta[j];
  return G.fullPivLu().solve(tau);
}

struct Case {
  TendonFinger finger;
  Eigen::VectorXd theta, r;
  double T;
};

Case randomCase(test::Rng& rng, int n) {
  Case c;
  Eigen::VectorXd l(n), k(n), b(n);
  c.theta.resize(n);
  c.r.resize(n);
  for (int i = 0; i < n; ++i) {
    l[i] = rng.uniform(0.02, 0.05);
    k[i] = rng.uniform(0.01, 0.2);
    b[i] = rng.uniform(0.004, 0.012);
    c.theta[i] = rng.uniform(0, 80 * kDeg);
    c.r[i] = rng.uniform(0.2, 0.9) * l[i];
  }
  // half the cases use the paper's uniform arm (tendon couple at the distal phalanx)
  c.finger = rng.uniform(0, 1) < 0.5 ? TendonFinger{l, k, b} : TendonFinger::seedUniformArm(l, k, b[0]);
  c.T = rng.uniform(1, 50);
  return c;
}

}  // namespace

TEST(TendonStatics, ClosedFormSatisfiesEachMomentBalance) {
  test::Rng rng(3);
  double worst = 0;
  for (int n : {3, 2}) {
    for (int s = 0; s < 500; ++s) {
      const Case c = randomCase(rng, n);
      const Eigen::VectorXd f = contactForcesClosedForm(c.finger, c.theta, c.r, c.T);
      const Eigen::MatrixXd A = contactMomentArms(c.finger, c.theta, c.r);
      const Eigen::VectorXd res = momentBalanceResiduals(c.finger, c.theta, c.r, c.T, f);
      for (int j = 0; j < n; ++j) {
        const double scale = std::max({std::abs(c.T * c.finger.tendon_moment_arm_m[j]),
                                       std::abs(c.finger.spring_stiffness_Nm_per_rad[j] * c.theta[j]),
                                       (A.row(j).cwiseAbs().transpose().cwiseProduct(f.cwiseAbs())).sum()});
        EXPECT_LE(std::abs(res[j]), kBalanceRelTol * scale) << "n = " << n << " joint " << j;
        worst = std::max(worst, std::abs(res[j]) / scale);
      }
    }
  }
  std::printf("worst relative moment-balance residual %.3g\n", worst);
}

TEST(TendonStatics, SeedEquation3AboutO) {
  // [JamiaHand] eq. 3 written out: f1 r1 + f2 (l1 cos θ2 + r2) + f3 (l1 cos(θ2+θ3) + l2 cos θ3 + r3) + Ts1 = Ta
  const TendonFinger fin = jamiaFinger();
  const Eigen::Vector3d th(20 * kDeg, 35 * kDeg, 30 * kDeg), r(0.02, 0.015, 0.012);
  const double T = 20;
  const Eigen::VectorXd f = contactForcesClosedForm(fin, th, r, T);
  const double l1 = fin.length_m[0], l2 = fin.length_m[1];
  const double lhs = f[0] * r[0] + f[1] * (l1 * std::cos(th[1]) + r[1]) +
                     f[2] * (l1 * std::cos(th[1] + th[2]) + l2 * std::cos(th[2]) + r[2]) +
                     fin.spring_stiffness_Nm_per_rad[0] * th[0];
  const double Ta = T * 0.008;  // Ta = T b (eq. 2)
  EXPECT_NEAR(lhs, Ta, kBalanceRelTol * Ta);
  // siblings about A and B
  EXPECT_NEAR(f[1] * r[1] + f[2] * (l2 * std::cos(th[2]) + r[2]) + fin.spring_stiffness_Nm_per_rad[1] * th[1], Ta,
              kBalanceRelTol * Ta);
  EXPECT_NEAR(f[2] * r[2] + fin.spring_stiffness_Nm_per_rad[2] * th[2], Ta, kBalanceRelTol * Ta);
  // the distal contact presses; with the paper's uniform arm f2 comes out negative here
  // (f2 > 0 needs T b2 - K2 θ2 > f3 (l2 cos θ3 + r3): the middle phalanx would lose contact)
  EXPECT_GT(f[2], 0);
}

TEST(TendonStatics, ClosedFormMatchesVirtualWork) {
  test::Rng rng(5);
  double worst = 0;
  for (int n : {3, 2}) {
    for (int s = 0; s < 500; ++s) {
      const Case c = randomCase(rng, n);
      const double phi0 = rng.uniform(-M_PI, M_PI);  // the base orientation must not matter
      const Eigen::VectorXd f = contactForcesClosedForm(c.finger, c.theta, c.r, c.T);
      const Eigen::VectorXd fv = forcesByVirtualWork(c.finger, c.theta, c.r, c.T, phi0);
      EXPECT_LE((f - fv).cwiseAbs().maxCoeff(), kVirtualWorkTol * std::max(1.0, f.cwiseAbs().maxCoeff()))
          << "n = " << n << " f = " << f.transpose() << " vw = " << fv.transpose();
      worst = std::max(worst, (f - fv).cwiseAbs().maxCoeff() / std::max(1.0, f.cwiseAbs().maxCoeff()));
    }
  }
  std::printf("worst closed-form vs virtual-work difference %.3g (relative to |f|inf)\n", worst);
}

TEST(TendonStatics, JointTorquesAreMinusTheGradientOfThePotential) {
  // U(θ) = ½ Σ Kj θj² − T Σ bj θj (springs plus tendon work); τ = −∂U/∂θ by central differences
  const TendonFinger fin = jamiaFinger();
  const Eigen::Vector3d th(0.3, 0.5, 0.2);
  const double T = 12, h = 1e-6;
  const auto U = [&](const Eigen::VectorXd& q) {
    return 0.5 * (fin.spring_stiffness_Nm_per_rad.array() * q.array().square()).sum() -
           T * fin.tendon_moment_arm_m.dot(q);
  };
  const Eigen::VectorXd tau = tendonJointTorques(fin, th, T);
  for (int j = 0; j < 3; ++j) {
    Eigen::VectorXd qp = th, qm = th;
    qp[j] += h;
    qm[j] -= h;
    EXPECT_NEAR(tau[j], -(U(qp) - U(qm)) / (2 * h), 1e-8);
  }
}

TEST(TendonStatics, BadInputNamesTheArgument) {
  const TendonFinger fin = jamiaFinger();
  const Eigen::Vector3d th(0.1, 0.1, 0.1);
  try {
    contactForcesClosedForm(fin, th, Eigen::Vector3d(0.01, 0, 0.01), 5);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("r2"), std::string::npos) << e.what();
  }
  try {
    contactForcesClosedForm(fin, Eigen::Vector2d(0.1, 0.1), Eigen::Vector3d(0.01, 0.01, 0.01), 5);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("theta_rad"), std::string::npos) << e.what();
  }
  TendonFinger bad = fin;
  bad.tendon_moment_arm_m = Eigen::Vector2d(0.01, 0.01);
  try {
    tendonJointTorques(bad, th, 5);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tendon_moment_arm_m"), std::string::npos) << e.what();
  }
}

TEST(JamiaHandUrdf, ElevenPlanarJointsMatchingTheStaticsLengths) {
  const HandDescription d = loadUrdfFile(test::handPath("jamia_hand.urdf"));
  int revolute = 0;
  for (const JointSpec& j : d.joints) revolute += j.type == JointType::Revolute;
  EXPECT_EQ(revolute, 11);
  const auto checkChain = [&](const std::string& prefix, const TendonFinger& fin) {
    const int n = fin.phalanges();
    for (int k = 1; k <= n; ++k) {
      const int j = d.findJoint(prefix + "_j" + std::to_string(k));
      ASSERT_GE(j, 0) << prefix << k;
      const JointSpec& js = d.joints[j];
      EXPECT_NEAR(js.lower, 0, 1e-15);  // springs relaxed at 0: flexion only
      // planar: every joint of the chain turns about the same axis (x of the chain)
      EXPECT_NEAR(std::abs(js.axis_J[0]), 1, 1e-15) << js.name;
      if (k > 1) {
        EXPECT_NEAR(js.X_PJ.p()[1], fin.length_m[k - 2], 1e-15) << js.name;
      }
    }
    const int tip = d.findJoint(prefix + "_tip_joint");
    ASSERT_GE(tip, 0);
    EXPECT_NEAR(d.joints[tip].X_PJ.p()[1], fin.length_m[n - 1], 1e-15);
  };
  for (const char* f : {"index", "middle", "ring"}) checkChain(f, jamiaFinger());
  checkChain("thumb", jamiaThumb());
  // and it builds a Simbody model
  HandModel model(d, ModelOptions{});
  model.finalize();
  EXPECT_EQ(static_cast<int>(model.actuatedJoints().size()), 11);
}
