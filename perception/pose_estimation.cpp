#include "perception/pose_estimation.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace handsim {

namespace {

Eigen::Vector3d eig(const SimTK::Vec3& v) { return {v[0], v[1], v[2]}; }
SimTK::Vec3 simtk(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }

void checkSizes(const std::vector<SimTK::Vec3>& p_O, const std::vector<Eigen::Vector2d>& xy, size_t min, const char* who) {
  if (p_O.size() != xy.size())
    throw std::invalid_argument(std::string(who) + ": " + std::to_string(p_O.size()) + " model points but " +
                                std::to_string(xy.size()) + " image points");
  if (p_O.size() < min)
    throw std::invalid_argument(std::string(who) + ": needs at least " + std::to_string(min) + " points, got " +
                                std::to_string(p_O.size()));
}

// The rotation nearest to M (Frobenius): U V^T of M's SVD, det +1.
Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

SimTK::Transform transformOf(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  SimTK::Mat33 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = R(i, j);
  return SimTK::Transform(SimTK::Rotation(m, true), simtk(t));
}

Eigen::Matrix3d rotationOf(const SimTK::Transform& X) {
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = X.R().asMat33()(i, j);
  return R;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v[2], v[1], v[2], 0, -v[0], -v[1], v[0], 0;
  return S;
}

}  // namespace

double rmsReprojection(const std::vector<SimTK::Vec3>& p_O, const std::vector<Eigen::Vector2d>& xy,
                       const SimTK::Transform& X_CO) {
  double sum = 0;
  for (size_t i = 0; i < p_O.size(); ++i) {
    const SimTK::Vec3 p_C = X_CO * p_O[i];
    sum += (Eigen::Vector2d(p_C[0] / p_C[2], p_C[1] / p_C[2]) - xy[i]).squaredNorm();
  }
  return p_O.empty() ? 0 : std::sqrt(sum / p_O.size());
}

PoseEstimate posit(const std::vector<SimTK::Vec3>& p_O, const std::vector<Eigen::Vector2d>& xy, int max_iterations,
                   double tol) {
  checkSizes(p_O, xy, kPositMinPoints, "posit");
  const int n = static_cast<int>(p_O.size());
  // the model vectors M_i = p_O[i] - p_O[0] (rows) and their pseudo-inverse B
  Eigen::MatrixXd A(n - 1, 3);
  for (int i = 1; i < n; ++i) A.row(i - 1) = eig(p_O[i] - p_O[0]).transpose();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  if (sv.size() < 3 || sv[2] <= 1e-9 * sv[0])
    throw std::invalid_argument("posit: the model points are coplanar or degenerate (rank < 3)");
  const Eigen::MatrixXd B = svd.matrixV() * sv.asDiagonal().inverse() * svd.matrixU().transpose();
  Eigen::VectorXd eps = Eigen::VectorXd::Zero(n - 1), x(n - 1), y(n - 1);
  PoseEstimate pe;
  Eigen::Vector3d i_row, j_row, k_row;
  double Z0 = 0;
  for (pe.iterations = 1; pe.iterations <= max_iterations; ++pe.iterations) {
    // scaled-orthographic image of the model vectors, corrected by ε
    for (int k = 1; k < n; ++k) {
      x[k - 1] = xy[k][0] * (1 + eps[k - 1]) - xy[0][0];
      y[k - 1] = xy[k][1] * (1 + eps[k - 1]) - xy[0][1];
    }
    const Eigen::Vector3d I = B * x, J = B * y;
    const double s = (I.norm() + J.norm()) / 2;
    i_row = I.normalized();
    j_row = J.normalized();
    k_row = i_row.cross(j_row).normalized();
    Z0 = 1 / s;
    // ε_i = M_i · k / Z0
    const Eigen::VectorXd eps_new = A * k_row / Z0;
    const double change = (eps_new - eps).cwiseAbs().maxCoeff();
    eps = eps_new;
    if (change < tol) {
      pe.converged = true;
      break;
    }
  }
  pe.iterations = std::min(pe.iterations, max_iterations);
  Eigen::Matrix3d R;
  R.row(0) = i_row.transpose();
  R.row(1) = j_row.transpose();
  R.row(2) = k_row.transpose();
  R = nearestRotation(R);
  // p_C of model point 0, then of O's origin
  const Eigen::Vector3d p_C0 = Z0 * Eigen::Vector3d(xy[0][0], xy[0][1], 1);
  pe.X_CO = transformOf(R, p_C0 - R * eig(p_O[0]));
  pe.rms_reprojection = rmsReprojection(p_O, xy, pe.X_CO);
  return pe;
}

PoseEstimate refinePose(const std::vector<SimTK::Vec3>& p_O, const std::vector<Eigen::Vector2d>& xy,
                        const SimTK::Transform& X_CO0, int max_iterations, double step_tol) {
  checkSizes(p_O, xy, 3, "refinePose");
  const int n = static_cast<int>(p_O.size());
  Eigen::Matrix3d R = rotationOf(X_CO0);
  Eigen::Vector3d t = eig(X_CO0.p());
  double lambda = 1e-3;
  auto residual = [&](const Eigen::Matrix3d& Rm, const Eigen::Vector3d& tv, Eigen::VectorXd& r, Eigen::MatrixXd* Jm) {
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d q = Rm * eig(p_O[i]), p = q + tv;
      r.segment<2>(2 * i) = Eigen::Vector2d(p[0] / p[2], p[1] / p[2]) - xy[i];
      if (!Jm) continue;
      // ∂π/∂p_C times [∂p_C/∂δω, ∂p_C/∂δt] = [-[q]_×, I]
      Eigen::Matrix<double, 2, 3> dpi;
      dpi << 1 / p[2], 0, -p[0] / (p[2] * p[2]), 0, 1 / p[2], -p[1] / (p[2] * p[2]);
      Jm->block<2, 3>(2 * i, 0) = -dpi * skew(q);
      Jm->block<2, 3>(2 * i, 3) = dpi;
    }
  };
  Eigen::VectorXd r(2 * n), r_try(2 * n);
  Eigen::MatrixXd J(2 * n, 6);
  PoseEstimate pe;
  for (pe.iterations = 0; pe.iterations < max_iterations;) {
    ++pe.iterations;
    residual(R, t, r, &J);
    // (JᵀJ + λ diag(JᵀJ)) δ = -Jᵀ r
    const Eigen::Matrix<double, 6, 6> H = J.transpose() * J;
    const Eigen::Matrix<double, 6, 1> g = J.transpose() * r;
    Eigen::Matrix<double, 6, 6> Hd = H;
    Hd.diagonal() += lambda * H.diagonal();
    const Eigen::Matrix<double, 6, 1> d = Hd.ldlt().solve(-g);
    const Eigen::Vector3d w = d.head<3>();
    const Eigen::Matrix3d dR = w.norm() > 0 ? Eigen::Matrix3d(Eigen::AngleAxisd(w.norm(), w.normalized())) : Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d R_try = dR * R;
    const Eigen::Vector3d t_try = t + d.tail<3>();
    residual(R_try, t_try, r_try, nullptr);
    if (r_try.squaredNorm() <= r.squaredNorm()) {
      R = nearestRotation(R_try);
      t = t_try;
      lambda = std::max(lambda / 10, 1e-12);
    } else {
      lambda *= 10;
    }
    if (d.norm() < step_tol) {
      pe.converged = true;
      break;
    }
  }
  pe.X_CO = transformOf(R, t);
  pe.rms_reprojection = rmsReprojection(p_O, xy, pe.X_CO);
  return pe;
}

}  // namespace handsim
