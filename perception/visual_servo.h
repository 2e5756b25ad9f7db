// Image-based visual servoing with point features ([VisionGrasp] step 4;
// the law of [Chaumette2006]): features s = the normalised image points
// (x_i, y_i) (perception/pinhole_camera.h), the interaction matrix L(s, Z)
// relating them to the camera twist V_C = (v_C, ω_C) expressed in the camera
// frame C, ṡ = L V_C, and the proportional law V_C = -λ L̂⁺ (s - s*).
#pragma once
#include <Eigen/Core>
#include <vector>

namespace handsim {

/// [Chaumette2006] eq. 11, one normalised point (x, y) at depth Z_m > 0 (camera frame):
/// [[-1/Z, 0, x/Z, xy, -(1 + x²), y], [0, -1/Z, y/Z, 1 + y², -xy, -x]].
/// Throws std::invalid_argument when Z_m <= 0.
Eigen::Matrix<double, 2, 6> pointInteractionMatrix(const Eigen::Vector2d& xy, double Z_m);

/// The stacked L of n points (2n x 6), row pair i from xy[i], depth_m[i].
/// Throws std::invalid_argument on a size mismatch or a depth <= 0.
Eigen::MatrixXd interactionMatrix(const std::vector<Eigen::Vector2d>& xy, const std::vector<double>& depth_m);

/// The IBVS camera twist V_C = -λ L⁺ (s - s*) (v in m/s, ω in rad/s, frame C),
/// L⁺ the Moore-Penrose pseudo-inverse of interactionMatrix(xy, depth_m); with 3
/// points (L square and regular) the feature error then decays as e^(-λ t).
/// Throws std::invalid_argument on size mismatches, a depth <= 0 or λ < 0.
Eigen::Matrix<double, 6, 1> ibvsTwist(const std::vector<Eigen::Vector2d>& xy, const std::vector<Eigen::Vector2d>& xy_goal,
                                      const std::vector<double>& depth_m, double lambda_per_s);

}  // namespace handsim
