#include "contact/grasp_wrench_space.h"

#include <libqhullcpp/Qhull.h>
#include <libqhullcpp/QhullError.h>
#include <libqhullcpp/QhullFacet.h>
#include <libqhullcpp/QhullFacetList.h>
#include <libqhullcpp/QhullHyperplane.h>
#include <libqhullcpp/QhullPoint.h>
#include <libqhullcpp/QhullVertex.h>
#include <libqhullcpp/QhullVertexSet.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace handsim {
namespace {

// A slice constraint a.x + c <= 0 with |a| below this is independent of x.
constexpr double kSliceNormalTolerance = 1e-12;
// The interior point x0 = 0 of a slice must satisfy every constraint by this margin.
constexpr double kSliceInteriorTolerance = 1e-9;
// Slice vertices closer than this are merged (Qhull triangulates coplanar dual facets).
constexpr double kVertexMergeTolerance = 1e-9;

/// Convex hull of the columns of `points` (dim x N) in H-form, as Qhull gives it.
struct Hull {
  Eigen::MatrixXd normals;  // dim x F, unit outward
  Eigen::VectorXd offsets;  // F: normal . x + offset <= 0 inside
  std::vector<std::vector<int>> facet_vertices;  // input point ids per facet
  double volume = 0.0;
};

/// Runs Qhull with `options` ("Qt" first, then joggled "QJ" on failure).
/// Returns false (and the messages in `error`) if both fail.
bool runHull(const Eigen::MatrixXd& points, bool want_volume, Hull& hull, std::string& error) {
  const char* attempts[] = {"Qt", "QJ"};
  error.clear();
  for (const char* options : attempts) {
    std::ostringstream qhull_messages;
    try {
      orgQhull::Qhull qhull;
      qhull.setErrorStream(&qhull_messages);
      qhull.setOutputStream(&qhull_messages);
      qhull.runQhull("", static_cast<int>(points.rows()), static_cast<int>(points.cols()),
                     points.data(), options);
      const int dim = qhull.hullDimension();
      const int num_facets = qhull.facetCount();
      hull.normals.resize(dim, num_facets);
      hull.offsets.resize(num_facets);
      hull.facet_vertices.assign(num_facets, {});
      int k = 0;
      for (const orgQhull::QhullFacet& facet : qhull.facetList()) {
        const orgQhull::QhullHyperplane plane = facet.hyperplane();
        hull.normals.col(k) = Eigen::Map<const Eigen::VectorXd>(plane.coordinates(), dim);
        hull.offsets(k) = plane.offset();
        for (const orgQhull::QhullVertex& v : facet.vertices()) {
          hull.facet_vertices[k].push_back(static_cast<int>(v.point().id()));
        }
        ++k;
      }
      hull.normals.conservativeResize(dim, k);
      hull.offsets.conservativeResize(k);
      hull.facet_vertices.resize(k);
      hull.volume = want_volume ? qhull.volume() : 0.0;
      return true;
    } catch (const orgQhull::QhullError& e) {
      error += std::string("qhull '") + options + "' failed: " + e.what() + "; ";
    }
  }
  return false;
}

/// Dimension of the affine hull of the columns: rank of the centred points.
int affineRank(const Eigen::MatrixXd& points) {
  if (points.cols() < 2) return 0;
  const Eigen::VectorXd centroid = points.rowwise().mean();
  const Eigen::MatrixXd centred = points.colwise() - centroid;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred);
  const Eigen::VectorXd s = svd.singularValues();
  const double threshold = kWrenchRankTolerance * std::max(1.0, s.size() ? s(0) : 0.0);
  int rank = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) rank += s(i) > threshold ? 1 : 0;
  return rank;
}

