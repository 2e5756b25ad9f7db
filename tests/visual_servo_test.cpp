// IBVS (perception/visual_servo.h): the interaction matrix against finite
// differences of the projection under a camera twist; with three points (L
// square) the feature error under V = -λ L⁺ e decays as e0 exp(-λ t) (the
// closed form of [Chaumette2006]); with four points the camera reaches the goal
// pose from a displaced start.
#include "perception/visual_servo.h"

#include <gtest/gtest.h>

#include <cmath>

#include "model/simbody.h"

namespace handsim {
namespace {

using Points = std::vector<SimTK::Vec3>;

// normalised image points and depths of World points seen from X_WC
void features(const Points& p_W, const SimTK::Transform& X_WC, std::vector<Eigen::Vector2d>& xy, std::vector<double>& Z) {
  xy.clear();
  Z.clear();
  for (const SimTK::Vec3& p : p_W) {
    const SimTK::Vec3 c = ~X_WC * p;
    xy.emplace_back(c[0] / c[2], c[1] / c[2]);
    Z.push_back(c[2]);
  }
}

// The camera moved by the constant twist V (frame C) for dt: X_WC <- X_WC exp(V dt),
// the SE(3) exponential: R = exp([φ]), p = (I + (1 - cos θ)/θ² [φ] + (θ - sin θ)/θ³ [φ]²) ρ
// with φ = ω dt, ρ = v dt, θ = |φ|.
SimTK::Transform moved(const SimTK::Transform& X_WC, const Eigen::Matrix<double, 6, 1>& V, double dt) {
  const SimTK::Vec3 phi = SimTK::Vec3(V[3], V[4], V[5]) * dt, rho = SimTK::Vec3(V[0], V[1], V[2]) * dt;
  const double th = phi.norm();
  if (th < 1e-12) return X_WC * SimTK::Transform(rho);
  const SimTK::Mat33 K = SimTK::crossMat(phi);
  const SimTK::Mat33 Vm = SimTK::Mat33(1) + (1 - std::cos(th)) / (th * th) * K + (th - std::sin(th)) / (th * th * th) * K * K;
  return X_WC * SimTK::Transform(SimTK::Rotation(th, SimTK::UnitVec3(phi)), Vm * rho);
}

const Points kThree{{0.05, 0.0, 1.0}, {-0.04, 0.05, 1.1}, {0.0, -0.06, 0.9}};
const Points kFour{{0.05, 0.05, 1.0}, {-0.05, 0.05, 1.0}, {-0.05, -0.05, 1.05}, {0.05, -0.05, 0.95}};

TEST(VisualServo, InteractionMatrixIsTheFeatureVelocity) {
  const SimTK::Transform X_WC;
  std::vector<Eigen::Vector2d> s0, s1, s_1;
  std::vector<double> Z, Zt;
  features(kFour, X_WC, s0, Z);
  const Eigen::MatrixXd L = interactionMatrix(s0, Z);
  constexpr double h = 1e-6, kFdTol = 1e-8;
  for (int k = 0; k < 6; ++k) {
    Eigen::Matrix<double, 6, 1> V = Eigen::Matrix<double, 6, 1>::Zero();
    V[k] = 1;
    features(kFour, moved(X_WC, V, h), s1, Zt);
    features(kFour, moved(X_WC, V, -h), s_1, Zt);
    for (size_t i = 0; i < s0.size(); ++i) {
      const Eigen::Vector2d fd = (s1[i] - s_1[i]) / (2 * h);
      EXPECT_NEAR(L(2 * i, k), fd[0], kFdTol) << "point " << i << " twist " << k;
      EXPECT_NEAR(L(2 * i + 1, k), fd[1], kFdTol) << "point " << i << " twist " << k;
    }
  }
  EXPECT_THROW(pointInteractionMatrix({0, 0}, 0), std::invalid_argument);
}

// Runs IBVS with RK4 (h = 1e-3 s) from X_WC0 to the features seen from X_WCgoal for T s.
struct ServoRun {
  std::vector<double> t_s, error;
  SimTK::Transform X_WC;
};
ServoRun servo(const Points& p_W, const SimTK::Transform& X_WC0, const SimTK::Transform& X_WCgoal, double lambda, double T) {
  std::vector<Eigen::Vector2d> goal, s;
  std::vector<double> Z;
  features(p_W, X_WCgoal, goal, Z);
  auto twist = [&](const SimTK::Transform& X) {
    features(p_W, X, s, Z);
    return ibvsTwist(s, goal, Z, lambda);
  };
  auto err = [&](const SimTK::Transform& X) {
    features(p_W, X, s, Z);
    double e = 0;
    for (size_t i = 0; i < s.size(); ++i) e += (s[i] - goal[i]).squaredNorm();
    return std::sqrt(e);
  };
  ServoRun r;
  r.X_WC = X_WC0;
  const double h = 1e-3;
  for (int k = 0; k * h <= T + 1e-12; ++k) {
    r.t_s.push_back(k * h);
    r.error.push_back(err(r.X_WC));
    // RK4 on the pose with body-frame twists (each stage from the stage pose)
    const auto k1 = twist(r.X_WC);
    const auto k2 = twist(moved(r.X_WC, k1, h / 2));
    const auto k3 = twist(moved(r.X_WC, k2, h / 2));
    const auto k4 = twist(moved(r.X_WC, k3, h));
    r.X_WC = moved(r.X_WC, (k1 + 2 * k2 + 2 * k3 + k4) / 6, h);
  }
  return r;
}

TEST(VisualServo, ThreePointErrorDecaysAtRateLambda) {
  const double lambda = 2.0;
  const SimTK::Transform goal;
  const SimTK::Transform start(SimTK::Rotation(0.05, SimTK::ZAxis), SimTK::Vec3(0.02, -0.01, -0.05));
  const ServoRun r = servo(kThree, start, goal, lambda, 2.0);
  // e(t) = e0 exp(-λ t): L square and regular, so ė = -λ L L⁺ e = -λ e
  double worst = 0;
  for (size_t k = 0; k < r.t_s.size(); ++k)
    worst = std::max(worst, std::abs(r.error[k] - r.error[0] * std::exp(-lambda * r.t_s[k])) / r.error[0]);
  EXPECT_LT(worst, 1e-6);
  std::printf("3 points, lambda = %.1f: worst relative deviation from e0 exp(-lambda t) %.2e\n", lambda, worst);
}

TEST(VisualServo, FourPointsReachTheGoalPose) {
  const SimTK::Transform goal;
  const SimTK::Transform start(SimTK::Rotation(0.1, SimTK::ZAxis), SimTK::Vec3(0.03, 0.02, -0.1));
  const ServoRun r = servo(kFour, start, goal, 1.5, 8.0);
  EXPECT_LT(r.error.back(), 1e-4 * r.error.front());
  EXPECT_LT((r.X_WC.p() - goal.p()).norm(), 1e-5);
  EXPECT_LT(std::abs((r.X_WC.R() * ~goal.R()).convertRotationToAngleAxis()[0]), 1e-5);
}

}  // namespace
}  // namespace handsim
