#include "model/planar_dynamics.h"

#include <cmath>

namespace handsim {

Eigen::Matrix2d planarMassMatrix(const PlanarFingerInertia& p, const Eigen::Vector2d& q) {
  const double c2 = std::cos(q[1]);
  Eigen::Matrix2d M;
  M(0, 0) = p.I1_kgm2 + p.I2_kgm2 + p.m1_kg * p.lc1_m * p.lc1_m +
            p.m2_kg * (p.l1_m * p.l1_m + p.lc2_m * p.lc2_m + 2 * p.l1_m * p.lc2_m * c2);
  M(0, 1) = M(1, 0) = p.I2_kgm2 + p.m2_kg * (p.lc2_m * p.lc2_m + p.l1_m * p.lc2_m * c2);
  M(1, 1) = p.I2_kgm2 + p.m2_kg * p.lc2_m * p.lc2_m;
  return M;
}

Eigen::Vector2d planarCoriolis(const PlanarFingerInertia& p, const Eigen::Vector2d& q,
                               const Eigen::Vector2d& qd) {
  const double h = p.m2_kg * p.l1_m * p.lc2_m * std::sin(q[1]);
  return {-h * (2 * qd[0] * qd[1] + qd[1] * qd[1]), h * qd[0] * qd[0]};
}

Eigen::Vector2d planarGravity(const PlanarFingerInertia& p, const Eigen::Vector2d& q) {
  const double g = p.g_m_per_s2;
  const double c1 = std::cos(q[0]), c12 = std::cos(q[0] + q[1]);
  return {(p.m1_kg * p.lc1_m + p.m2_kg * p.l1_m) * g * c1 + p.m2_kg * p.lc2_m * g * c12,
          p.m2_kg * p.lc2_m * g * c12};
}

}  // namespace handsim