/// Slice of the 6-D GWS keeping coordinates [free, free+3), the other three fixed.
Polytope3 slice(const GraspWrenchSpace& gws, int free_start, const Eigen::Vector3d& fixed) {
  Polytope3 out;
  if (!gws.quality.degenerate_reason.empty() || gws.facet_offsets.size() == 0) {
    out.empty_reason = "GWS is degenerate: " + gws.quality.degenerate_reason;
    return out;
  }
  if (!fixed.allFinite()) {
    out.empty_reason = "fixed coordinates are not finite";
    return out;
  }
  const int fixed_start = 3 - free_start;
  // Dual points d_k = a_k,free / (-c_k), c_k = a_k,fixed . x_fixed + b_k < 0.
  Eigen::Matrix3Xd dual(3, gws.facet_offsets.size());
  int num_dual = 0;
  for (Eigen::Index k = 0; k < gws.facet_offsets.size(); ++k) {
    const Eigen::Vector3d a_free = gws.facet_normals.col(k).segment<3>(free_start);
    const Eigen::Vector3d a_fixed = gws.facet_normals.col(k).segment<3>(fixed_start);
    const double c = a_fixed.dot(fixed) + gws.facet_offsets(k);
    if (a_free.norm() <= kSliceNormalTolerance) {
      if (c > kSliceInteriorTolerance) {
        out.empty_reason = "slice is empty (facet " + std::to_string(k) + " excludes it)";
        return out;
      }
      continue;  // constraint does not depend on the free coordinates
    }
    if (c >= -kSliceInteriorTolerance) {
      out.empty_reason = "the zero point is not strictly inside the slice (facet " +
                         std::to_string(k) + ")";
      return out;
    }
    dual.col(num_dual++) = a_free / (-c);
  }
  Hull dual_hull;
  std::string error;
  if (num_dual < 4 || !runHull(dual.leftCols(num_dual), false, dual_hull, error)) {
    out.empty_reason = "slice is unbounded or flat: " + error;
    return out;
  }
  // Each dual facet nu . z + beta = 0 (beta < 0) is the primal vertex x = nu / (-beta).
  for (Eigen::Index j = 0; j < dual_hull.offsets.size(); ++j) {
    const double beta = dual_hull.offsets(j);
    if (beta >= 0.0) {
      out.empty_reason = "slice is unbounded (origin not inside the dual hull)";
      out.vertices.clear();
      return out;
    }
    const Eigen::Vector3d x = dual_hull.normals.col(j) / (-beta);
    bool duplicate = false;
    for (const Eigen::Vector3d& v : out.vertices) duplicate |= (v - x).norm() < kVertexMergeTolerance;
    if (!duplicate) out.vertices.push_back(x);
  }
  // Triangulated boundary of the vertices, outward oriented.
  Eigen::Matrix3Xd V(3, out.vertices.size());
  for (size_t i = 0; i < out.vertices.size(); ++i) V.col(static_cast<Eigen::Index>(i)) = out.vertices[i];
  Hull primal;
  if (out.vertices.size() < 4 || !runHull(V, false, primal, error)) {
    out.empty_reason = "slice vertices do not span 3-D: " + error;
    return out;
  }
  for (Eigen::Index j = 0; j < primal.offsets.size(); ++j) {
    const std::vector<int>& ids = primal.facet_vertices[j];
    if (ids.size() != 3) continue;
    std::array<int, 3> tri{ids[0], ids[1], ids[2]};
    // outward: (v1 - v0) x (v2 - v0) along the facet normal
    const Eigen::Vector3d n = (V.col(tri[1]) - V.col(tri[0])).cross(V.col(tri[2]) - V.col(tri[0]));
    if (n.dot(primal.normals.col(j)) < 0.0) std::swap(tri[1], tri[2]);
    out.triangles.push_back(tri);
  }
  return out;
}

// ---------------------------------------------------------------------------
// Epsilon without the full hull: expanding polytope (EPA), clean-room, after
// the principle of Zheng & Qian's grasp-quality algorithms [ZhengQian].
//
// Why it is exact. Keep a subset S of the wrenches W and the facets of
// hull(S) (a_k unit outward, margin m_k = -b_k). hull(S) is inside hull(W), so
// if every m_k > 0 the ball of radius L = min_k m_k about the origin is inside
// hull(W): eps >= L. For any unit a, hull(W) lies in {x : a.x <= h_W(a)},
// h_W(a) = max_i a.w_i (the support function), so eps <= h_W(a). For the nearest
// facet (m, a): if h_W(a) <= m + tol then m <= eps <= m + tol, and with tol = 0
// the plane a.x = m supports W and holds a facet of hull(S) (6 affinely
// independent points of W), i.e. it IS the nearest facet plane of hull(W).
// Otherwise argmax_i a.w_i lies beyond that facet and is added (beneath-beyond:
// the facets it sees are replaced by the cone from it over their horizon), so
// the loop ends after at most |W| - 7 additions. The facet set is certified at
// the end: every facet plane must support S (so each facet simplex lies in the
// boundary of hull(S)) and the facets must form a closed complex (every ridge
// shared by exactly two facets), which a beneath-beyond construction from a
// simplex makes cover that boundary exactly once. Any failure (degenerate
// facet, inconsistent ridge walk, certificate violated, origin not strictly
// inside) falls back to the full Qhull hull, so results never get worse.
// ---------------------------------------------------------------------------

