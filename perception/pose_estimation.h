// Model-based object pose from one image ([VisionGrasp] step 2): POSIT
// ([Posit1995]: scaled orthographic projection, iterated) from n >= 4
// non-coplanar model points and their normalised image points, then the
// reprojection error minimised by Levenberg-Marquardt ([Lowe1991]).
// Frames: model points p_O in the object frame O; the result is X_CO, the
// object in the camera frame C (perception/pinhole_camera.h conventions).
#pragma once
#include <Eigen/Core>
#include <vector>

#include "model/simbody.h"

namespace handsim {

/// POSIT's minimum number of point correspondences; fewer is a lost track.
constexpr int kPositMinPoints = 4;

struct PoseEstimate {
  SimTK::Transform X_CO;
  int iterations = 0;             ///< POSIT iterations, or LM iterations for refinePose
  double rms_reprojection = 0;    ///< sqrt(mean |π(X_CO p_O) - xy|²), normalised image units
  bool converged = false;
};

/// POSIT ([Posit1995] §4, focal length 1 in normalised coordinates): with
/// M_i = p_O[i] - p_O[0], B = pinv([M_1 ... M_{n-1}]^T), iterate
/// I = B (x_i (1 + ε_i) - x_0), J = B (y_i (1 + ε_i) - y_0), s = (|I| + |J|) / 2,
/// i = I/|I|, j = J/|J|, k = i × j, Z_0 = 1/s, ε_i = M_i · k / Z_0 until the ε
/// change below tol; R_CO = orthonormalised [i j k]^T (SVD), p_C(O0) = Z_0 (x_0, y_0, 1),
/// so that the origin of O maps to p_CO = p_C(O0) - R_CO p_O[0].
/// Throws std::invalid_argument on fewer than 4 points, size mismatch, or
/// coplanar / degenerate model points (rank of M < 3).
PoseEstimate posit(const std::vector<SimTK::Vec3>& p_O, const std::vector<Eigen::Vector2d>& xy, int max_iterations = 100,
                   double tol = 1e-12);

/// Levenberg-Marquardt on E(X) = Σ |π(R p_O + t) - xy|² from X_CO0, with the left
/// perturbation R <- exp([δω]) R, t <- t + δt (Jacobian ∂p_C/∂δω = -[R p_O]_×,
/// ∂p_C/∂δt = I, ∂π/∂p_C = [[1/Z, 0, -X/Z²], [0, 1/Z, -Y/Z²]]). Stops when the
/// step is below step_tol (rad, m) or after max_iterations.
/// Throws std::invalid_argument on fewer than 3 points or size mismatch.
PoseEstimate refinePose(const std::vector<SimTK::Vec3>& p_O, const std::vector<Eigen::Vector2d>& xy,
                        const SimTK::Transform& X_CO0, int max_iterations = 50, double step_tol = 1e-14);

/// sqrt(mean |π(X_CO p_O[i]) - xy[i]|²): the RMS reprojection error (normalised units).
double rmsReprojection(const std::vector<SimTK::Vec3>& p_O, const std::vector<Eigen::Vector2d>& xy,
                       const SimTK::Transform& X_CO);

}  // namespace handsim
