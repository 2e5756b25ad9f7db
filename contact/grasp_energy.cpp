#include "contact/grasp_energy.h"

#include <stdexcept>

namespace handsim {
namespace {

Eigen::Vector3d toEigen(const SimTK::Vec3& v) { return {v[0], v[1], v[2]}; }

}  // namespace

VirtualContactMeasure measureVirtualContact(const ContactObjectSpec& object,
                                            const VirtualContact& contact) {
  return measureVirtualContact(surfaceQuery(object, contact.p_O), contact);
}

VirtualContactMeasure measureVirtualContact(const SurfaceQuery& q, const VirtualContact& contact) {
  VirtualContactMeasure m;
  m.signed_distance_mm = 1e3 * q.signed_distance_m;
  m.n_O = q.n_O;
  m.cos_angle = -SimTK::dot(contact.n_link_O, q.n_O);
  return m;
}

double contactEnergy_mm(const ContactObjectSpec& object, const std::vector<VirtualContact>& contacts) {
  if (contacts.empty()) throw std::invalid_argument("contactEnergy_mm: no virtual contacts");
  double sum_mm = 0;
  for (const VirtualContact& c : contacts) {
    const VirtualContactMeasure m = measureVirtualContact(object, c);
    sum_mm += std::fabs(m.signed_distance_mm) + kContactEnergyNormalWeight_mm * (1.0 - m.cos_angle);
  }
  return sum_mm / static_cast<double>(contacts.size());
}

double potentialQualityScale(double distance_mm, double cos_angle) {
  const double d_mm = std::fabs(distance_mm);
  if (!(d_mm <= kPotentialQualityRange_mm)) return 0.0;  // also NaN
  if (!(cos_angle >= std::cos(kPotentialQualityMaxAngle_rad))) return 0.0;
  return std::cos(M_PI * d_mm / kPotentialQualityRange_mm) + 1.0;
}

PotentialQualityResult potentialQualityEnergy(const ContactObjectSpec& object,
                                              const std::vector<VirtualContact>& contacts,
                                              const PotentialQualityOptions& options) {
  if (!(options.mu >= 0) || !std::isfinite(options.mu))
    throw std::invalid_argument("potentialQualityEnergy: mu must be finite and >= 0");
  if (options.num_edges < 3) throw std::invalid_argument("potentialQualityEnergy: num_edges must be >= 3");
  const SimTK::Vec3 p_OCog = objectCenterOfMass(object);  // throws for a half-space
  const double rho_m = objectMaxRadius(object);
  std::vector<VirtualContactMeasure> measures;
  measures.reserve(contacts.size());
  for (const VirtualContact& c : contacts) measures.push_back(measureVirtualContact(object, c));
  return potentialQualityEnergy(contacts, measures, p_OCog, rho_m, options);
}

PotentialQualityResult potentialQualityEnergy(const std::vector<VirtualContact>& contacts,
                                              const std::vector<VirtualContactMeasure>& measures,
                                              const SimTK::Vec3& p_OCog_in, double rho_m,
                                              const PotentialQualityOptions& options) {
  if (!(options.mu >= 0) || !std::isfinite(options.mu))
    throw std::invalid_argument("potentialQualityEnergy: mu must be finite and >= 0");
  if (options.num_edges < 3) throw std::invalid_argument("potentialQualityEnergy: num_edges must be >= 3");
  if (measures.size() != contacts.size())
    throw std::invalid_argument("potentialQualityEnergy: one measure per contact expected");
  const Eigen::Vector3d p_OCog = toEigen(p_OCog_in);

  PotentialQualityResult r;
  r.scales.reserve(contacts.size());
  std::vector<Wrench6Set> blocks;
  long columns = 0;
  for (size_t i = 0; i < contacts.size(); ++i) {
    const VirtualContact& c = contacts[i];
    const VirtualContactMeasure& m = measures[i];
    const double f = potentialQualityScale(m.signed_distance_mm, m.cos_angle);
    r.scales.push_back(f);
    if (f > kPotentialQualityValidScale) ++r.valid_contacts;
    if (f <= 0) continue;
    ++r.used_contacts;
    GraspContact g;
    g.p_O = toEigen(c.p_O);
    g.n_O = toEigen(c.n_link_O);
    g.mu = options.mu;
    blocks.push_back(f * contactEdgeWrenches(g, p_OCog, rho_m, options.num_edges));
    columns += blocks.back().cols();
  }
  if (r.valid_contacts < kPotentialQualityMinContacts) {
    r.energy = 1.0;
    return r;
  }
  Wrench6Set w(6, columns);
  long at = 0;
  for (const Wrench6Set& b : blocks) {
    w.middleCols(at, b.cols()) = b;
    at += b.cols();
  }
  if (options.energy_only) {
    // a trial normal c with c·w >= 0 for every wrench: the origin is not interior
    const Wrench6 mean = w.rowwise().sum();
    auto halfSpace = [&w](const Wrench6& c) { return (c.transpose() * w).minCoeff() >= 0; };
    bool outside = mean.squaredNorm() > 0 && halfSpace(mean);
    for (int k = 0; k < 6 && !outside; ++k)
      outside = (w.row(k).array() >= 0).all() || (w.row(k).array() <= 0).all();
    // else the nearest-point search: exact up to kNotForceClosureProofTolerance
    outside = outside || provesNotForceClosure(w);
    if (outside) {
      r.quality.num_wrenches = static_cast<int>(columns);
      r.energy = -r.quality.epsilon;
      return r;
    }
  }
  GwsMeasures gws;
  gws.volume = false;
  r.quality = computeGwsQuality(w, gws);
  r.energy = -r.quality.epsilon;
  return r;
}

}  // namespace handsim
