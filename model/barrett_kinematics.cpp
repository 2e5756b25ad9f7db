#include "model/barrett_kinematics.h"

#include <cmath>
#include <sstream>

#include "model/planar_kinematics.h"

namespace handsim {

const char* barrettFingerName(BarrettFinger f) {
  switch (f) {
    case BarrettFinger::F1: return "F1";
    case BarrettFinger::F2: return "F2";
    case BarrettFinger::F3: return "F3";
  }
  return "?";
}

namespace {

double yawOf(const BarrettGeometry&, BarrettFinger f, double s) {
  switch (f) {
    case BarrettFinger::F1: return -s;
    case BarrettFinger::F2: return s;
    case BarrettFinger::F3: return M_PI;
  }
  return 0;
}

Eigen::Matrix3d rotZ(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

bool inRange(double v, double lo, double hi, double tol) { return v >= lo - tol && v <= hi + tol; }

std::string deg(double rad) {
  std::ostringstream os;
  os.precision(6);
  os << rad * 180 / M_PI << "°";
  return os.str();
}

// Candidate spreads whose finger plane contains the target: azimuth a and a+π
// (the tip's in-plane radius may be negative when the finger curls past 90°).
struct PlaneCoords {
  double spread;
  double r, z;  // in-plane radius along y_K and height along z_K
};

int spreadCandidates(const BarrettGeometry& g, BarrettFinger f, const Eigen::Vector3d& p_H,
                     double fixed_spread, PlaneCoords out[2], std::string& reason) {
  const Eigen::Vector3d d = p_H - barrettFingerOrigin(g, f);
  if (f == BarrettFinger::F3) {
    // F3: Rz(π): y_K = -y_H, x_K = -x_H; the plane is x_H = 0.
    if (std::abs(d.x()) > 1e-12) {
      reason = "target is not in F3's plane (x = " + std::to_string(d.x()) + " m, F3 has no spread)";
      return 0;
    }
    out[0] = {0, -d.y(), d.z()};
    return 1;
  }
  const double sigma = f == BarrettFinger::F1 ? -1 : 1;
  // d_xy = Rz(σ s) (0, r): x = -r sin(σ s), y = r cos(σ s)
  int n = 0;
  const double planar = std::hypot(d.x(), d.y());
  if (fixed_spread >= 0) {
    const double a = sigma * fixed_spread;
    const double r = -d.x() * std::sin(a) + d.y() * std::cos(a);
    const double off = d.x() * std::cos(a) + d.y() * std::sin(a);
    if (std::abs(off) > 1e-12) {
      reason = "target is off the finger plane at the imposed spread " + deg(fixed_spread);
      return 0;
    }
    out[n++] = {fixed_spread, r, d.z()};
    return n;
  }
  if (planar < 1e-15) {
    out[n++] = {0, 0, d.z()};  // on the spread axis: any spread; choose 0
    return n;
  }
  const double a = std::atan2(-d.x(), d.y());  // r > 0 branch
  for (double cand : {a, a + M_PI, a - M_PI}) {
    const double s = sigma * cand;
    if (!inRange(s, 0, g.spread_max_rad, 1e-12)) continue;
    const double r = (cand == a) ? planar : -planar;
    out[n++] = {std::min(std::max(s, 0.0), g.spread_max_rad), r, d.z()};
    if (n == 2) break;
  }
  if (n == 0) reason = "no spread in [0, " + deg(g.spread_max_rad) + "] puts the finger plane through the target";
  return n;
}

}  // namespace

Eigen::Vector3d barrettTipInFinger(const BarrettGeometry& g, double th2, double th3) {
  const double a = th2 + g.phi2_rad, b = a + th3 + g.phi3_rad;
  return {0, g.l1_m + g.l2_m * std::cos(a) + g.l3_m * std::cos(b), g.l2_m * std::sin(a) + g.l3_m * std::sin(b)};
}

Eigen::Matrix3d barrettFingerRotation(const BarrettGeometry& g, BarrettFinger f, double s) {
  return rotZ(yawOf(g, f, s));
}

Eigen::Vector3d barrettFingerOrigin(const BarrettGeometry& g, BarrettFinger f) {
  switch (f) {
    case BarrettFinger::F1: return {g.finger_offset_x_m, 0, 0};
    case BarrettFinger::F2: return {-g.finger_offset_x_m, 0, 0};
    case BarrettFinger::F3: return {0, 0, 0};
  }
  return {0, 0, 0};
}

Eigen::Vector3d barrettTipInHand(const BarrettGeometry& g, BarrettFinger f, double s, double th2, double th3) {
  // p_H = o_k + Rz(ψ + σ s) p_K
  return barrettFingerOrigin(g, f) + barrettFingerRotation(g, f, s) * barrettTipInFinger(g, th2, th3);
}

namespace {

BarrettIkResult solvePlanar(const BarrettGeometry& g, BarrettFinger f, const Eigen::Vector3d& p_H,
                            double fixed_spread, bool coupled, double coupling_tol, int only_branch) {
  BarrettIkResult res;
  PlaneCoords cands[2];
  const int nc = spreadCandidates(g, f, p_H, fixed_spread, cands, res.reason);
  const PlanarFingerGeometry pg{g.l2_m, g.l3_m};
  // Keep the most informative reason: off-path (in range) > out of range > workspace.
  std::string why;
  int why_rank = 0;
  auto explain = [&](int rank, const std::string& text) {
    if (rank >= why_rank) {
      why_rank = rank;
      why = text;
    }
  };
  double best_residual = INFINITY;
  for (int c = 0; c < nc; ++c) {
    for (int branch : {1, -1}) {
      if (only_branch != 0 && branch != only_branch) continue;
      // planar 2-link in (r - l1, z): angles θk2, θk3
      const PlanarIkResult ik = planarIk(pg, {cands[c].r - g.l1_m, cands[c].z}, branch);
      if (!ik.reachable) {
        explain(1, ik.reason);
        continue;
      }
      const double th2 = std::remainder(ik.q_rad[0] - g.phi2_rad, 2 * M_PI);
      const double th3 = std::remainder(ik.q_rad[1] - g.phi3_rad, 2 * M_PI);
      if (!inRange(th2, 0, g.proximal_max_rad, 1e-12) || !inRange(th3, 0, g.distal_max_rad, 1e-12)) {
        explain(2, "joint solution (proximal " + deg(th2) + ", distal " + deg(th3) + ") is outside the ranges [0, " +
                       deg(g.proximal_max_rad) + "], [0, " + deg(g.distal_max_rad) + "]");
        continue;
      }
      const double residual = std::abs(th3 - g.coupling * th2);
      if (coupled && residual > coupling_tol) {
        if (residual < best_residual) {
          best_residual = residual;
          explain(3, "target is off the coupled fingertip path (distal - proximal/3 = " +
                         deg(th3 - g.coupling * th2) + ")");
        }
        continue;
      }
      res.reachable = true;
      res.spread_rad = cands[c].spread;
      res.proximal_rad = th2;
      res.distal_rad = th3;
      res.motor_rad = barrettProximalToMotor(g, th2);
      res.spread_motor_rad = g.spread_ratio * res.spread_rad;
      res.reason.clear();
      return res;
    }
  }
  if (res.reason.empty()) res.reason = why.empty() ? "unreachable" : why;
  return res;
}

}  // namespace

BarrettIkResult barrettIkCoupled(const BarrettGeometry& g, BarrettFinger f, const Eigen::Vector3d& p_H,
                                 double coupling_tol, double fixed_spread) {
  return solvePlanar(g, f, p_H, fixed_spread, true, coupling_tol, 0);
}

BarrettIkResult barrettIkUncoupled(const BarrettGeometry& g, BarrettFinger f, const Eigen::Vector3d& p_H,
                                   int branch, double fixed_spread) {
  return solvePlanar(g, f, p_H, fixed_spread, false, 0, branch);
}

double barrettProximalToMotor(const BarrettGeometry& g, double q) { return g.proximal_ratio * q; }
double barrettMotorToProximal(const BarrettGeometry& g, double m) { return m / g.proximal_ratio; }
double barrettDistalToMotor(const BarrettGeometry& g, double q) { return g.distal_ratio * q; }
double barrettMotorToDistal(const BarrettGeometry& g, double m) { return m / g.distal_ratio; }

}  // namespace handsim
