#include "model/telemanipulation.h"
#include "model/units.h"

#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace handsim {

namespace {

constexpr double kScanStep_rad = 0.5 * kDeg;   // coarse scan of the path for the nearest-point bracket
constexpr double kEndTol_rad = 1e-9;           // a projection this close to θF2 = 0 / max is a path end
constexpr int kGaussNewtonIterations = 50;
constexpr double kGaussNewtonStepTol_m = 1e-15;

std::string fmtMm(double m) {
  std::ostringstream os;
  os.precision(4);
  os << m * 1e3 << " mm";
  return os.str();
}

double wrapToPi(double a) { return std::remainder(a, 2 * M_PI); }

constexpr int kNewtonPolishIterations = 3;

// First (order 1) or second (order 2) derivative of the coupled path (y_K, z_K) w.r.t. θF2:
// a = θ + φ2, b = a + cθ + φ3, P = (l1 + l2 cos a + l3 cos b, l2 sin a + l3 sin b)
Eigen::Vector2d pathDerivative(const BarrettGeometry& g, double th, int order) {
  const double a = th + g.phi2_rad, k = 1 + g.coupling, b = a + g.coupling * th + g.phi3_rad;
  if (order == 1) return {-g.l2_m * std::sin(a) - g.l3_m * k * std::sin(b), g.l2_m * std::cos(a) + g.l3_m * k * std::cos(b)};
  return {-g.l2_m * std::cos(a) - g.l3_m * k * k * std::cos(b), -g.l2_m * std::sin(a) - g.l3_m * k * k * std::sin(b)};
}

}  // namespace

Eigen::Vector2d barrettPathPoint(const BarrettGeometry& g, double proximal_rad) {
  const Eigen::Vector3d p = barrettTipInFinger(g, proximal_rad, g.coupling * proximal_rad);
  return {p.y(), p.z()};
}

BarrettPathCircle fitBarrettPathCircle(const BarrettGeometry& g, int samples) {
  if (samples < 3) throw std::invalid_argument("fitBarrettPathCircle: samples = " + std::to_string(samples) + ", expected >= 3");
  Eigen::MatrixX2d P(samples, 2);
  for (int i = 0; i < samples; ++i) P.row(i) = barrettPathPoint(g, g.proximal_max_rad * i / (samples - 1)).transpose();
  // Kåsa: [2y 2z 1] (a b c)ᵀ = y² + z², R² = c + a² + b²
  Eigen::MatrixXd A(samples, 3);
  A << 2 * P.col(0), 2 * P.col(1), Eigen::VectorXd::Ones(samples);
  const Eigen::VectorXd rhs = P.rowwise().squaredNorm();
  const Eigen::Vector3d abc = A.colPivHouseholderQr().solve(rhs);
  Eigen::Vector3d x(abc[0], abc[1], std::sqrt(abc[2] + abc[0] * abc[0] + abc[1] * abc[1]));
  // Gauss-Newton on r_i = |p_i - c| - R, J_i = (-(p_i - c)ᵀ / |p_i - c|, -1)
  Eigen::VectorXd r(samples);
  Eigen::MatrixXd J(samples, 3);
  for (int it = 0; it < kGaussNewtonIterations; ++it) {
    for (int i = 0; i < samples; ++i) {
      const Eigen::Vector2d d = P.row(i).transpose() - x.head<2>();
      const double n = d.norm();
      r[i] = n - x[2];
      J.row(i) << -d.x() / n, -d.y() / n, -1;
    }
    const Eigen::Vector3d dx = J.colPivHouseholderQr().solve(-r);
    x += dx;
    if (dx.norm() < kGaussNewtonStepTol_m) break;
  }
  BarrettPathCircle c;
  c.center_K_m = x.head<2>();
  c.radius_m = x[2];
  const auto polar = [&](const Eigen::Vector2d& p) { return std::atan2(p.y() - c.center_K_m.y(), p.x() - c.center_K_m.x()); };
  c.phi_start_rad = polar(P.row(0).transpose());
  // unwrap through the path's midpoint so phi_end follows the path's direction
  const double mid = c.phi_start_rad + wrapToPi(polar(P.row(samples / 2).transpose()) - c.phi_start_rad);
  c.phi_end_rad = mid + wrapToPi(polar(P.row(samples - 1).transpose()) - mid);
  return c;
}

double circleRadialError(const BarrettPathCircle& c, const Eigen::Vector2d& p) {
  return (p - c.center_K_m).norm() - c.radius_m;
}