constexpr int kDim = 6;
// A support point counts as beyond the nearest facet if it exceeds m by more
// than this (times the wrench scale max(1, max_i |w_i|)).
constexpr double kEpaSupportTolerance = 1e-13;
// A facet counts as seen from the added point when the point is beyond or on its
// plane within this (times the scale): a point on a facet's plane (e.g. a fourth
// edge wrench of one contact: a contact's edge wrenches lie on an ellipse in a
// 2-plane) would otherwise make a flat, degenerate cone facet.
constexpr double kEpaCoplanarTolerance = 1e-13;
// Certificate: every point of S must satisfy a_k . s + b_k <= this (times the scale).
constexpr double kEpaCertificateTolerance = 1e-11;
// A facet simplex is degenerate if a QR pivot of its edge vectors is below this (times the scale).
constexpr double kEpaDegenerateTolerance = 1e-10;

/// One facet of the expanding polytope: a 5-simplex of wrench ids. adj[j] is the
/// facet sharing the ridge opposite v[j]; a . x + b <= 0 inside, |a| = 1.
struct EpaFacet {
  std::array<int, kDim> v{};
  std::array<int, kDim> adj{};
  Wrench6 a = Wrench6::Zero();
  double b = 0.0;
  bool alive = true;
  int marked_by = -1;    // last added point that classified this facet
  bool seen = false;     // that point is beyond (or on) the plane
  std::array<int, kDim> cone{};  // once seen: cone facet built on the ridge opposite v[j]
};

/// A queued facet: margin m = -b and id; the heap is ordered nearest first
/// (lowest id on ties, for determinism).
using MarginEntry = std::pair<double, int>;

/// The expanding polytope hull(S) for S a subset of the columns of W. The
/// containers are reused between calls on one thread (capacity only; every
/// call starts empty), which avoids allocator churn on hot grasp loops.
struct EpaPolytope {
  const Wrench6Set& W;
  double scale = 1.0;             // max(1, max_i |w_i|), makes tolerances relative
  Wrench6 interior;               // a point strictly inside hull(S): orients the normals
  std::vector<EpaFacet>& facets;  // dead facets are kept (ids stay valid)
  std::vector<char>& in_s;        // in_s[i]: w_i is a vertex of S
  std::vector<int>& s_ids;        // S in insertion order
  std::vector<MarginEntry>& by_margin;  // min-heap (std::greater) over facets; dead ones skipped
};

/// Appends a facet and queues it by margin; returns its id.
int pushFacet(EpaPolytope& P, const EpaFacet& f) {
  const int id = static_cast<int>(P.facets.size());
  P.facets.push_back(f);
  P.by_margin.emplace_back(-f.b, id);
  std::push_heap(P.by_margin.begin(), P.by_margin.end(), std::greater<>());
  return id;
}

/// Offset and orientation of facet f with unit normal f.a: b = -a . (vertex centroid),
/// the plane through its vertices symmetric in them, flipped so the interior point is inside.
void orientThroughCentroid(const EpaPolytope& P, EpaFacet& f) {
  Wrench6 centroid = Wrench6::Zero();
  for (int id : f.v) centroid += P.W.col(id);
  f.b = -f.a.dot(centroid / kDim);
  if (f.a.dot(P.interior) + f.b > 0.0) {
    f.a = -f.a;
    f.b = -f.b;
  }
}

