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

// One convex solid's query with its facet groups (a mesh) or its own closed form: the
// same value and normal as solidQuery.
template <class G>
SurfaceQuery solidQueryPruned(const G& g, const FacetClusters& clusters, const SimTK::Vec3& p) {
  if (g.shape != ObjectShape::ConvexMesh || clusters.clusters.empty()) return SurfaceQuery{};
  SurfaceQuery out;
  int plane = 0;
  out.signed_distance_m = meshPlaneDistancePruned(*g.mesh, clusters, p, &plane);
  out.n_O = g.mesh->normals_O[static_cast<size_t>(plane)];
  return out;
}

}  // namespace

FacetClusters facetClusters(const ConvexMesh& mesh) {
  FacetClusters out;
  out.c_O = mesh.centroid_O;
  std::vector<SimTK::Vec3> seeds;
  for (int a = 0; a < 3; ++a)
    for (double sign : {1.0, -1.0}) {
      SimTK::Vec3 e(0);
      e[a] = sign;
      seeds.push_back(e);
    }
  for (double x : {1.0, -1.0})
    for (double y : {1.0, -1.0})
      for (double z : {1.0, -1.0}) seeds.push_back(SimTK::Vec3(x, y, z) / std::sqrt(3.0));
  std::vector<FacetCluster> groups(seeds.size());
  for (size_t i = 0; i < mesh.normals_O.size(); ++i) {
    size_t best = 0;
    for (size_t k = 1; k < seeds.size(); ++k)
      if (SimTK::dot(mesh.normals_O[i], seeds[k]) > SimTK::dot(mesh.normals_O[i], seeds[best])) best = k;
    groups[best].facets.push_back(static_cast<int>(i));
  }
  for (size_t k = 0; k < groups.size(); ++k) {
    FacetCluster& g = groups[k];
    if (g.facets.empty()) continue;
    // axis: the mean normal (the seed if they cancel); α: the widest member; e_max
    SimTK::Vec3 sum(0);
    for (int i : g.facets) sum += SimTK::Vec3(mesh.normals_O[static_cast<size_t>(i)]);
    g.axis = sum.norm() > 1e-9 ? sum / sum.norm() : seeds[k];
    g.cos_half_angle = 1;
    g.e_max_m = -INFINITY;
    for (int i : g.facets) {
      const SimTK::UnitVec3& n = mesh.normals_O[static_cast<size_t>(i)];
      g.cos_half_angle = std::min(g.cos_half_angle, SimTK::dot(n, g.axis));
      g.e_max_m = std::max(g.e_max_m, SimTK::dot(n, out.c_O) - mesh.offsets_m[static_cast<size_t>(i)]);
    }
    // widened by a rounding margin, so the cone holds every member
    g.cos_half_angle = std::max(-1.0, g.cos_half_angle - 1e-12);
    g.sin_half_angle = std::sqrt(std::max(0.0, 1 - g.cos_half_angle * g.cos_half_angle));
    out.clusters.push_back(std::move(g));
  }
  return out;
}

