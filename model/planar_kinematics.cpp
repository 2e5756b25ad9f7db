#include "model/planar_kinematics.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace handsim {

Eigen::Vector2d planarFk(const PlanarFingerGeometry& g, const Eigen::Vector2d& q) {
  const double a = q[0], b = q[0] + q[1];
  return {g.l1_m * std::cos(a) + g.l2_m * std::cos(b), g.l1_m * std::sin(a) + g.l2_m * std::sin(b)};
}

Eigen::Matrix2d planarJacobian(const PlanarFingerGeometry& g, const Eigen::Vector2d& q) {
  const double a = q[0], b = q[0] + q[1];
  Eigen::Matrix2d J;
  J << -g.l1_m * std::sin(a) - g.l2_m * std::sin(b), -g.l2_m * std::sin(b),
       g.l1_m * std::cos(a) + g.l2_m * std::cos(b), g.l2_m * std::cos(b);
  return J;
}

Eigen::Vector2d planarJdotQdot(const PlanarFingerGeometry& g, const Eigen::Vector2d& q,
                               const Eigen::Vector2d& qd) {
  const double a = q[0], b = q[0] + q[1];
  const double wa = qd[0], wb = qd[0] + qd[1];
  // d/dt of J q̇ at fixed q̈ = 0: -l1 w_a² (cos a, sin a) - l2 w_b² (cos b, sin b)
  return {-g.l1_m * wa * wa * std::cos(a) - g.l2_m * wb * wb * std::cos(b),
          -g.l1_m * wa * wa * std::sin(a) - g.l2_m * wb * wb * std::sin(b)};
}

PlanarIkResult planarIk(const PlanarFingerGeometry& g, const Eigen::Vector2d& p, int branch) {
  PlanarIkResult r;
  if (!std::isfinite(p[0]) || !std::isfinite(p[1])) {
    r.reason = "target is not finite";
    return r;
  }
  if (branch != 1 && branch != -1) {
    r.reason = "branch must be +1 or -1";
    return r;
  }
  const double l1 = g.l1_m, l2 = g.l2_m;
  // c2 = (x² + y² - l1² - l2²) / (2 l1 l2)
  const double c2 = (p.squaredNorm() - l1 * l1 - l2 * l2) / (2 * l1 * l2);
  const double eps = 8 * std::numeric_limits<double>::epsilon();
  if (c2 > 1 + eps || c2 < -1 - eps) {
    std::ostringstream os;
    os << "target at distance " << p.norm() << " m is outside the workspace annulus ["
       << std::abs(l1 - l2) << ", " << l1 + l2 << "] m";
    r.reason = os.str();
    return r;
  }
  const double q2 = branch * std::acos(std::max(-1.0, std::min(1.0, c2)));
  // q1 = atan2(y, x) - atan2(l2 sin q2, l1 + l2 cos q2)
  const double q1 = std::atan2(p[1], p[0]) - std::atan2(l2 * std::sin(q2), l1 + l2 * std::cos(q2));
  r.q_rad = {std::remainder(q1, 2 * M_PI), q2};
  r.reachable = true;
  return r;
}

}  // namespace handsim