/// Plane through the 6 wrenches f.v, outward (interior point on the negative side).
/// Normal: the last Householder vector of the 6x5 edge matrix (orthogonal to all edges).
bool setFacetPlane(const EpaPolytope& P, EpaFacet& f) {
  Eigen::Matrix<double, kDim, kDim - 1> edges;
  for (int j = 1; j < kDim; ++j) edges.col(j - 1) = P.W.col(f.v[j]) - P.W.col(f.v[0]);
  const Eigen::HouseholderQR<Eigen::Matrix<double, kDim, kDim - 1>> qr(edges);
  if (qr.matrixQR().diagonal().cwiseAbs().minCoeff() <= kEpaDegenerateTolerance * P.scale) {
    return false;
  }
  f.a = qr.householderQ() * Wrench6::Unit(kDim - 1);
  f.a.normalize();
  orientThroughCentroid(P, f);
  return true;
}

/// Greedy well-conditioned initial simplex (Gram-Schmidt): the wrench farthest
/// from the centroid, then six times the one farthest from the affine span so far.
bool initialSimplex(EpaPolytope& P) {
  const Wrench6 centroid = P.W.rowwise().mean();
  Eigen::Index first = 0;
  (P.W.colwise() - centroid).colwise().squaredNorm().maxCoeff(&first);
  std::array<int, kDim + 1> ids{};
  ids[0] = static_cast<int>(first);
  Eigen::Matrix<double, kDim, kDim> basis;  // orthonormal directions of the span
  Eigen::MatrixXd residual = P.W.colwise() - P.W.col(first);
  for (int k = 1; k <= kDim; ++k) {
    Eigen::Index best = 0;
    const double r2 = residual.colwise().squaredNorm().maxCoeff(&best);
    if (std::sqrt(r2) <= kEpaDegenerateTolerance * P.scale) return false;
    ids[k] = static_cast<int>(best);
    basis.col(k - 1) = residual.col(best) / std::sqrt(r2);
    // remove the new direction from every residual: r <- r - u (u . r)
    residual -= basis.col(k - 1) * (basis.col(k - 1).transpose() * residual);
  }
  P.interior = Wrench6::Zero();
  for (int id : ids) P.interior += P.W.col(id) / (kDim + 1.0);
  // facet j omits simplex vertex j; its ridge opposite vertex ids[i] is shared with facet i
  for (int j = 0; j <= kDim; ++j) {
    EpaFacet f;
    int slot = 0;
    for (int i = 0; i <= kDim; ++i) {
      if (i == j) continue;
      f.v[slot] = ids[i];
      f.adj[slot++] = i;
    }
    if (!setFacetPlane(P, f)) return false;
    pushFacet(P, f);
  }
  for (int id : ids) {
    P.in_s[id] = 1;
    P.s_ids.push_back(id);
  }
  return true;
}

/// Slot of vertex id in facet f (kDim if absent).
int slotOf(const EpaFacet& f, int id) {
  return static_cast<int>(std::find(f.v.begin(), f.v.end(), id) - f.v.begin());
}

/// Neighbour of cone facet `nid` (built on the horizon ridge of visible facet
/// `fid` opposite vertex slot j) across its ridge opposite slot k != j: that
/// ridge is p + F3, F3 = f.v minus {v_j, v_k}. Rotate about F3 through the
/// visible facets (cross the ridge opposite b, which holds a) until the next
/// facet is hidden; the cone facet there is the neighbour. -1 if the complex is
/// inconsistent (numerical trouble).
int coneNeighbour(const EpaPolytope& P, int p, int fid, int j, int k) {
  int cur = fid;
  int a = P.facets[fid].v[j];
  int b = P.facets[fid].v[k];
  for (size_t steps = 0; steps < P.facets.size(); ++steps) {
    const int sb = slotOf(P.facets[cur], b);
    if (sb == kDim) return -1;
    const int h = P.facets[cur].adj[sb];
    const EpaFacet& fh = P.facets[h];
    if (fh.marked_by == p && !fh.seen) return P.facets[cur].cone[sb];
    const int back = static_cast<int>(std::find(fh.adj.begin(), fh.adj.end(), cur) - fh.adj.begin());
    if (back == kDim) return -1;
    b = a;
    a = fh.v[back];
    cur = h;
  }
  return -1;
}