PathProjection projectOntoBarrettPath(const BarrettGeometry& g, const Eigen::Vector2d& p) {
  if (!p.allFinite()) throw std::invalid_argument("projectOntoBarrettPath: the point is not finite");
  const double hi = g.proximal_max_rad;
  const auto d2 = [&](double th) { return (barrettPathPoint(g, th) - p).squaredNorm(); };
  // coarse scan for the bracket of the global minimum of |path(θ) - p|²
  const int n = std::max(2, static_cast<int>(std::ceil(hi / kScanStep_rad)));
  int best = 0;
  double best_d2 = INFINITY;
  for (int i = 0; i <= n; ++i) {
    const double v = d2(hi * i / n);
    if (v < best_d2) {
      best_d2 = v;
      best = i;
    }
  }
  const double lo_b = hi * std::max(0, best - 1) / n, hi_b = hi * std::min(n, best + 1) / n;
  // Brent minimisation [Brent1973] in the bracket
  const auto m = boost::math::tools::brent_find_minima(d2, lo_b, hi_b, std::numeric_limits<double>::digits);
  double th = m.first;
  // Newton polish on d/dθ ½|P - p|² = (P - p)·P' (Brent resolves θ only to ~sqrt(eps))
  for (int it = 0; it < kNewtonPolishIterations; ++it) {
    const Eigen::Vector2d e = barrettPathPoint(g, th) - p;
    const Eigen::Vector2d d1 = pathDerivative(g, th, 1), dd = pathDerivative(g, th, 2);
    const double curv = d1.squaredNorm() + e.dot(dd);
    if (!(curv > 0)) break;
    const double next = th - e.dot(d1) / curv;
    if (next < lo_b || next > hi_b || !(d2(next) <= d2(th))) break;
    th = next;
  }
  if (d2(0) <= d2(th)) th = 0;
  if (d2(hi) <= std::min(m.second, d2(th))) th = hi;
  PathProjection out;
  out.proximal_rad = th;
  out.p_K_m = barrettPathPoint(g, th);
  out.distance_m = (out.p_K_m - p).norm();
  out.at_end = th <= kEndTol_rad || th >= hi - kEndTol_rad;
  return out;
}

CircleProjection projectVerticallyOntoCircle(const BarrettPathCircle& c, double y) {
  CircleProjection out;
  // usable arc: polar angles of the path within [0, π], where y = yc + R cos φ is monotonic
  const double a = std::min(c.phi_start_rad, c.phi_end_rad), b = std::max(c.phi_start_rad, c.phi_end_rad);
  const double lo = std::max(a, 0.0), hi = std::min(b, M_PI);
  const double u = (y - c.center_K_m.x()) / c.radius_m;
  double phi = std::acos(std::clamp(u, -1.0, 1.0));
  if (!std::isfinite(y) || phi < lo || phi > hi || std::abs(u) > 1) out.clamped = true;
  phi = std::isfinite(y) ? std::clamp(phi, lo, hi) : lo;
  // p = c + R (cos φ, sin φ)
  out.p_K_m = c.center_K_m + c.radius_m * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  return out;
}

double barrettOpenLength(const BarrettGeometry& g) { return barrettPathPoint(g, 0).x(); }

double workspaceScale(const BarrettGeometry& g, const HumanFingerParams& p) {
  return barrettOpenLength(g) / humanFingerOpenLength(p);
}

HumanFinger humanFingerFor(BarrettFinger f) {
  switch (f) {
    case BarrettFinger::F1: return HumanFinger::Index;
    case BarrettFinger::F2: return HumanFinger::Ring;
    case BarrettFinger::F3: return HumanFinger::Thumb;
  }
  return HumanFinger::Index;
}

double barrettSpreadFromAbductions(double index_a, double middle_a, double ring_a) {
  // s = ½ ((θ2a - θ3a) + (θ3a - θ4a))
  return 0.5 * ((index_a - middle_a) + (middle_a - ring_a));
}

double mapFingertipForce(double tau_Nm, double arm_m, double scale) {
  if (!std::isfinite(tau_Nm)) throw std::invalid_argument("mapFingertipForce: distal_torque_Nm is not finite");
  if (!std::isfinite(scale)) throw std::invalid_argument("mapFingertipForce: display_scale is not finite");
  if (!(arm_m > 0) || !std::isfinite(arm_m))
    throw std::invalid_argument("mapFingertipForce: moment_arm_m = " + std::to_string(arm_m) + ", expected > 0");
  // F = g_f τ / l
  return scale * tau_Nm / arm_m;
}

Telemanipulation makeTelemanipulation(const BarrettGeometry& g, const HumanHandParams& human,
                                      const TelemanipulationOptions& options) {
  return {g, human, options, fitBarrettPathCircle(g, options.circle_samples)};
}

std::vector<std::string> humanFrameColumns() {
  std::vector<std::string> cols;
  for (int k = 0; k < kHumanFingerCount; ++k)
    for (const char* j : {"metacarpal", "proximal", "distal", "abduction"})
      cols.push_back(std::string(humanFingerName(static_cast<HumanFinger>(k))) + "_" + j + "_deg");
  return cols;
}

HumanHandFrame humanFrameFromDegrees(const std::array<double, 4 * kHumanFingerCount>& v) {
  HumanHandFrame f;
  for (int k = 0; k < kHumanFingerCount; ++k)
    f.fingers[k] = {v[4 * k] * kDeg, v[4 * k + 1] * kDeg, v[4 * k + 2] * kDeg, v[4 * k + 3] * kDeg};
  return f;
}

bool TeleopMapping::flagged() const {
  if (spread_clamped || !messages.empty()) return true;
  for (const auto& f : fingers)
    if (f.flagged()) return true;
  return false;
}

