// Broad phase of the contact model: bounds that prove a hand sphere cannot touch an
// object, so that the dynamics skips the pair, and a union's signed distance that
// evaluates only the parts that can be nearest. Both are exact with respect to
// surfaceQuery (contact/contact_object.h): the culled pairs are those whose force is
// zero under it, and surfaceQueryPruned returns surfaceQuery's value bit for bit.
//
// The bound (every shape, its own query semantics): s(p) >= κ |p − c| − ρ, with
//   sphere    κ = 1, c = 0, ρ = R                 (s = |p| − R)
//   box       κ = 1/√3, c = 0, ρ = max h_i        (s >= max_i |p_i| − h_i)
//   cylinder  κ = 1/√2, c = 0, ρ = max(R, H)      (s >= max(ρ_xy − R, |z| − H))
//   mesh      κ = min_|u|=1 max_i n_i·u (the inradius about 0 of the hull of the facet
//             normals), c = the centroid, ρ = max_i (d_i − n_i·c)   (s = max_i n_i·p − d_i)
// since n_i·p − d_i = n_i·(p − c) − (d_i − n_i·c) and max_i n_i·u >= κ for unit u.
// A union's s = min_K s_K is bounded by κ_min |p − c_O| − max_K (κ_K |c_K − c_O| + ρ_K).
// Frames: O the object frame (parts' centres expressed in O). Units: m.
#pragma once
#include <vector>

#include "contact/contact_object.h"

namespace handsim {

/// s(p) >= kappa |p − c_O| − rho_m for one convex solid (or a whole object), p in O.
struct SolidBound {
  SimTK::Vec3 c_O{0};
  double kappa = 0;        ///< in (0, 1]; 0: no bound (never culled)
  double rho_m = INFINITY;
};

/// A hull's facets grouped by normal direction, for a plane-distance query that skips the
/// groups that cannot hold the maximum: with c the centroid and e_i = n_i·c − d_i,
/// n_i·p − d_i = n_i·(p − c) + e_i <= |p − c| cos(max(0, β − α)) + max e, where β is the
/// angle between p − c and the group's axis and α its normals' half-angle about it.
struct FacetCluster {
  SimTK::Vec3 axis{0, 0, 1};
  double cos_half_angle = 1, sin_half_angle = 0;
  double e_max_m = 0;       ///< max_i (n_i·c − d_i) over the group
  std::vector<int> facets;  ///< plane indices, ascending
};
struct FacetClusters {
  SimTK::Vec3 c_O{0};  ///< the hull's centroid
  std::vector<FacetCluster> clusters;
};

/// The facet groups of a hull: each facet with the nearest of 14 directions (±axes, the
/// 8 diagonals); empty groups dropped.
FacetClusters facetClusters(const ConvexMesh& mesh);

/// meshPlaneDistance(mesh, p_O, plane), the same bits and the same plane (first on ties),
/// evaluating only the groups whose bound is not below the best value found; `evaluated`
/// (optional) receives the number of planes evaluated.
double meshPlaneDistancePruned(const ConvexMesh& mesh, const FacetClusters& clusters, const SimTK::Vec3& p_O,
                               int* plane = nullptr, int* evaluated = nullptr);

/// The bounds of one object: its whole (unbounded for a half-space) and, for a union,
/// each part's in the object frame; the facet groups of every mesh (the object's own or
/// a union part's; empty for other shapes).
struct ObjectBound {
  SolidBound whole;
  std::vector<SolidBound> parts;  ///< union only, in spec.parts order
  FacetClusters mesh_clusters;                 ///< shape ConvexMesh
  std::vector<FacetClusters> part_clusters;    ///< union: per part (empty unless a mesh)
};

/// The bounds of a valid object (validateObject). Throws std::invalid_argument if a mesh's
/// normals do not enclose the origin (not a closed hull).
ObjectBound objectBound(const ContactObjectSpec& spec);

/// κ |p − c| − ρ, rounded down by a relative 1e-9 (so floating-point error keeps it a
/// lower bound); −∞ when unbounded (κ = 0).
double lowerBound(const SolidBound& b, const SimTK::Vec3& p_O);

/// surfaceQuery(spec, p_O), the same bits, evaluating a union's part K only when its lower
/// bound does not exceed the exact value of the part with the smallest bound (every
/// minimiser is therefore evaluated, and the first one in part order wins as before), and
/// every mesh by meshPlaneDistancePruned.
SurfaceQuery surfaceQueryPruned(const ContactObjectSpec& spec, const ObjectBound& bound, const SimTK::Vec3& p_O);

}  // namespace handsim