/// Plane of the cone facet over the horizon ridge between visible f and hidden
/// g through the new point w. Both normals are orthogonal to the ridge, so the
/// new one is a_f, a_g combined to be orthogonal to w - r (r on the ridge):
///   a = d_f a_g - d_g a_f,  d_x = a_x . w + b_x,
/// then b from the vertex centroid and the side from the interior point. A
/// near-zero a (w nearly on the ridge's 4-flat) falls back to setFacetPlane.
bool setConePlane(const EpaPolytope& P, const EpaFacet& f, const EpaFacet& g, const Wrench6& w,
                  EpaFacet& nf) {
  const double d_f = f.a.dot(w) + f.b;
  const double d_g = g.a.dot(w) + g.b;
  const Wrench6 a = d_f * g.a - d_g * f.a;
  const double norm = a.norm();
  if (norm <= kEpaDegenerateTolerance * (std::abs(d_f) + std::abs(d_g))) return setFacetPlane(P, nf);
  nf.a = a / norm;
  orientThroughCentroid(P, nf);
  return true;
}

/// Beneath-beyond step: removes the facets that see wrench `p` (connected to
/// `seen_by_p`, a . w_p + b > -kEpaCoplanarTolerance) and cones p over their horizon.
bool addPoint(EpaPolytope& P, int p, int seen_by_p) {
  const Wrench6 w = P.W.col(p);
  const double coplanar = kEpaCoplanarTolerance * P.scale;
  std::vector<int> visible = {seen_by_p};
  P.facets[seen_by_p].marked_by = p;
  P.facets[seen_by_p].seen = true;
  std::vector<std::pair<int, int>> horizon;  // (visible facet, slot towards a hidden one)
  for (size_t i = 0; i < visible.size(); ++i) {
    for (int j = 0; j < kDim; ++j) {
      EpaFacet& g = P.facets[P.facets[visible[i]].adj[j]];
      if (g.marked_by != p) {
        g.marked_by = p;
        g.seen = g.a.dot(w) + g.b > -coplanar;
        if (g.seen) visible.push_back(P.facets[visible[i]].adj[j]);
      }
      if (!g.seen) horizon.emplace_back(visible[i], j);
    }
  }
  // cone over each horizon ridge: replace the visible facet's vertex opposite it by p
  std::vector<int> cones;
  for (const auto& [fid, j] : horizon) {
    EpaFacet nf;
    nf.v = P.facets[fid].v;
    nf.v[j] = p;
    const int g = P.facets[fid].adj[j];
    nf.adj[j] = g;
    if (!setConePlane(P, P.facets[fid], P.facets[g], w, nf)) return false;
    const int nid = pushFacet(P, nf);
    for (int& back : P.facets[g].adj) back = back == fid ? nid : back;
    P.facets[fid].cone[j] = nid;
    cones.push_back(nid);
  }
  // link the cone facets to each other across their ridges through p
  for (size_t c = 0; c < horizon.size(); ++c) {
    const auto [fid, j] = horizon[c];
    for (int k = 0; k < kDim; ++k) {
      if (k == j) continue;
      const int neighbour = coneNeighbour(P, p, fid, j, k);
      if (neighbour < 0) return false;
      P.facets[cones[c]].adj[k] = neighbour;
    }
  }
  for (int fid : visible) P.facets[fid].alive = false;
  P.in_s[p] = 1;
  P.s_ids.push_back(p);
  return true;
}

/// Certificate (see the block comment): closed (adjacency alive and mutual),
/// each facet plane through its own vertices and supporting S, all within
/// kEpaCertificateTolerance: A S + b <= tol as one matrix product.
bool certify(const EpaPolytope& P) {
  const double tol = kEpaCertificateTolerance * P.scale;
  std::vector<int> alive;
  for (size_t fid = 0; fid < P.facets.size(); ++fid) {
    const EpaFacet& f = P.facets[fid];
    if (!f.alive) continue;
    alive.push_back(static_cast<int>(fid));
    for (int g : f.adj) {
      const std::array<int, kDim>& back = P.facets[g].adj;
      if (!P.facets[g].alive || std::find(back.begin(), back.end(), static_cast<int>(fid)) == back.end()) {
        return false;
      }
    }
    for (int id : f.v) {
      if (std::abs(f.a.dot(P.W.col(id)) + f.b) > tol) return false;
    }
  }
  Eigen::Matrix<double, Eigen::Dynamic, kDim> A(alive.size(), kDim);
  Eigen::VectorXd b(alive.size());
  Eigen::Matrix<double, kDim, Eigen::Dynamic> S(kDim, P.s_ids.size());
  for (size_t k = 0; k < alive.size(); ++k) {
    A.row(k) = P.facets[alive[k]].a.transpose();
    b(k) = P.facets[alive[k]].b;
  }
  for (size_t i = 0; i < P.s_ids.size(); ++i) S.col(i) = P.W.col(P.s_ids[i]);
  const Eigen::VectorXd worst = (A * S).rowwise().maxCoeff() + b;
  return worst.maxCoeff() <= tol;
}

