#include "contact/spring_damper.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace handsim {

NormalForceLawKind normalForceLawFromName(const std::string& name) {
  if (name == "linear" || name == "spring_damper") return NormalForceLawKind::LinearSpringDamper;
  if (name == "hunt_crossley") return NormalForceLawKind::HuntCrossley;
  throw std::invalid_argument("unknown normal force law '" + name +
                              "' (expected linear|spring_damper|hunt_crossley)");
}

void validateLaw(const NormalForceLaw& law) {
  if (!(law.hc_exponent > 0))
    throw std::invalid_argument("normal force law: hc_exponent must be > 0, got " +
                                std::to_string(law.hc_exponent));
  if (!(law.hc_dissipation_s_per_m >= 0))
    throw std::invalid_argument("normal force law: hc_dissipation_s_per_m must be >= 0, got " +
                                std::to_string(law.hc_dissipation_s_per_m));
}

double linearSpringDamperForce(double Ke, double Be, double delta, double delta_dot, bool clamp) {
  // λ = 1 if δ > 0 (eq. 12)
  if (delta <= 0) return 0;
  // Fe = Ke δ + Be δ̇ (eq. 11)
  const double F = Ke * delta + Be * delta_dot;
  return clamp ? std::max(F, 0.0) : F;
}

double huntCrossleyForce(double Ke, double n, double c, double delta, double delta_dot) {
  if (delta <= 0) return 0;
  // F = Ke δⁿ (1 + 3/2 c δ̇)
  const double F = Ke * std::pow(delta, n) * (1 + 1.5 * c * delta_dot);
  return std::max(F, 0.0);
}

double normalForceInContact(const NormalForceLaw& law, double Ke, double Be, double delta, double delta_dot) {
  if (law.kind == NormalForceLawKind::HuntCrossley)
    return huntCrossleyForce(Ke, law.hc_exponent, law.hc_dissipation_s_per_m, delta, delta_dot);
  // Fe = Ke δ + Be δ̇ (eq. 11 with λ = 1)
  const double F = Ke * delta + Be * delta_dot;
  return law.clamp_nonnegative ? std::max(F, 0.0) : F;
}

double normalForce(const NormalForceLaw& law, double Ke, double Be, double delta, double delta_dot) {
  // λ = 1 iff δ > 0 (eq. 12)
  return delta > 0 ? normalForceInContact(law, Ke, Be, delta, delta_dot) : 0;
}

double elasticNormalForce(const NormalForceLaw& law, double Ke, double delta) {
  if (delta <= 0) return 0;
  if (law.kind == NormalForceLawKind::HuntCrossley) return Ke * std::pow(delta, law.hc_exponent);
  return Ke * delta;
}

double elasticEnergy(const NormalForceLaw& law, double Ke, double delta) {
  if (delta <= 0) return 0;
  if (law.kind == NormalForceLawKind::HuntCrossley)
    return Ke * std::pow(delta, law.hc_exponent + 1) / (law.hc_exponent + 1);
  return 0.5 * Ke * delta * delta;
}

SimTK::Vec3 regularizedCoulombFriction(double mu_s, double mu_d, double Fn, const SimTK::Vec3& v_t,
                                       double v_tr) {
  const double speed = v_t.norm();
  if (Fn <= 0 || speed == 0 || v_tr <= 0) return SimTK::Vec3(0);
  // r = |v_t| / v_tr; μ = min(r,1) (μd + 2(μs-μd)/(1+r²))
  const double r = speed / v_tr;
  const double mu = std::min(r, 1.0) * (mu_d + 2 * (mu_s - mu_d) / (1 + r * r));
  // F_t = -μ Fn v̂_t
  return -(mu * Fn / speed) * v_t;
}

}  // namespace handsim
