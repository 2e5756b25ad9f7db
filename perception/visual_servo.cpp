#include "perception/visual_servo.h"

#include <Eigen/Dense>
#include <stdexcept>
#include <string>

namespace handsim {

Eigen::Matrix<double, 2, 6> pointInteractionMatrix(const Eigen::Vector2d& xy, double Z_m) {
  if (!(Z_m > 0)) throw std::invalid_argument("interaction matrix: depth must be > 0, got " + std::to_string(Z_m));
  const double x = xy[0], y = xy[1], iz = 1 / Z_m;
  Eigen::Matrix<double, 2, 6> L;
  L << -iz, 0, x * iz, x * y, -(1 + x * x), y,  //
      0, -iz, y * iz, 1 + y * y, -x * y, -x;
  return L;
}

Eigen::MatrixXd interactionMatrix(const std::vector<Eigen::Vector2d>& xy, const std::vector<double>& depth_m) {
  if (xy.size() != depth_m.size())
    throw std::invalid_argument("interaction matrix: " + std::to_string(xy.size()) + " points but " +
                                std::to_string(depth_m.size()) + " depths");
  Eigen::MatrixXd L(2 * xy.size(), 6);
  for (size_t i = 0; i < xy.size(); ++i) L.block<2, 6>(2 * i, 0) = pointInteractionMatrix(xy[i], depth_m[i]);
  return L;
}

Eigen::Matrix<double, 6, 1> ibvsTwist(const std::vector<Eigen::Vector2d>& xy, const std::vector<Eigen::Vector2d>& xy_goal,
                                      const std::vector<double>& depth_m, double lambda_per_s) {
  if (xy.size() != xy_goal.size())
    throw std::invalid_argument("ibvs: " + std::to_string(xy.size()) + " features but " + std::to_string(xy_goal.size()) +
                                " goal features");
  if (!(lambda_per_s >= 0)) throw std::invalid_argument("ibvs: gain lambda must be >= 0");
  const Eigen::MatrixXd L = interactionMatrix(xy, depth_m);
  // e = s - s*, V = -λ L⁺ e (pseudo-inverse by complete orthogonal decomposition)
  Eigen::VectorXd e(2 * xy.size());
  for (size_t i = 0; i < xy.size(); ++i) e.segment<2>(2 * i) = xy[i] - xy_goal[i];
  return -lambda_per_s * L.completeOrthogonalDecomposition().solve(e);
}

}  // namespace handsim
