#include "contact/friction_cone.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace handsim {
namespace {

constexpr double kUnitNormalTolerance = 1e-6;  // | |n| - 1 | allowed
constexpr double kParallelTolerance = 1e-9;    // |hint - (hint.n) n| below this = parallel

std::string vecStr(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return os.str();
}

void checkMaxRadius(double max_radius_m) {
  if (!std::isfinite(max_radius_m) || max_radius_m <= 0.0) {
    throw std::invalid_argument("grasp wrenches: max_radius_m = " + std::to_string(max_radius_m) +
                                " must be finite and > 0");
  }
}

}  // namespace

Eigen::Matrix<double, 3, 2> frictionTangentBasis(const Eigen::Vector3d& n_O,
                                                 const Eigen::Vector3d& hint_t1_O) {
  if (!n_O.allFinite() || std::abs(n_O.norm() - 1.0) > kUnitNormalTolerance) {
    throw std::invalid_argument("friction cone: contact normal n_O = " + vecStr(n_O) +
                                " must be a finite unit vector");
  }
  const Eigen::Vector3d n = n_O.normalized();
  Eigen::Vector3d t1;
  if (hint_t1_O.squaredNorm() > 0.0) {
    // t1 = normalise(h - (h.n) n)
    t1 = hint_t1_O - hint_t1_O.dot(n) * n;
    if (!t1.allFinite() || t1.norm() < kParallelTolerance * hint_t1_O.norm()) {
      throw std::invalid_argument("friction cone: tangent hint t1_O = " + vecStr(hint_t1_O) +
                                  " is parallel to the normal " + vecStr(n_O));
    }
  } else {
    // the axis least aligned with n, projected: t1 = normalise(e - (e.n) n)
    Eigen::Index k = 0;
    n.cwiseAbs().minCoeff(&k);
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
    t1 = e - e.dot(n) * n;
  }
  t1.normalize();
  Eigen::Matrix<double, 3, 2> T;
  T.col(0) = t1;
  T.col(1) = n.cross(t1);  // t2 = n x t1, so t1 x t2 = n
  return T;
}

Eigen::Matrix3Xd frictionPyramidEdges(const Eigen::Vector3d& n_O, double mu, int num_edges,
                                      const Eigen::Vector3d& hint_t1_O) {
  if (!std::isfinite(mu) || mu < 0.0) {
    throw std::invalid_argument("friction cone: friction coefficient mu = " + std::to_string(mu) +
                                " must be finite and >= 0");
  }
  if (num_edges < 3) {
    throw std::invalid_argument("friction cone: num_edges = " + std::to_string(num_edges) +
                                " must be >= 3");
  }
  const Eigen::Matrix<double, 3, 2> T = frictionTangentBasis(n_O, hint_t1_O);
  const Eigen::Vector3d n = n_O.normalized();
  if (mu == 0.0) return n;  // frictionless: the normal only
  Eigen::Matrix3Xd F(3, num_edges);
  for (int i = 0; i < num_edges; ++i) {
    // f_i = n + mu (cos phi_i t1 + sin phi_i t2), phi_i = 2 pi i / m
    const double phi = 2.0 * M_PI * i / num_edges;
    F.col(i) = n + mu * (std::cos(phi) * T.col(0) + std::sin(phi) * T.col(1));
  }
  return F;
}

Wrench6Set contactEdgeWrenches(const GraspContact& contact, const Eigen::Vector3d& p_OCog,
                               double max_radius_m, int num_edges) {
  checkMaxRadius(max_radius_m);
  if (!contact.p_O.allFinite() || !p_OCog.allFinite()) {
    throw std::invalid_argument("grasp wrenches: contact point p_O = " + vecStr(contact.p_O) +
                                " and COG " + vecStr(p_OCog) + " must be finite");
  }
  const Eigen::Matrix3Xd F = frictionPyramidEdges(contact.n_O, contact.mu, num_edges, contact.t1_O);
  const Eigen::Vector3d r = contact.p_O - p_OCog;
  Wrench6Set W(6, F.cols());
  for (Eigen::Index i = 0; i < F.cols(); ++i) {
    // w_i = (f_i, (p - c) x f_i / rho)
    W.col(i).head<3>() = F.col(i);
    W.col(i).tail<3>() = r.cross(Eigen::Vector3d(F.col(i))) / max_radius_m;
  }
  return W;
}

Wrench6Set graspEdgeWrenches(const std::vector<GraspContact>& contacts,
                             const Eigen::Vector3d& p_OCog, double max_radius_m, int num_edges) {
  checkMaxRadius(max_radius_m);
  std::vector<Wrench6Set> parts;
  Eigen::Index total = 0;
  for (const GraspContact& c : contacts) {
    parts.push_back(contactEdgeWrenches(c, p_OCog, max_radius_m, num_edges));
    total += parts.back().cols();
  }
  Wrench6Set W(6, total);
  Eigen::Index col = 0;
  for (const Wrench6Set& P : parts) {
    W.middleCols(col, P.cols()) = P;
    col += P.cols();
  }
  return W;
}

}  // namespace handsim
