#include "model/inertia_repair.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace handsim {

namespace {

// slack of the triangle test, relative to the trace (absolute for a zero trace)
double slackOf(const SimTK::Vec3& l) { return kInertiaTriangleSlack * std::abs(l[0] + l[1] + l[2]); }

}  // namespace

bool isPhysicalMoments(const SimTK::Vec3& l) {
  const double s = slackOf(l);
  // λ_i + λ_j ≥ λ_k for k = 0, 1, 2
  for (int k = 0; k < 3; ++k)
    if (l[(k + 1) % 3] + l[(k + 2) % 3] + s < l[k]) return false;
  return true;
}

SimTK::Vec3 nearestPhysicalMoments(const SimTK::Vec3& l) {
  if (isPhysicalMoments(l)) return l;
  SimTK::Vec3 best(0);  // the apex is always in K
  double best_d = (l - best).norm();
  auto consider = [&](const SimTK::Vec3& c) {
    const double d = (l - c).norm();
    if (d < best_d && isPhysicalMoments(c)) {
      best = c;
      best_d = d;
    }
  };
  for (int k = 0; k < 3; ++k) {
    // face plane a·μ = 0, a = (1, 1, 1) − 2 e_k:  μ = λ − (a·λ / 3) a
    SimTK::Vec3 a(1);
    a[k] = -1;
    consider(l - (~a * l / 3) * a);
    // edge ray μ_k = 0, μ_i = μ_j = t ≥ 0:  t = max(0, (λ_i + λ_j) / 2)
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    SimTK::Vec3 e(0);
    e[i] = e[j] = std::max(0.0, (l[i] + l[j]) / 2);
    consider(e);
  }
  return best;
}

SimTK::Mat33 nearestPhysicalInertia(const SimTK::Mat33& I, SimTK::Vec3* old_moments, SimTK::Vec3* new_moments) {
  Eigen::Matrix3d I_e;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      if (!std::isfinite(I(r, c))) throw std::invalid_argument("inertia: non-finite entry");
      // symmetric part (URDF gives the upper triangle only)
      I_e(r, c) = (I(r, c) + I(c, r)) / 2;
    }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I_e);
  const Eigen::Vector3d ev = es.eigenvalues();
  const SimTK::Vec3 lambda(ev[0], ev[1], ev[2]);
  const SimTK::Vec3 mu = nearestPhysicalMoments(lambda);
  if (old_moments) *old_moments = lambda;
  if (new_moments) *new_moments = mu;
  // I' = R diag(μ) Rᵀ
  const Eigen::Matrix3d R = es.eigenvectors();
  const Eigen::Matrix3d J = R * Eigen::Vector3d(mu[0], mu[1], mu[2]).asDiagonal() * R.transpose();
  SimTK::Mat33 out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = (J(r, c) + J(c, r)) / 2;
  return out;
}

}  // namespace handsim