/// Outcome of the expanding polytope.
struct EpaResult {
  bool exact = false;     // true: margin is eps of hull(W), normal its nearest facet
  double margin = 0.0;    // m = -b of the nearest facet
  Wrench6 normal = Wrench6::Zero();
  int num_facets = 0;     // facets of the final hull(S)
};

/// Expanding polytope (see the block comment). exact = false means "use the
/// full hull": degenerate input, numerical trouble, or the origin is not
/// strictly inside hull(W) (min_facet_margin then needs every facet).
EpaResult expandingPolytopeEpsilon(const Wrench6Set& W) {
  thread_local std::vector<EpaFacet> facets;
  thread_local std::vector<char> in_s;
  thread_local std::vector<int> s_ids;
  thread_local std::vector<MarginEntry> by_margin;
  facets.clear();
  s_ids.clear();
  by_margin.clear();
  in_s.assign(static_cast<size_t>(W.cols()), 0);
  EpaPolytope P{W, std::max(1.0, W.colwise().norm().maxCoeff()), Wrench6::Zero(),
                facets, in_s, s_ids, by_margin};
  EpaResult out;
  if (!initialSimplex(P)) return out;
  const double tol = kEpaSupportTolerance * P.scale;
  while (!P.by_margin.empty()) {
    // nearest live facet, its plane recomputed from its vertices (no drift)
    std::pop_heap(P.by_margin.begin(), P.by_margin.end(), std::greater<>());
    const int nearest = P.by_margin.back().second;
    P.by_margin.pop_back();
    if (!P.facets[nearest].alive) continue;
    EpaFacet& f = P.facets[nearest];
    if (!setFacetPlane(P, f)) return out;
    // support point along its normal: h_W(a) = max_i a . w_i
    Eigen::Index support = 0;
    const double h = (f.a.transpose() * W).maxCoeff(&support);
    if (h <= -f.b + tol) {
      if (-f.b <= kForceClosureTolerance || !certify(P)) return out;
      out.num_facets = static_cast<int>(
          std::count_if(P.facets.begin(), P.facets.end(), [](const EpaFacet& g) { return g.alive; }));
      out.exact = true;
      out.margin = -f.b;
      out.normal = f.a;
      return out;
    }
    if (P.in_s[support] || !addPoint(P, static_cast<int>(support), nearest)) return out;
  }
  return out;
}

/// Degenerate-input checks shared by both paths: sets num_wrenches and
/// affine_rank; returns false (with degenerate_reason) unless the wrenches span 6-D.
bool checkFullDimensional(const Wrench6Set& wrenches, GwsResult& q) {
  if (!wrenches.allFinite()) {
    throw std::invalid_argument("grasp wrench space: the wrench set contains a non-finite value");
  }
  q.num_wrenches = static_cast<int>(wrenches.cols());
  q.affine_rank = affineRank(wrenches);
  if (wrenches.cols() < 7) {
    q.degenerate_reason = std::to_string(wrenches.cols()) +
                          " wrenches: a 6-D hull needs at least 7";
    return false;
  }
  if (q.affine_rank < 6) {
    q.degenerate_reason = "wrenches span an affine subspace of dimension " +
                          std::to_string(q.affine_rank) + " < 6";
    return false;
  }
  return true;
}

}  // namespace

