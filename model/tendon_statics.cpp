#include "model/tendon_statics.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace handsim {

namespace {

void checkSizes(const TendonFinger& f, const Eigen::VectorXd& theta, const Eigen::VectorXd* contact) {
  const Eigen::Index n = f.length_m.size();
  if (n < 1) throw std::invalid_argument("TendonFinger: length_m is empty");
  if (f.spring_stiffness_Nm_per_rad.size() != n)
    throw std::invalid_argument("TendonFinger: spring_stiffness_Nm_per_rad has " +
                                std::to_string(f.spring_stiffness_Nm_per_rad.size()) + " entries, expected " +
                                std::to_string(n));
  if (f.tendon_moment_arm_m.size() != n)
    throw std::invalid_argument("TendonFinger: tendon_moment_arm_m has " + std::to_string(f.tendon_moment_arm_m.size()) +
                                " entries, expected " + std::to_string(n));
  if (theta.size() != n)
    throw std::invalid_argument("theta_rad has " + std::to_string(theta.size()) + " entries, expected " +
                                std::to_string(n));
  if (contact && contact->size() != n)
    throw std::invalid_argument("contact_m has " + std::to_string(contact->size()) + " entries, expected " +
                                std::to_string(n));
}

}  // namespace

TendonFinger TendonFinger::seedUniformArm(const Eigen::VectorXd& length_m, const Eigen::VectorXd& stiffness, double b_m) {
  return {length_m, stiffness, Eigen::VectorXd::Constant(length_m.size(), b_m)};
}

TendonFinger jamiaFinger() {
  return TendonFinger::seedUniformArm(Eigen::Vector3d(0.045, 0.030, 0.025), Eigen::Vector3d::Constant(0.05), 0.008);
}

TendonFinger jamiaThumb() {
  return TendonFinger::seedUniformArm(Eigen::Vector2d(0.040, 0.030), Eigen::Vector2d::Constant(0.05), 0.008);
}

Eigen::VectorXd tendonJointTorques(const TendonFinger& f, const Eigen::VectorXd& theta, double T) {
  checkSizes(f, theta, nullptr);
  // τj = T bj − Kj θj
  return T * f.tendon_moment_arm_m - f.spring_stiffness_Nm_per_rad.cwiseProduct(theta);
}

Eigen::MatrixXd contactMomentArms(const TendonFinger& f, const Eigen::VectorXd& theta, const Eigen::VectorXd& r) {
  checkSizes(f, theta, &r);
  const int n = f.phalanges();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = j; i < n; ++i) {
      // a_ji = ri + Σ_{m=j}^{i-1} lm cos(θ_{m+1} + ... + θi)
      double a = r[i];
      for (int m = j; m < i; ++m) a += f.length_m[m] * std::cos(theta.segment(m + 1, i - m).sum());
      A(j, i) = a;
    }
  return A;
}

Eigen::VectorXd contactForcesClosedForm(const TendonFinger& f, const Eigen::VectorXd& theta, const Eigen::VectorXd& r,
                                        double T) {
  checkSizes(f, theta, &r);
  for (Eigen::Index i = 0; i < r.size(); ++i)
    if (!(r[i] > 0))
      throw std::invalid_argument("contact distance r" + std::to_string(i + 1) + " = " + std::to_string(r[i]) +
                                  " m, expected > 0");
  const Eigen::MatrixXd A = contactMomentArms(f, theta, r);
  const Eigen::VectorXd rhs = tendonJointTorques(f, theta, T);
  const int n = f.phalanges();
  Eigen::VectorXd force(n);
  // back-substitution from the distal phalanx: fj = (τj − Σ_{i>j} a_ji fi) / a_jj, a_jj = rj
  for (int j = n - 1; j >= 0; --j) {
    double s = rhs[j];
    for (int i = j + 1; i < n; ++i) s -= A(j, i) * force[i];
    force[j] = s / A(j, j);
  }
  return force;
}

Eigen::VectorXd momentBalanceResiduals(const TendonFinger& f, const Eigen::VectorXd& theta, const Eigen::VectorXd& r,
                                       double T, const Eigen::VectorXd& force) {
  if (force.size() != f.length_m.size())
    throw std::invalid_argument("force_N has " + std::to_string(force.size()) + " entries, expected " +
                                std::to_string(f.length_m.size()));
  // Σ_{i>=j} a_ji fi + Kj θj − T bj
  return contactMomentArms(f, theta, r) * force - tendonJointTorques(f, theta, T);
}

}  // namespace handsim
