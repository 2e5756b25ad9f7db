#include "contact/tactile_pad.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace handsim {

void validatePad(const TactilePad& p) {
  const std::string where = "tactile pad '" + p.name + "'";
  if (p.name.empty()) throw std::invalid_argument("tactile pad on link '" + p.link + "': name must not be empty");
  if (p.link.empty()) throw std::invalid_argument(where + ": link must not be empty");
  for (double x : {p.size_u_m, p.size_v_m, p.pitch_m, p.depth_m})
    if (!(x > 0) || !std::isfinite(x)) throw std::invalid_argument(where + ": sizes, pitch and depth must be finite and > 0");
  if (SimTK::cross(SimTK::Vec3(p.u_L), SimTK::Vec3(p.v_L)).norm() < 1e-6)
    throw std::invalid_argument(where + ": its u and v axes are parallel");
  const auto [nu, nv] = padGrid(p);
  if (static_cast<double>(nu) * nv > 1e6) throw std::invalid_argument(where + ": more than 1e6 taxels (pitch too small)");
}

std::pair<int, int> padGrid(const TactilePad& p) {
  // n = ceil(size / pitch), at least one cell
  auto n = [&](double size) { return std::max(1, static_cast<int>(std::ceil(size / p.pitch_m - 1e-9))); };
  return {n(p.size_u_m), n(p.size_v_m)};
}

namespace {

// Bilinear split of a point (u, v) among the taxel centres (i + 1/2) cu, (j + 1/2) cv:
// calls add(i, j, w) for the (up to) four cells, Σ w = 1, Σ w c_ij = (u, v) inside the
// centres' hull (clamped to the border centres outside it).
template <class F>
void bilinear(double u, double v, int nu, int nv, double cu, double cv, F&& add) {
  auto axis = [](double x, int n, double c, int& i0, double& t) {
    const double s = std::clamp(x / c - 0.5, 0.0, static_cast<double>(n - 1));
    i0 = std::min(static_cast<int>(std::floor(s)), std::max(n - 2, 0));
    t = n > 1 ? s - i0 : 0.0;
  };
  int i0, j0;
  double tu, tv;
  axis(u, nu, cu, i0, tu);
  axis(v, nv, cv, j0, tv);
  for (int di = 0; di < 2; ++di)
    for (int dj = 0; dj < 2; ++dj) {
      const double w = (di ? tu : 1 - tu) * (dj ? tv : 1 - tv);
      if (w > 0) add(std::min(i0 + di, nu - 1), std::min(j0 + dj, nv - 1), w);
    }
}

}  // namespace

TactileReading readPad(const TactilePad& pad, const SimTK::Transform& X_WL, const std::vector<ContactReport>& reports,
                       const std::vector<std::string>& point_link, double threshold_N) {
  validatePad(pad);
  if (point_link.size() != reports.size()) throw std::invalid_argument("tactile pad '" + pad.name + "': one link per report expected");
  TactileReading r;
  std::tie(r.n_u, r.n_v) = padGrid(pad);
  r.fn_N.assign(static_cast<size_t>(r.n_u * r.n_v), 0.0);
  r.shear_N.assign(r.fn_N.size(), SimTK::Vec2(0));
  const double cu = pad.size_u_m / r.n_u, cv = pad.size_v_m / r.n_v;
  // orthonormal pad frame: u, v' = v − (v·u) u normalised, n = u × v'
  const SimTK::Vec3 u = SimTK::Vec3(pad.u_L), v = (SimTK::Vec3(pad.v_L) - SimTK::dot(SimTK::Vec3(pad.v_L), u) * u).normalize();
  const SimTK::Vec3 n = SimTK::cross(u, v);
  SimTK::Vec2 moment(0);
  for (size_t k = 0; k < reports.size(); ++k) {
    const ContactReport& c = reports[k];
    if (!c.active || point_link[k] != pad.link) continue;
    // pad coordinates of the contact point: d = X_LW p − o
    const SimTK::Vec3 d = ~X_WL * c.p_WContact - pad.o_L;
    const double pu = SimTK::dot(d, u), pv = SimTK::dot(d, v);
    if (pu < 0 || pu > pad.size_u_m || pv < 0 || pv > pad.size_v_m || std::abs(SimTK::dot(d, n)) > pad.depth_m) continue;
    const SimTK::Vec3 Ft_L = ~X_WL.R() * c.tangential_force_W;
    const SimTK::Vec2 shear(SimTK::dot(Ft_L, u), SimTK::dot(Ft_L, v));
    bilinear(pu, pv, r.n_u, r.n_v, cu, cv, [&](int i, int j, double w) {
      const size_t t = static_cast<size_t>(i * r.n_v + j);
      r.fn_N[t] += w * c.normal_force_N;
      r.shear_N[t] += w * shear;
    });
    r.total_fn_N += c.normal_force_N;
  }
  // centre of pressure Σ f_t c_t / Σ f_t; area: taxels above the threshold
  for (int i = 0; i < r.n_u; ++i)
    for (int j = 0; j < r.n_v; ++j) {
      const double f = r.fn_N[static_cast<size_t>(i * r.n_v + j)];
      moment += f * SimTK::Vec2((i + 0.5) * cu, (j + 0.5) * cv);
      if (f > threshold_N) r.contact_area_m2 += cu * cv;
    }
  if (r.total_fn_N != 0) r.cop_uv_m = moment / r.total_fn_N;
  return r;
}

}  // namespace handsim