bool provesNotForceClosure(const Wrench6Set& W, Wrench6* direction, int max_iterations) {
  if (!W.allFinite()) {
    throw std::invalid_argument("grasp wrench space: the wrench set contains a non-finite value");
  }
  if (W.cols() == 0) {
    if (direction) *direction = Wrench6::Unit(0);
    return true;
  }
  constexpr int kCorral = kDim + 1;           // affinely independent points in 6-D, at most
  constexpr double kPositiveWeight = 1e-12;   // a barycentric weight above this counts as > 0
  const double scale = std::max(1.0, W.colwise().norm().maxCoeff());
  const double rank_tol = 1e-12 * scale;
  using Corral = Eigen::Matrix<double, kDim, Eigen::Dynamic, 0, kDim, kDim>;
  thread_local Eigen::RowVectorXd dots;
  std::array<Eigen::Index, kCorral> S{};
  std::array<double, kCorral> lambda{}, mu{};
  int k = 1;
  W.colwise().squaredNorm().minCoeff(&S[0]);
  lambda[0] = 1.0;
  Wrench6 x = W.col(S[0]);
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    const double xx = x.squaredNorm();
    if (!(xx > 0.0)) return false;  // the origin is a point of conv(S)
    // support: the wrench least along x; the proof is checked on every wrench
    dots.noalias() = x.transpose() * W;
    Eigen::Index j = 0;
    const double h = dots.minCoeff(&j);
    const double x_norm = std::sqrt(xx);
    if (h >= -kNotForceClosureProofTolerance * x_norm) {
      if (direction) *direction = -x / x_norm;
      return true;
    }
    // x is not the nearest point (h < 0 < |x|^2): add the support point to the corral
    if (k == kCorral || std::find(S.begin(), S.begin() + k, j) != S.begin() + k) return false;
    S[k] = j;
    lambda[k] = 0.0;
    ++k;
    // minor cycle: move to the affine minimizer of the corral, dropping points whose
    // weight reaches zero on the way, until it lies inside conv(corral)
    for (;;) {
      if (k == 1) {
        mu[0] = 1.0;
      } else {
        Corral D(kDim, k - 1);
        for (int i = 1; i < k; ++i) D.col(i - 1) = W.col(S[i]) - W.col(S[0]);
        const Eigen::ColPivHouseholderQR<Corral> qr(D);
        if (qr.matrixQR().diagonal().cwiseAbs().minCoeff() <= rank_tol) return false;
        const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kDim, 1> alpha = qr.solve(-W.col(S[0]));
        mu[0] = 1.0 - alpha.sum();
        for (int i = 1; i < k; ++i) mu[i] = alpha(i - 1);
      }
      bool inside = true;
      for (int i = 0; i < k; ++i) inside = inside && mu[i] > kPositiveWeight;
      if (inside) {
        std::copy(mu.begin(), mu.begin() + k, lambda.begin());
        break;
      }
      // the farthest step from lambda toward mu that keeps every weight >= 0
      double theta = 1.0;
      int leaving = -1;
      for (int i = 0; i < k; ++i) {
        if (mu[i] > kPositiveWeight) continue;
        const double step = lambda[i] - mu[i] > 0.0 ? lambda[i] / (lambda[i] - mu[i]) : 0.0;
        if (leaving < 0 || step < theta) theta = step, leaving = i;
      }
      int kept = 0;
      for (int i = 0; i < k; ++i) {
        const double l = (1.0 - theta) * lambda[i] + theta * mu[i];
        if (i == leaving || l <= kPositiveWeight) continue;
        S[kept] = S[i];
        lambda[kept++] = l;
      }
      k = kept;
      if (k == 0) return false;
      double total = 0.0;
      for (int i = 0; i < k; ++i) total += lambda[i];
      for (int i = 0; i < k; ++i) lambda[i] /= total;
    }
    x.setZero();
    for (int i = 0; i < k; ++i) x += lambda[i] * W.col(S[i]);
    if (k == kCorral) return false;  // a 6-simplex with the origin inside: 0 is in W
  }
  return false;
}

GraspWrenchSpace computeGwsFromWrenches(const Wrench6Set& wrenches) {
  GraspWrenchSpace gws;
  GwsResult& q = gws.quality;
  const bool full_dimensional = checkFullDimensional(wrenches, q);
  gws.wrenches = wrenches;
  if (!full_dimensional) return gws;
  Hull hull;
  std::string error;
  if (!runHull(wrenches, true, hull, error)) {
    q.degenerate_reason = error;
    return gws;
  }
  gws.facet_normals = hull.normals;
  gws.facet_offsets = hull.offsets;
  q.num_facets = static_cast<int>(hull.offsets.size());
  q.volume = hull.volume;
  // eps = min_k (-b_k): distance from the origin to the nearest facet plane
  Eigen::Index nearest = 0;
  q.min_facet_margin = (-hull.offsets).minCoeff(&nearest);
  q.worst_direction = hull.normals.col(nearest);
  q.force_closure = q.min_facet_margin > kForceClosureTolerance;
  q.epsilon = q.force_closure ? q.min_facet_margin : 0.0;
  return gws;
}

