#include "contact/broad_phase.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace handsim {

namespace {

// The 14 directions: ±axes and the 8 diagonals.
std::vector<SimTK::Vec3> fourteenDirections() {
  std::vector<SimTK::Vec3> dirs;
  for (int a = 0; a < 3; ++a)
    for (double sign : {1.0, -1.0}) {
      SimTK::Vec3 e(0);
      e[a] = sign;
      dirs.push_back(e);
    }
  for (double x : {1.0, -1.0})
    for (double y : {1.0, -1.0})
      for (double z : {1.0, -1.0}) dirs.push_back(SimTK::Vec3(x, y, z) / std::sqrt(3.0));
  return dirs;
}

// The bounding planes of one convex solid in its own frame P.
template <class G>
SolidBound solidBound(const G& g) {
  SolidBound b;
  auto plane = [&b](const SimTK::Vec3& n, double d) {
    b.n_O.push_back(n);
    b.d_m.push_back(d);
  };
  switch (g.shape) {
    case ObjectShape::HalfSpace:
      plane(SimTK::Vec3(0, 0, 1), 0);
      break;
    case ObjectShape::Sphere:
      for (const SimTK::Vec3& u : fourteenDirections()) plane(u, g.radius_m);
      break;
    case ObjectShape::Box:
      for (int a = 0; a < 3; ++a)
        for (double sign : {1.0, -1.0}) {
          SimTK::Vec3 e(0);
          e[a] = sign;
          plane(e, g.box_half_extents_m[a]);
        }
      break;
    case ObjectShape::Cylinder:
      for (int k = 0; k < 8; ++k) plane(SimTK::Vec3(std::cos(k * M_PI / 4), std::sin(k * M_PI / 4), 0), g.radius_m);
      plane(SimTK::Vec3(0, 0, 1), g.cylinder_half_length_m);
      plane(SimTK::Vec3(0, 0, -1), g.cylinder_half_length_m);
      break;
    case ObjectShape::ConvexMesh: {
      // per direction, the facet whose normal faces it most (each facet once)
      const ConvexMesh& m = *g.mesh;
      std::vector<size_t> chosen;
      for (const SimTK::Vec3& u : fourteenDirections()) {
        size_t best = 0;
        for (size_t i = 1; i < m.normals_O.size(); ++i)
          if (SimTK::dot(m.normals_O[i], u) > SimTK::dot(m.normals_O[best], u)) best = i;
        if (std::find(chosen.begin(), chosen.end(), best) == chosen.end()) chosen.push_back(best);
      }
      for (size_t i : chosen) plane(SimTK::Vec3(m.normals_O[i]), m.offsets_m[i]);
      break;
    }
    default: break;  // a union is bounded by its parts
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
  const std::vector<SimTK::Vec3> seeds = fourteenDirections();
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
  // parts' planes in O: n_O = R_OP n_P, d_O = d_P + n_O·p_OP
  for (const ContactObjectPart& part : spec.parts) {
    SolidBound b = solidBound(part);
    for (size_t j = 0; j < b.n_O.size(); ++j) {
      b.n_O[j] = part.X_OP.R() * b.n_O[j];
      b.d_m[j] += SimTK::dot(b.n_O[j], part.X_OP.p());
    }
    out.parts.push_back(b);
    out.part_clusters.push_back(part.shape == ObjectShape::ConvexMesh ? facetClusters(*part.mesh) : FacetClusters{});
  }
  return out;
}

double lowerBound(const SolidBound& b, const SimTK::Vec3& p_O) {
  double s = -INFINITY;
  for (size_t j = 0; j < b.n_O.size(); ++j) s = std::max(s, SimTK::dot(b.n_O[j], p_O) - b.d_m[j]);
  // lowered by more than the rounding of the planes' values (and of the transformed planes)
  return s - 1e-12 - 1e-12 * p_O.norm();
}

double objectLowerBound(const ObjectBound& bound, const SimTK::Vec3& p_O) {
  if (bound.parts.empty()) return lowerBound(bound.whole, p_O);
  double lb = INFINITY;
  for (const SolidBound& b : bound.parts) lb = std::min(lb, lowerBound(b, p_O));
  return lb;
}

SurfaceQuery surfaceQueryPruned(const ContactObjectSpec& spec, const ObjectBound& bound, const SimTK::Vec3& p_O,
                                const double* part_floors) {
  if (spec.shape == ObjectShape::ConvexMesh && !bound.mesh_clusters.clusters.empty())
    return solidQueryPruned(spec, bound.mesh_clusters, p_O);
  if (spec.shape != ObjectShape::Union || bound.parts.size() != spec.parts.size()) return surfaceQueryExhaustive(spec, p_O);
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
  constexpr size_t kOnStack = 64;
  double lb_stack[kOnStack];
  std::vector<double> lb_heap(n > kOnStack ? n : 0);
  double* lb = n > kOnStack ? lb_heap.data() : lb_stack;
  for (size_t k = 0; k < n; ++k)
    if ((lb[k] = part_floors ? part_floors[k] : lowerBound(bound.parts[k], p_O)) < first_lb) first_lb = lb[k], first = k;
  const SurfaceQuery q_first = partQuery(first, ~spec.parts[first].X_OP * p_O);
  // s = min_K s_K in part order (first on ties), skipping parts whose bound exceeds s_first
  SurfaceQuery best;
  best.signed_distance_m = INFINITY;
  bool found = false;
  for (size_t k = 0; k < n; ++k) {
    if (k != first && lb[k] > q_first.signed_distance_m) continue;
    // a floor that does not exclude the part: the point's own bound may
    if (k != first && part_floors && lowerBound(bound.parts[k], p_O) > q_first.signed_distance_m) continue;
    const ContactObjectPart& part = spec.parts[k];
    const SurfaceQuery q = k == first ? q_first : partQuery(k, ~part.X_OP * p_O);
    if (q.signed_distance_m < best.signed_distance_m) {
      best.signed_distance_m = q.signed_distance_m;
      best.n_O = part.X_OP.R() * q.n_O;
      found = true;
    }
  }
  return found ? best : surfaceQueryExhaustive(spec, p_O);  // all NaN: as the brute force does
}

}  // namespace handsim
