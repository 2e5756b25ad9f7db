// Model-based pose (perception/pose_estimation.h): POSIT then Levenberg-Marquardt
// recover a known pose from the exact projections of 8 non-coplanar model
// points to 1e-9; with Gaussian pixel noise the pose error stays within the
// first-order bound of the noise; bad input is refused.
#include "perception/pose_estimation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "perception/pinhole_camera.h"

namespace handsim {
namespace {

// the corners of a 120 x 80 x 60 mm box (a non-coplanar model) in O
std::vector<SimTK::Vec3> boxModel() {
  std::vector<SimTK::Vec3> p;
  for (double x : {-0.06, 0.06})
    for (double y : {-0.04, 0.04})
      for (double z : {-0.03, 0.03}) p.emplace_back(x, y, z);
  return p;
}

// the object 2 m in front of the camera, turned
SimTK::Transform truePose() {
  return SimTK::Transform(SimTK::Rotation(SimTK::BodyRotationSequence, 0.4, SimTK::XAxis, -0.3, SimTK::YAxis, 0.8, SimTK::ZAxis),
                          SimTK::Vec3(0.05, -0.03, 2.0));
}

std::vector<Eigen::Vector2d> project(const std::vector<SimTK::Vec3>& p_O, const SimTK::Transform& X_CO) {
  std::vector<Eigen::Vector2d> xy;
  for (const SimTK::Vec3& p : p_O) {
    const SimTK::Vec3 c = X_CO * p;
    xy.emplace_back(c[0] / c[2], c[1] / c[2]);
  }
  return xy;
}

double rotationError_rad(const SimTK::Transform& a, const SimTK::Transform& b) {
  return std::abs((a.R() * ~b.R()).convertRotationToAngleAxis()[0]);
}

TEST(PoseEstimation, PositThenRefinementRecoversAnExactPose) {
  const auto p_O = boxModel();
  const auto xy = project(p_O, truePose());
  const PoseEstimate coarse = posit(p_O, xy);
  EXPECT_TRUE(coarse.converged);
  // POSIT alone: exact for exact data in the limit of its iteration
  EXPECT_LT((coarse.X_CO.p() - truePose().p()).norm(), 1e-6);
  const PoseEstimate fine = refinePose(p_O, xy, coarse.X_CO);
  EXPECT_LT((fine.X_CO.p() - truePose().p()).norm(), 1e-9);
  EXPECT_LT(rotationError_rad(fine.X_CO, truePose()), 1e-9);
  EXPECT_LT(fine.rms_reprojection, 1e-12);
  std::printf("POSIT %d iterations, %.2e m; LM %d iterations, %.2e m\n", coarse.iterations,
              (coarse.X_CO.p() - truePose().p()).norm(), fine.iterations, (fine.X_CO.p() - truePose().p()).norm());
}

TEST(PoseEstimation, PixelNoiseGivesAPoseErrorWithinItsFirstOrderBound) {
  // f = 2500 px, sigma = 0.5 px: a 2e-4 normalised-unit noise. First order, the
  // depth error is Z sigma_xy / (spread of the image), the spread ~ (model size / Z):
  // sigma_Z ~ Z² sigma_xy / 0.1 m = 8 mm; lateral ~ Z sigma_xy = 0.4 mm. Bounds at 5 sigma over 200 trials.
  const auto p_O = boxModel();
  const SimTK::Transform X = truePose();
  const double sigma_xy = 0.5 / 2500, Z = X.p()[2];
  const double depth_bound_m = 5 * Z * Z * sigma_xy / 0.1, lateral_bound_m = 5 * Z * sigma_xy + 0.05 * depth_bound_m;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0, sigma_xy);
  double worst_depth = 0, worst_lateral = 0, worst_rms = 0;
  for (int k = 0; k < 200; ++k) {
    auto xy = project(p_O, X);
    for (auto& m : xy) m += Eigen::Vector2d(noise(rng), noise(rng));
    const PoseEstimate pe = refinePose(p_O, xy, posit(p_O, xy).X_CO);
    const SimTK::Vec3 dp = pe.X_CO.p() - X.p();
    worst_depth = std::max(worst_depth, std::abs(dp[2]));
    worst_lateral = std::max(worst_lateral, std::hypot(dp[0], dp[1]));
    worst_rms = std::max(worst_rms, pe.rms_reprojection);
  }
  EXPECT_LT(worst_depth, depth_bound_m);
  EXPECT_LT(worst_lateral, lateral_bound_m);
  // the refined pose fits the noisy points at the noise level
  EXPECT_LT(worst_rms, 3 * sigma_xy);
  std::printf("0.5 px noise: worst depth error %.2f mm (bound %.1f), lateral %.3f mm (bound %.2f), rms %.2f px\n",
              worst_depth * 1e3, depth_bound_m * 1e3, worst_lateral * 1e3, lateral_bound_m * 1e3, worst_rms * 2500);
}

TEST(PoseEstimation, BadInputIsRefused) {
  auto p_O = boxModel();
  auto xy = project(p_O, truePose());
  EXPECT_THROW(posit({p_O.begin(), p_O.begin() + 3}, {xy.begin(), xy.begin() + 3}), std::invalid_argument);
  EXPECT_THROW(posit(p_O, {xy.begin(), xy.begin() + 5}), std::invalid_argument);
  // four coplanar points (one face of the box)
  const std::vector<SimTK::Vec3> face{p_O[0], p_O[2], p_O[4], p_O[6]};
  EXPECT_THROW(posit(face, project(face, truePose())), std::invalid_argument);
}

}  // namespace
}  // namespace handsim