GwsResult computeGwsQuality(const Wrench6Set& wrenches, GwsMeasures measures) {
  if (measures.volume) return computeGwsFromWrenches(wrenches).quality;
  GwsResult q;
  if (!checkFullDimensional(wrenches, q)) {
    q.volume = std::numeric_limits<double>::quiet_NaN();
    return q;
  }
  // eps from a partial hull (exact, see expandingPolytopeEpsilon); else the full hull
  const EpaResult epa = expandingPolytopeEpsilon(wrenches);
  if (!epa.exact) {
    q = computeGwsFromWrenches(wrenches).quality;
    q.volume = std::numeric_limits<double>::quiet_NaN();
    return q;
  }
  q.force_closure = true;
  q.epsilon = epa.margin;
  q.min_facet_margin = epa.margin;
  q.worst_direction = epa.normal;
  q.num_facets = epa.num_facets;
  q.volume = std::numeric_limits<double>::quiet_NaN();
  return q;
}

GraspWrenchSpace computeL1Gws(const std::vector<GraspContact>& contacts,
                              const Eigen::Vector3d& p_OCog, double max_radius_m, int num_edges) {
  return computeGwsFromWrenches(graspEdgeWrenches(contacts, p_OCog, max_radius_m, num_edges));
}

GwsResult evaluateGrasp(const std::vector<GraspContact>& contacts, const Eigen::Vector3d& p_OCog,
                        double max_radius_m, int num_edges, GwsMeasures measures) {
  return computeGwsQuality(graspEdgeWrenches(contacts, p_OCog, max_radius_m, num_edges), measures);
}

Wrench6Set linfGraspWrenches(const std::vector<GraspContact>& contacts,
                             const Eigen::Vector3d& p_OCog, double max_radius_m, int num_edges,
                             long max_points) {
  // per contact: the zero wrench (no force) and its edge wrenches
  std::vector<Wrench6Set> per_contact;
  long count = contacts.empty() ? 0 : 1;
  for (const GraspContact& c : contacts) {
    const Wrench6Set edges = contactEdgeWrenches(c, p_OCog, max_radius_m, num_edges);
    Wrench6Set options(6, edges.cols() + 1);
    options << Wrench6::Zero(), edges;
    per_contact.push_back(options);
    count *= options.cols();
    if (count > max_points) {
      throw std::invalid_argument("L-infinity GWS: " + std::to_string(contacts.size()) +
                                  " contacts give more than max_points = " +
                                  std::to_string(max_points) + " Minkowski-sum points");
    }
  }
  // sum_i w_i,j(i), one option j(i) per contact i (mixed-radix counter over j)
  Wrench6Set W(6, count);
  std::vector<Eigen::Index> digit(per_contact.size(), 0);
  for (long s = 0; s < count; ++s) {
    Wrench6 sum = Wrench6::Zero();
    for (size_t i = 0; i < per_contact.size(); ++i) sum += per_contact[i].col(digit[i]);
    W.col(s) = sum;
    for (size_t i = 0; i < per_contact.size(); ++i) {
      if (++digit[i] < per_contact[i].cols()) break;
      digit[i] = 0;
    }
  }
  return W;
}

GraspWrenchSpace computeLinfGws(const std::vector<GraspContact>& contacts,
                                const Eigen::Vector3d& p_OCog, double max_radius_m,
                                int num_edges) {
  return computeGwsFromWrenches(linfGraspWrenches(contacts, p_OCog, max_radius_m, num_edges));
}

Polytope3 forceSpaceSlice(const GraspWrenchSpace& gws, const Eigen::Vector3d& torque_fixed) {
  return slice(gws, 0, torque_fixed);
}

Polytope3 torqueSpaceSlice(const GraspWrenchSpace& gws, const Eigen::Vector3d& force_fixed) {
  return slice(gws, 3, force_fixed);
}

}  // namespace handsim
