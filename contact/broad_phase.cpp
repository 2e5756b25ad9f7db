#include "contact/broad_phase.h"

#include <libqhullcpp/Qhull.h>
#include <libqhullcpp/QhullError.h>
#include <libqhullcpp/QhullFacet.h>
#include <libqhullcpp/QhullFacetList.h>
#include <libqhullcpp/QhullHyperplane.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace handsim {

namespace {

// κ = min over unit u of max_i n_i·u: the distance from 0 to the boundary of the hull of
// the normals (the support function's minimum over the sphere is the inradius about 0).
double normalCoverKappa(const ConvexMesh& mesh) {
  std::vector<double> coords;
  for (const SimTK::UnitVec3& n : mesh.normals_O) coords.insert(coords.end(), {n[0], n[1], n[2]});
  std::ostringstream messages;
  double kappa = INFINITY;
  try {
    orgQhull::Qhull qhull;
    qhull.setErrorStream(&messages);
    qhull.setOutputStream(&messages);
    qhull.runQhull("", 3, static_cast<int>(mesh.normals_O.size()), coords.data(), "");
    // Qhull: a·x + offset <= 0 inside, |a| = 1: the distance from 0 is −offset
    for (const orgQhull::QhullFacet& f : qhull.facetList()) kappa = std::min(kappa, -f.hyperplane().offset());
  } catch (const orgQhull::QhullError& e) {
    throw std::invalid_argument(mesh.source + ": the hull's normals: " + e.what());
  }
  if (!(kappa > 0)) throw std::invalid_argument(mesh.source + ": the hull's facet normals do not enclose the origin");
  return std::min(kappa, 1.0);
}

// The bound of one convex solid in its own frame P.
template <class G>
SolidBound solidBound(const G& g) {
  SolidBound b;
  switch (g.shape) {
    case ObjectShape::Sphere:
      b.kappa = 1;
      b.rho_m = g.radius_m;
      break;
    case ObjectShape::Box: {
      const SimTK::Vec3& h = g.box_half_extents_m;
      b.kappa = 1 / std::sqrt(3.0);
      b.rho_m = std::max({h[0], h[1], h[2]});
      break;
    }
    case ObjectShape::Cylinder:
      b.kappa = 1 / std::sqrt(2.0);
      b.rho_m = std::max(g.radius_m, g.cylinder_half_length_m);
      break;
    case ObjectShape::ConvexMesh: {
      const ConvexMesh& m = *g.mesh;
      b.c_O = m.centroid_O;
      b.kappa = normalCoverKappa(m);
      b.rho_m = 0;
      // ρ = max_i (d_i − n_i·c)
      for (size_t i = 0; i < m.normals_O.size(); ++i)
        b.rho_m = std::max(b.rho_m, m.offsets_m[i] - SimTK::dot(m.normals_O[i], m.centroid_O));
      break;
    }
    default: break;  // half-space: unbounded
  }
  return b;
}

}  // namespace

ObjectBound objectBound(const ContactObjectSpec& spec) {
  ObjectBound out;
  if (spec.shape != ObjectShape::Union) {
    out.whole = solidBound(spec);
    return out;
  }
  // parts in O: c_K = X_OP c_P (a rigid motion keeps |p − c|)
  SimTK::Vec3 mean(0);
  for (const ContactObjectPart& part : spec.parts) {
    SolidBound b = solidBound(part);
    b.c_O = part.X_OP * b.c_O;
    out.parts.push_back(b);
    mean += b.c_O;
  }
  // the whole: κ_min |p − c_O| − max_K (κ_K |c_K − c_O| + ρ_K)
  out.whole.c_O = mean / static_cast<double>(std::max<size_t>(1, out.parts.size()));
  out.whole.kappa = 1;
  out.whole.rho_m = 0;
  for (const SolidBound& b : out.parts) {
    out.whole.kappa = std::min(out.whole.kappa, b.kappa);
    out.whole.rho_m = std::max(out.whole.rho_m, b.kappa * (b.c_O - out.whole.c_O).norm() + b.rho_m);
  }
  return out;
}

double lowerBound(const SolidBound& b, const SimTK::Vec3& p_O) {
  if (!(b.kappa > 0)) return -INFINITY;
  // κ |p − c| − ρ, each term rounded toward the bound
  constexpr double kSlack = 1e-9;
  return b.kappa * (1 - kSlack) * (p_O - b.c_O).norm() - b.rho_m * (1 + kSlack) - kSlack * 1e-3;
}

SurfaceQuery surfaceQueryPruned(const ContactObjectSpec& spec, const ObjectBound& bound, const SimTK::Vec3& p_O) {
  if (spec.shape != ObjectShape::Union || bound.parts.size() != spec.parts.size()) return surfaceQuery(spec, p_O);
  const size_t n = spec.parts.size();
  // the part with the smallest bound, evaluated: its value bounds the union's from above
  size_t first = 0;
  double first_lb = INFINITY;
  for (size_t k = 0; k < n; ++k)
    if (const double lb = lowerBound(bound.parts[k], p_O); lb < first_lb) first_lb = lb, first = k;
  const SurfaceQuery q_first = partSurfaceQuery(spec.parts[first], ~spec.parts[first].X_OP * p_O);
  // s = min_K s_K in part order (first on ties), skipping parts whose bound exceeds s_first
  SurfaceQuery best;
  best.signed_distance_m = INFINITY;
  bool found = false;
  for (size_t k = 0; k < n; ++k) {
    if (k != first && lowerBound(bound.parts[k], p_O) > q_first.signed_distance_m) continue;
    const ContactObjectPart& part = spec.parts[k];
    const SurfaceQuery q = k == first ? q_first : partSurfaceQuery(part, ~part.X_OP * p_O);
    if (q.signed_distance_m < best.signed_distance_m) {
      best.signed_distance_m = q.signed_distance_m;
      best.n_O = part.X_OP.R() * q.n_O;
      found = true;
    }
  }
  return found ? best : surfaceQuery(spec, p_O);  // all NaN: as the brute force does
}

}  // namespace handsim
