#include "model/puma560.h"

#include <cmath>

namespace handsim {

const std::array<DhJoint, 6>& puma560Dh() {
  static const std::array<DhJoint, 6> dh{{{0, 0, M_PI / 2},
                                          {0.4318, 0, 0},
                                          {0.0203, 0.15005, -M_PI / 2},
                                          {0, 0.4318, M_PI / 2},
                                          {0, 0, -M_PI / 2},
                                          {0, 0, 0}}};
  return dh;
}

SimTK::Transform dhTransform(const DhJoint& j, double theta_rad) {
  // Rz(θ) Tz(d) Tx(a) Rx(α)
  const double ct = std::cos(theta_rad), st = std::sin(theta_rad), ca = std::cos(j.alpha_rad), sa = std::sin(j.alpha_rad);
  const SimTK::Mat33 R(ct, -st * ca, st * sa,  //
                       st, ct * ca, -ct * sa,  //
                       0, sa, ca);
  return SimTK::Transform(SimTK::Rotation(R, true), SimTK::Vec3(j.a_m * ct, j.a_m * st, j.d_m));
}

namespace {

// X_{0,i} for i = 0 .. 6 (frame i after joint i)
std::array<SimTK::Transform, 7> frames(const Joints6& q) {
  std::array<SimTK::Transform, 7> X;
  X[0] = SimTK::Transform();
  for (int i = 0; i < 6; ++i) X[i + 1] = X[i] * dhTransform(puma560Dh()[i], q[i]);
  return X;
}

}  // namespace

SimTK::Transform puma560Fk(const Joints6& q_rad) { return frames(q_rad)[6]; }

SimTK::Mat66 puma560Jacobian(const Joints6& q_rad) {
  const auto X = frames(q_rad);
  SimTK::Mat66 J(0);
  for (int i = 0; i < 6; ++i) {
    // revolute about z_{i-1} through p_{i-1}
    const SimTK::Vec3 z = X[i].R().z(), w = SimTK::cross(z, X[6].p() - X[i].p());
    for (int k = 0; k < 3; ++k) J(k, i) = z[k], J(k + 3, i) = w[k];
  }
  return J;
}

bool puma560Ik(const SimTK::Transform& X_0Target, const Joints6& q0_rad, Joints6& q_rad, double tol, int max_iterations) {
  constexpr double kDamping = 1e-6;  // μ: keeps the step bounded near singular poses
  q_rad = q0_rad;
  for (int it = 0; it < max_iterations; ++it) {
    const SimTK::Transform X = puma560Fk(q_rad);
    // e = (rotation vector of R_target R(q)^T; position error), in frame 0
    const SimTK::Vec4 aa = (X_0Target.R() * ~X.R()).convertRotationToAngleAxis();
    SimTK::Vec6 e;
    for (int k = 0; k < 3; ++k) e[k] = aa[0] * aa[k + 1], e[k + 3] = X_0Target.p()[k] - X.p()[k];
    if (e.norm() < tol) return true;
    const SimTK::Mat66 J = puma560Jacobian(q_rad);
    const SimTK::Mat66 A = J * ~J + kDamping * kDamping * SimTK::Mat66(1);
    const SimTK::Vec6 dq = ~J * (A.invert() * e);
    for (int k = 0; k < 6; ++k) q_rad[k] += dq[k];
  }
  return false;
}

}  // namespace handsim
