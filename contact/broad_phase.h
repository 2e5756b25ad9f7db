// Broad phase of the contact model: bounds that prove a hand sphere cannot touch an
// object, so that the dynamics skips the pair, and a union's signed distance that
// evaluates only the parts that can be nearest. Both are exact with respect to
// surfaceQuery (contact/contact_object.h): the culled pairs are those whose force is
// zero under it, and surfaceQueryPruned returns surfaceQuery's value bit for bit.
//
// The bound (every shape, its own query semantics) is a few of its planes: s(p) >=
// max_j (n_j·p − d_j) over any subset of planes bounding it, since
//   box       s >= max_i |p_i| − h_i                  (its 6 planes)
//   cylinder  s >= max(ρ_xy − R, |z| − H)             (8 side planes tangent at R, 2 caps)
//   sphere    s = |p| − R >= u·p − R for unit u        (14 directions)
//   mesh      s = max_i (n_i·p − d_i) over all facets (the facets most facing 14 directions)
//   half-space s = z                                  (its plane)
// A union's s = min_K s_K is bounded by the min of its parts' bounds. Each bound is
// 1-Lipschitz in p (unit normals), so a body's contact spheres within radius r of a centre
// are bounded by the bound at the centre minus r.
// Frames: O the object frame (parts' planes expressed in O). Units: m.
#pragma once
#include <vector>

#include "contact/contact_object.h"

namespace handsim {

/// s(p) >= max_j (n_j·p − d_j) for one convex solid, p in O; no planes: unbounded.
struct SolidBound {
  std::vector<SimTK::Vec3> n_O;  ///< unit normals
  std::vector<double> d_m;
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

/// The bounds of one object: its own (not a union) or each union part's, in the object
/// frame; the facet groups of every mesh (the object's own or a union part's; empty for
/// other shapes).
struct ObjectBound {
  SolidBound whole;               ///< not a union
  std::vector<SolidBound> parts;  ///< union only, in spec.parts order
  FacetClusters mesh_clusters;                 ///< shape ConvexMesh
  std::vector<FacetClusters> part_clusters;    ///< union: per part (empty unless a mesh)
};

/// The bounds of a valid object (validateObject).
ObjectBound objectBound(const ContactObjectSpec& spec);

/// max_j (n_j·p − d_j), lowered by 1e-12 m + 1e-12 |p| (so rounding keeps it a lower
/// bound); −∞ without planes.
double lowerBound(const SolidBound& b, const SimTK::Vec3& p_O);

/// A lower bound of surfaceQuery(spec, p_O).signed_distance_m: the solid's bound, or the
/// least of a union's parts' bounds.
double objectLowerBound(const ObjectBound& bound, const SimTK::Vec3& p_O);

/// surfaceQuery(spec, p_O), the same bits, evaluating a union's part K only when its lower
/// bound does not exceed the exact value of the part with the smallest bound (every
/// minimiser is therefore evaluated, and the first one in part order wins as before), and
/// every mesh by meshPlaneDistancePruned.
/// `part_floors` (optional, a union's): per part a lower bound of its lowerBound at p_O
/// (e.g. a group's bound at its centre less its radius), used before the point's own.
SurfaceQuery surfaceQueryPruned(const ContactObjectSpec& spec, const ObjectBound& bound, const SimTK::Vec3& p_O,
                                const double* part_floors = nullptr);

}  // namespace handsim