double meshPlaneDistancePruned(const ConvexMesh& mesh, const FacetClusters& fc, const SimTK::Vec3& p_O, int* plane,
                               int* evaluated) {
  if (evaluated) *evaluated = static_cast<int>(mesh.normals_O.size());
  const SimTK::Vec3 v = p_O - fc.c_O;
  const double t = v.norm();
  if (!(t > 0) || !std::isfinite(t) || fc.clusters.empty()) return meshPlaneDistance(mesh, p_O, plane);
  const SimTK::Vec3 u = v / t;
  // UB_j = t cos(max(0, β_j − α_j)) + e_max_j
  std::vector<double> ub(fc.clusters.size());
  size_t first = 0;
  for (size_t j = 0; j < fc.clusters.size(); ++j) {
    const FacetCluster& g = fc.clusters[j];
    const double cb = std::max(-1.0, std::min(1.0, SimTK::dot(u, g.axis)));
    const double sb = std::sqrt(std::max(0.0, 1 - cb * cb));
    const double cos_gap = cb >= g.cos_half_angle ? 1.0 : cb * g.cos_half_angle + sb * g.sin_half_angle;
    ub[j] = t * cos_gap + g.e_max_m;
    if (ub[j] > ub[first]) first = j;
  }
  // s = max_i (n_i·p − d_i) as meshPlaneDistance computes each term; first index on ties
  double s = -INFINITY;
  int best = -1;
  int count = 0;
  auto scan = [&](const FacetCluster& g) {
    count += static_cast<int>(g.facets.size());
    for (int i : g.facets) {
      const double gi = SimTK::dot(mesh.normals_O[static_cast<size_t>(i)], p_O) - mesh.offsets_m[static_cast<size_t>(i)];
      if (gi > s || (gi == s && i < best)) s = gi, best = i;
    }
  };
  scan(fc.clusters[first]);
  // a group is skipped only when its bound is below s by more than the rounding of both
  const double slack = 1e-12 + 1e-9 * (t + std::abs(s));
  for (size_t j = 0; j < fc.clusters.size(); ++j)
    if (j != first && ub[j] >= s - slack) scan(fc.clusters[j]);
  if (best < 0) return meshPlaneDistance(mesh, p_O, plane);
  if (plane) *plane = best;
  if (evaluated) *evaluated = count;
  return s;
}

ObjectBound objectBound(const ContactObjectSpec& spec) {
  ObjectBound out;
  if (spec.shape != ObjectShape::Union) {
    out.whole = solidBound(spec);
    if (spec.shape == ObjectShape::ConvexMesh) out.mesh_clusters = facetClusters(*spec.mesh);
    return out;
  }
  // parts in O: c_K = X_OP c_P (a rigid motion keeps |p − c|)
  SimTK::Vec3 mean(0);
  for (const ContactObjectPart& part : spec.parts) {
    SolidBound b = solidBound(part);
    b.c_O = part.X_OP * b.c_O;
    out.parts.push_back(b);
    out.part_clusters.push_back(part.shape == ObjectShape::ConvexMesh ? facetClusters(*part.mesh) : FacetClusters{});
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
  if (spec.shape == ObjectShape::ConvexMesh && !bound.mesh_clusters.clusters.empty())
    return solidQueryPruned(spec, bound.mesh_clusters, p_O);
  if (spec.shape != ObjectShape::Union || bound.parts.size() != spec.parts.size()) return surfaceQuery(spec, p_O);
  // one part: its facet groups, or its closed form
  auto partQuery = [&](size_t k, const SimTK::Vec3& p_P) {
    const ContactObjectPart& part = spec.parts[k];
    return part.shape == ObjectShape::ConvexMesh && !bound.part_clusters[k].clusters.empty()
               ? solidQueryPruned(part, bound.part_clusters[k], p_P)
               : partSurfaceQuery(part, p_P);
  };
  const size_t n = spec.parts.size();
  // the part with the smallest bound, evaluated: its value bounds the union's from above
  size_t first = 0;
  double first_lb = INFINITY;
  for (size_t k = 0; k < n; ++k)
    if (const double lb = lowerBound(bound.parts[k], p_O); lb < first_lb) first_lb = lb, first = k;
  const SurfaceQuery q_first = partQuery(first, ~spec.parts[first].X_OP * p_O);
  // s = min_K s_K in part order (first on ties), skipping parts whose bound exceeds s_first
  SurfaceQuery best;
  best.signed_distance_m = INFINITY;
  bool found = false;
  for (size_t k = 0; k < n; ++k) {
    if (k != first && lowerBound(bound.parts[k], p_O) > q_first.signed_distance_m) continue;
    const ContactObjectPart& part = spec.parts[k];
    const SurfaceQuery q = k == first ? q_first : partQuery(k, ~part.X_OP * p_O);
    if (q.signed_distance_m < best.signed_distance_m) {
      best.signed_distance_m = q.signed_distance_m;
      best.n_O = part.X_OP.R() * q.n_O;
      found = true;
    }
  }
  return found ? best : surfaceQuery(spec, p_O);  // all NaN: as the brute force does
}

}  // namespace handsim