TeleopMapping mapHumanFrame(const Telemanipulation& t, const HumanHandFrame& frame) {
  const BarrettGeometry& g = t.barrett;
  for (int k = 0; k < kHumanFingerCount; ++k) {
    const HumanFingerAngles& q = frame.fingers[k];
    const double v[4] = {q.metacarpal_rad, q.proximal_rad, q.distal_rad, q.abduction_rad};
    const char* names[4] = {"metacarpal", "proximal", "distal", "abduction"};
    for (int j = 0; j < 4; ++j)
      if (!std::isfinite(v[j]))
        throw std::invalid_argument(std::string("mapHumanFrame: ") + humanFingerName(static_cast<HumanFinger>(k)) +
                                    "." + names[j] + " is not finite");
  }
  TeleopMapping out;
  // spread from the abductions (eq. 16), clamped to the Barrett range
  const double s = barrettSpreadFromAbductions(frame.finger(HumanFinger::Index).abduction_rad,
                                               frame.finger(HumanFinger::Middle).abduction_rad,
                                               frame.finger(HumanFinger::Ring).abduction_rad);
  out.spread_rad = std::clamp(s, 0.0, g.spread_max_rad);
  out.spread_clamped = out.spread_rad != s;
  if (out.spread_clamped)
    out.messages.push_back("spread " + std::to_string(s / kDeg) + "° clamped to [0, " +
                           std::to_string(g.spread_max_rad / kDeg) + "°]");
  out.spread_motor_rad = g.spread_ratio * out.spread_rad;
  for (const std::string& m :
       humanRangeViolations(t.human.finger(HumanFinger::Middle), HumanFinger::Middle, frame.finger(HumanFinger::Middle)))
    out.messages.push_back(m);

  for (BarrettFinger bf : {BarrettFinger::F1, BarrettFinger::F2, BarrettFinger::F3}) {
    BarrettFingerCommand& c = out.fingers[static_cast<int>(bf)];
    c.finger = bf;
    c.source = humanFingerFor(bf);
    const HumanFingerParams& hp = t.human.finger(c.source);
    const HumanFingerAngles& q = frame.finger(c.source);
    c.messages = humanRangeViolations(hp, c.source, q);
    c.human_out_of_range = !c.messages.empty();
    // p_K = g_k (s, h)
    c.p_KScaled_m = workspaceScale(g, hp) * humanFingertipInPlane(hp, q);
    Eigen::Vector2d to_project = c.p_KScaled_m;
    if (t.options.projection == PathProjectionMethod::kCircleVertical) {
      const CircleProjection cp = projectVerticallyOntoCircle(t.circle, c.p_KScaled_m.x());
      c.p_KCircle_m = cp.p_K_m;
      c.circle_clamped = cp.clamped;
      if (cp.clamped) c.messages.push_back("y_K = " + fmtMm(c.p_KScaled_m.x()) + " is beyond the usable circle arc");
      to_project = cp.p_K_m;
    }
    const PathProjection pp = projectOntoBarrettPath(g, to_project);
    if (t.options.projection == PathProjectionMethod::kExactNearest) c.p_KCircle_m = pp.p_K_m;
    c.p_KTarget_m = pp.p_K_m;
    c.projection_distance_m = (pp.p_K_m - c.p_KScaled_m).norm();
    c.projection_at_end = pp.at_end;
    if (pp.at_end)
      c.messages.push_back(std::string("target clamped to the ") + (pp.proximal_rad < 1e-3 ? "open" : "closed") +
                           " end of the fingertip path");
    c.spread_rad = bf == BarrettFinger::F3 ? 0 : out.spread_rad;
    c.p_HTarget_m = barrettTipInHand(g, bf, c.spread_rad, pp.proximal_rad, g.coupling * pp.proximal_rad);
    // IK of the projected point
    const BarrettIkResult ik =
        barrettIkCoupled(g, bf, c.p_HTarget_m, t.options.ik_tolerance_rad, bf == BarrettFinger::F3 ? -1 : c.spread_rad);
    if (ik.reachable && std::abs(ik.proximal_rad - pp.proximal_rad) <= t.options.ik_tolerance_rad) {
      c.proximal_rad = std::clamp(ik.proximal_rad, 0.0, g.proximal_max_rad);  // IK returns -1e-16 at the open end
      c.distal_rad = std::clamp(ik.distal_rad, 0.0, g.distal_max_rad);
      c.motor_rad = ik.motor_rad;
    } else {
      c.ik_mismatch = true;
      c.messages.push_back("barrettIkCoupled disagreed with the projection: " +
                           (ik.reachable ? "proximal differs by " + std::to_string(ik.proximal_rad - pp.proximal_rad) + " rad"
                                         : ik.reason));
      c.proximal_rad = pp.proximal_rad;
      c.distal_rad = g.coupling * pp.proximal_rad;
      c.motor_rad = barrettProximalToMotor(g, pp.proximal_rad);
    }
  }
  return out;
}

}  // namespace handsim
