#include "contact/grasp_wrench_space.h"

#include <libqhullcpp/Qhull.h>
#include <libqhullcpp/QhullError.h>
#include <libqhullcpp/QhullFacet.h>
#include <libqhullcpp/QhullFacetList.h>
#include <libqhullcpp/QhullHyperplane.h>
#include <libqhullcpp/QhullPoint.h>
#include <libqhullcpp/QhullVertex.h>
#include <libqhullcpp/QhullVertexSet.h>

#include <cmath>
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

}  // namespace

GraspWrenchSpace computeGwsFromWrenches(const Wrench6Set& wrenches) {
  if (!wrenches.allFinite()) {
    throw std::invalid_argument("grasp wrench space: the wrench set contains a non-finite value");
  }
  GraspWrenchSpace gws;
  gws.wrenches = wrenches;
  GwsResult& q = gws.quality;
  q.num_wrenches = static_cast<int>(wrenches.cols());
  q.affine_rank = affineRank(wrenches);
  if (wrenches.cols() < 7) {
    q.degenerate_reason = std::to_string(wrenches.cols()) +
                          " wrenches: a 6-D hull needs at least 7";
    return gws;
  }
  if (q.affine_rank < 6) {
    q.degenerate_reason = "wrenches span an affine subspace of dimension " +
                          std::to_string(q.affine_rank) + " < 6";
    return gws;
  }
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

GraspWrenchSpace computeL1Gws(const std::vector<GraspContact>& contacts,
                              const Eigen::Vector3d& p_OCog, double max_radius_m, int num_edges) {
  return computeGwsFromWrenches(graspEdgeWrenches(contacts, p_OCog, max_radius_m, num_edges));
}

GwsResult evaluateGrasp(const std::vector<GraspContact>& contacts, const Eigen::Vector3d& p_OCog,
                        double max_radius_m, int num_edges) {
  return computeL1Gws(contacts, p_OCog, max_radius_m, num_edges).quality;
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
