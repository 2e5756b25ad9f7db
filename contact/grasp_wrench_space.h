// Grasp wrench space (GWS) and the GraspIt! quality measures ([GraspIt]
// §3.3-3.4; [FerrariCanny1992]).
// L1 GWS: W = ConvexHull(all contacts' unit-normal-force edge wrenches) in 6-D,
// computed with Qhull (reentrant C++ API). Half-space form: a_k . w + b_k <= 0
// inside, a_k the unit outward facet normal, b_k its offset (Qhull convention).
// Wrenches are dimensionless: force per unit total normal force, torque / rho
// (contact/friction_cone.h).
#pragma once
#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

#include "contact/friction_cone.h"

namespace handsim {

/// Quality of one grasp.
///
/// Sign convention (chosen here and documented): `epsilon` is never
/// negative. It is the distance from the origin to the nearest facet when the
/// grasp is force closure, and exactly 0 when it is not. The signed value is
/// kept in `min_facet_margin` = min_k(-b_k): positive inside (then equal to
/// epsilon), negative when the origin is outside a full-dimensional hull (its
/// magnitude is the largest facet-plane violation), 0 for a degenerate hull.
struct GwsResult {
  bool force_closure = false;  ///< origin strictly inside W (margin > kForceClosureTolerance)
  double epsilon = 0.0;        ///< GraspIt! eps: min_k(-b_k) if force closure, else 0
  double min_facet_margin = 0.0;  ///< signed min_k(-b_k); 0 when degenerate
  double volume = 0.0;         ///< GraspIt! v: 6-D hull volume; 0 when degenerate; NaN when not requested (GwsMeasures)
  Wrench6 worst_direction = Wrench6::Zero();  ///< unit outward normal of the nearest facet
  int num_wrenches = 0;        ///< generating points given to the hull
  int num_facets = 0;          ///< facets of the (triangulated) hull; epsilon-only fast path: of the partial hull that proved eps
  int affine_rank = 0;         ///< dimension of the wrench set's affine hull (6 = full)
  std::string degenerate_reason;  ///< non-empty when the hull is not full-dimensional or Qhull failed
};

/// The hull itself (for projections and plotting) plus its quality.
struct GraspWrenchSpace {
  Wrench6Set wrenches;                          ///< generating points (columns)
  Eigen::Matrix<double, 6, Eigen::Dynamic> facet_normals;  ///< unit outward a_k (columns)
  Eigen::VectorXd facet_offsets;                ///< b_k: a_k . w + b_k <= 0 inside
  GwsResult quality;
};

/// Origin counts as strictly inside when min_k(-b_k) exceeds this (wrenches are O(1)).
constexpr double kForceClosureTolerance = 1e-9;
/// Singular values of the centred wrench set below this (relative to max(1, s_max))
/// count as zero when computing the affine rank.
constexpr double kWrenchRankTolerance = 1e-9;

/// Convex hull of arbitrary 6-D points (columns) and the measures above:
/// force closure iff 0 in int W; eps = min_k(-b_k); v = vol(W); worst direction
/// = a_k of the nearest facet. Never throws on degenerate input (fewer than 7
/// points, affine rank < 6, duplicates): those return force_closure = false,
/// epsilon = volume = 0 and a degenerate_reason. Qhull errors (orgQhull::QhullError)
/// are caught; the hull is retried with joggled input ("QJ") before giving up.
/// Throws std::invalid_argument only if a wrench is not finite.
GraspWrenchSpace computeGwsFromWrenches(const Wrench6Set& wrenches);

/// L1 GWS of a grasp: computeGwsFromWrenches(graspEdgeWrenches(...)).
/// Throws std::invalid_argument on bad contacts (mu < 0, non-unit normal,
/// num_edges < 3) or max_radius_m <= 0 (see contact/friction_cone.h).
GraspWrenchSpace computeL1Gws(const std::vector<GraspContact>& contacts,
                              const Eigen::Vector3d& p_OCog, double max_radius_m,
                              int num_edges = kDefaultConeEdges);

/// Which measures to compute. Force closure, epsilon, min_facet_margin and the
/// worst direction are always computed; the volume needs the full hull.
struct GwsMeasures {
  bool volume = true;  ///< false: GwsResult::volume = NaN and epsilon by the fast partial hull
};

/// Quality of a wrench set (columns, dimensionless as in contact/friction_cone.h).
/// measures.volume: exactly computeGwsFromWrenches(wrenches).quality.
/// Otherwise eps = min_k(-b_k) over the facets of W = conv(w_i), found with an
/// expanding polytope (a subset S of the wrenches whose hull contains the
/// origin, grown by support points argmax_i a . w_i until the nearest facet of
/// conv(S) supports all of W) and equal to the full-hull value up to round-off
/// (1e-13 relative); worst_direction is that facet's unit outward normal (one
/// of the nearest facets when several tie); volume = NaN; num_facets counts the
/// partial hull's facets. Grasps that are not force closure, degenerate input
/// and numerical trouble take the full hull, with today's results (except
/// volume = NaN). Throws std::invalid_argument only if a wrench is not finite.
GwsResult computeGwsQuality(const Wrench6Set& wrenches, GwsMeasures measures = {});

/// Depth below which provesNotForceClosure counts the origin as not interior.
/// Absolute, like kForceClosureTolerance, and a tenth of it: the remaining 9e-10 is
/// the room for the hull's round-off (Qhull's facet planes are good to ~1e-13 on
/// these O(1) wrenches), so a proof at this depth is a hull margin <= 1e-9.
constexpr double kNotForceClosureProofTolerance = 1e-10;

/// A hull-free proof that the origin is not strictly inside W = conv(w_i) by more
/// than kNotForceClosureProofTolerance: true only if it found a unit direction c with
///   max_i c . w_i <= kNotForceClosureProofTolerance,
/// checked on the wrenches themselves (not on the search's iterate), returned in
/// `direction` if given. Every facet margin -b_k of W is then at most that depth (the
/// origin is outside W, on its boundary or within 1e-10 of it; a degenerate W lies in
/// such a half-space too), so computeGwsFromWrenches(wrenches).quality and
/// computeGwsQuality(wrenches, any measures) have force_closure = false and
/// epsilon = 0, the value it proves without a hull. Exception: when Qhull rejects
/// "Qt" and joggles ("QJ"), its answer moves with the joggle; a joggle that makes a
/// set within 1e-10 of the boundary force closure is not reproduced. False means "not
/// proven": the origin is inside (force closure or within the tolerance band), within
/// ~1e-7 of W's boundary (the nearest point is then too small for its direction to be
/// known in double precision: e.g. the origin on the boundary, or in a rank-deficient
/// set's subspace), or the search gave up (iteration cap, affinely dependent corral);
/// the caller builds the hull. Complete when the origin is clearly outside W.
/// Method: Wolfe's nearest-point algorithm (1976) on the wrenches, stopped as soon as
/// the iterate x separates (min_i x . w_i >= -tol |x|, c = -x / |x|), or when its
/// corral is a 7-point simplex around the origin (the origin is in W). One pass over
/// the wrenches (6 N multiply-adds) per iteration, at most max_iterations of them; no
/// allocation. An empty set is proven (c = e_0). Throws std::invalid_argument if a
/// wrench is not finite.
bool provesNotForceClosure(const Wrench6Set& wrenches, Wrench6* direction = nullptr,
                           int max_iterations = 200);

/// Quality only: computeGwsQuality(graspEdgeWrenches(...), measures); with the
/// default measures it equals computeL1Gws(...).quality. Throws as computeL1Gws.
GwsResult evaluateGrasp(const std::vector<GraspContact>& contacts, const Eigen::Vector3d& p_OCog,
                        double max_radius_m, int num_edges = kDefaultConeEdges,
                        GwsMeasures measures = {});

/// Generating points of the L-infinity GWS ([FerrariCanny1992]: every normal
/// force <= 1): the Minkowski sum over contacts of conv({0} U edge wrenches),
/// i.e. every sum taking, per contact, either nothing or one edge wrench
/// ((m+1)^k points for k contacts). W_L1 is a subset of W_Linf, which is a
/// subset of k W_L1, so eps_L1 <= eps_Linf <= k eps_L1. Throws
/// std::invalid_argument if the count exceeds max_points, or as graspEdgeWrenches.
Wrench6Set linfGraspWrenches(const std::vector<GraspContact>& contacts,
                             const Eigen::Vector3d& p_OCog, double max_radius_m,
                             int num_edges = kDefaultConeEdges, long max_points = 200000);

/// L-infinity GWS: computeGwsFromWrenches(linfGraspWrenches(...)).
GraspWrenchSpace computeLinfGws(const std::vector<GraspContact>& contacts,
                                const Eigen::Vector3d& p_OCog, double max_radius_m,
                                int num_edges = kDefaultConeEdges);

/// A 3-D convex polytope for display: vertices and outward-oriented triangles
/// (indices into vertices).
struct Polytope3 {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
  std::string empty_reason;  ///< non-empty when no polytope could be built
  bool empty() const { return vertices.empty(); }
};

/// Force-space slice of the GWS at fixed (scaled) torque tau0:
///   P = { f : a_k,f . f + (a_k,tau . tau0 + b_k) <= 0 for all k },
/// computed by half-space intersection through the dual hull with f = 0 as the
/// interior point (Qhull). f = 0 must be strictly inside P: true for tau0 = 0 of
/// a force-closure grasp, and for tau0 = the torque part of eps * worst_direction
/// unless the worst wrench is a pure torque. Otherwise, or for a degenerate GWS,
/// returns an empty polytope with empty_reason set. Never throws.
Polytope3 forceSpaceSlice(const GraspWrenchSpace& gws,
                          const Eigen::Vector3d& torque_fixed = Eigen::Vector3d::Zero());

/// Torque-space slice (scaled torques tau / rho) at fixed force f0; as forceSpaceSlice.
Polytope3 torqueSpaceSlice(const GraspWrenchSpace& gws,
                           const Eigen::Vector3d& force_fixed = Eigen::Vector3d::Zero());

}  // namespace handsim
