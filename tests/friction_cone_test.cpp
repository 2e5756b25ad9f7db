// Friction pyramid edges and edge wrenches (contact/friction_cone.h) against
// their defining equations: normal component 1, tangential magnitude mu,
// evenly spaced about n, torque (p - c) x f / rho.
#include "contact/friction_cone.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace handsim {
namespace {

constexpr double kTol = 1e-12;  // round-off on O(1) quantities

template <typename F>
void expectInvalidArgumentContaining(F&& f, const std::string& fragment) {
  try {
    f();
    FAIL() << "expected std::invalid_argument containing '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(FrictionCone, TangentBasisIsRightHandedOrthonormal) {
  for (const Eigen::Vector3d& n : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 2, -3).normalized(),
                                  Eigen::Vector3d(-1, 0, 0)}) {
    const Eigen::Matrix<double, 3, 2> T = frictionTangentBasis(n, Eigen::Vector3d::Zero());
    EXPECT_NEAR(T.col(0).norm(), 1.0, kTol);
    EXPECT_NEAR(T.col(1).norm(), 1.0, kTol);
    EXPECT_NEAR(T.col(0).dot(n), 0.0, kTol);
    EXPECT_NEAR(T.col(1).dot(n), 0.0, kTol);
    EXPECT_NEAR((Eigen::Vector3d(T.col(0)).cross(Eigen::Vector3d(T.col(1))) - n).norm(), 0.0, kTol);
  }
}

TEST(FrictionCone, TangentHintFixesOrientation) {
  const Eigen::Vector3d n(0, 0, 1);
  const Eigen::Matrix<double, 3, 2> T = frictionTangentBasis(n, Eigen::Vector3d(1, 1, 5));
  EXPECT_NEAR((T.col(0) - Eigen::Vector3d(1, 1, 0).normalized()).norm(), 0.0, kTol);
}

TEST(FrictionCone, EdgesHaveUnitNormalComponentAndTangentialMagnitudeMu) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.4, 0.5).normalized();
  for (int m : {3, 4, 8, 13}) {
    for (double mu : {0.1, 0.5, 2.0}) {
      const Eigen::Matrix3Xd F = frictionPyramidEdges(n, mu, m);
      ASSERT_EQ(F.cols(), m);
      const Eigen::Matrix<double, 3, 2> T = frictionTangentBasis(n, Eigen::Vector3d::Zero());
      for (int i = 0; i < m; ++i) {
        const Eigen::Vector3d f = F.col(i);
        EXPECT_NEAR(f.dot(n), 1.0, kTol);
        const Eigen::Vector3d ft = f - f.dot(n) * n;
        EXPECT_NEAR(ft.norm(), mu, kTol);
        // phi_i = 2 pi i / m measured from t1 towards t2
        const double phi = std::atan2(ft.dot(T.col(1)), ft.dot(T.col(0)));
        const double expected = std::remainder(2.0 * M_PI * i / m, 2.0 * M_PI);
        EXPECT_NEAR(std::remainder(phi - expected, 2.0 * M_PI), 0.0, 1e-12);
      }
      // evenly spaced edges sum to m n: the pyramid's axis is the normal
      EXPECT_NEAR((F.rowwise().sum() - m * n).norm(), 0.0, 1e-12);
    }
  }
}

TEST(FrictionCone, FrictionlessGivesTheNormalOnly) {
  const Eigen::Vector3d n(0, 1, 0);
  const Eigen::Matrix3Xd F = frictionPyramidEdges(n, 0.0, 8);
  ASSERT_EQ(F.cols(), 1);
  EXPECT_NEAR((F.col(0) - n).norm(), 0.0, kTol);
}

TEST(FrictionCone, EdgeWrenchTorqueIsMomentAboutCogOverRadius) {
  GraspContact c;
  c.p_O = Eigen::Vector3d(0.10, 0.02, -0.03);
  c.n_O = Eigen::Vector3d(-1, 0.2, 0.1).normalized();
  c.mu = 0.4;
  const Eigen::Vector3d p_OCog(0.05, 0.01, 0.0);
  const double rho_m = 0.07;
  const Wrench6Set W = contactEdgeWrenches(c, p_OCog, rho_m, 8);
  const Eigen::Matrix3Xd F = frictionPyramidEdges(c.n_O, c.mu, 8);
  ASSERT_EQ(W.cols(), 8);
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d f = F.col(i);
    EXPECT_NEAR((W.col(i).head<3>() - f).norm(), 0.0, kTol);
    const Eigen::Vector3d tau = (c.p_O - p_OCog).cross(f) / rho_m;
    EXPECT_NEAR((W.col(i).tail<3>() - tau).norm(), 0.0, kTol);
  }
  const Wrench6Set all = graspEdgeWrenches({c, c}, p_OCog, rho_m, 8);
  EXPECT_EQ(all.cols(), 16);
}

TEST(FrictionCone, BadInputsGiveClearErrors) {
  const Eigen::Vector3d n(0, 0, 1);
  expectInvalidArgumentContaining([&] { frictionPyramidEdges(n, -0.1, 8); }, "mu");
  expectInvalidArgumentContaining([&] { frictionPyramidEdges(n, NAN, 8); }, "mu");
  expectInvalidArgumentContaining([&] { frictionPyramidEdges(n, 0.5, 2); }, "num_edges");
  expectInvalidArgumentContaining([&] { frictionPyramidEdges(Eigen::Vector3d(0, 0, 2), 0.5, 8); },
                                  "n_O");
  expectInvalidArgumentContaining(
      [&] { frictionTangentBasis(n, Eigen::Vector3d(0, 0, 3)); }, "t1_O");
  GraspContact c;
  c.mu = 0.5;
  expectInvalidArgumentContaining([&] { contactEdgeWrenches(c, Eigen::Vector3d::Zero(), 0.0, 8); },
                                  "max_radius_m");
  expectInvalidArgumentContaining([&] { graspEdgeWrenches({}, Eigen::Vector3d::Zero(), -1.0, 8); },
                                  "max_radius_m");
}

}  // namespace
}  // namespace handsim
