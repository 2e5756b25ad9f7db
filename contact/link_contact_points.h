// Contact spheres on a hand link's URDF collision geometry (issues 6, 15), for
// ContactModel (contact/contact_force.h): a box gets a grid of small spheres
// tangent to the chosen faces from inside (sphere surface = face at its
// centre); a cylinder is swept by spheres of its radius along its axis; a
// sphere is itself; a mesh (OBJ or STL, ROS convention: file in m times
// <mesh scale>) is replaced by its convex hull, whose facets get the box rule.
// Frames: shape frame G (URDF collision origin), link frame L.
#pragma once
#include <string>
#include <vector>

#include "contact/contact_force.h"
#include "contact/convex_mesh.h"
#include "model/hand_description.h"

namespace handsim {

struct LinkContactSampling {
  double spacing_m = 0.015;            ///< grid / sweep spacing, > 0
  double box_sphere_radius_m = 0.001;  ///< radius of the spheres on box and mesh faces, > 0
  /// Faces to sample, in G: "+x", "-x", "+y", "-y", "+z", "-z", or "all" (the six).
  /// A mesh facet belongs to the face of the dominant axis of its outward normal n_G
  /// (largest |n_k|, first of x, y, z on ties; the sign of that n_k).
  std::vector<std::string> box_faces{"+z"};
};

/// The convex hull, in the shape frame G (m), of a Mesh collision shape of link `link`:
/// p_G = diag(mesh_scale) p_file, file vertices read in metres (readMeshVertices(path, 1)).
/// Throws std::invalid_argument naming the link and the file on: a format other than
/// .obj / .stl ("accepted: .obj, .stl (ASCII or binary)"), a missing, unreadable or empty
/// file, a non-finite or zero scale, a flat (coplanar or colinear) vertex cloud.
ConvexMesh linkCollisionHull(const CollisionShape& shape, const std::string& link);

/// Contact points of every collision shape of `link` (names link/<shape>/<face>/<i>_<j>,
/// link/<shape>/cyl/<i>, link/<shape>/sphere, link/<shape>/mesh/<plane>_<i>); box and
/// mesh points carry their face's outward normal n_L (face point p_L + radius n_L).
/// Box face grid: n_k = max(1, floor((e_k - 2 r) / spacing) + 1) points evenly over
/// [-(h_k - r), h_k - r] along each face edge e_k = 2 h_k, centres at depth r below the
/// face, r = min(radius, h). Cylinder: spheres of radius R at
/// n = max(1, floor((L - 2R) / spacing) + 1) axial stations.
/// Mesh (the hull of linkCollisionHull): r = min(radius, half the smallest extent of the
/// hull's bounding box in G); per hull facet plane n·p = d (normal n in G) of a selected
/// face: its polygon, axes u = its longest edge (first on ties, CCW from the lowest
/// vertex), v = n × u; with e_u, e_v the polygon's (u, v) bounding-box extents and inset
/// rho = min(r, e_u / 2, e_v / 2), the box grid n_k = max(1, floor((e_k - 2 rho) /
/// spacing) + 1) over the box inset by rho, keeping the grid points at least rho - 1e-12 m
/// inside every polygon edge; centres p = a u + b v + (d - r) n. A facet that keeps no
/// grid point contributes its polygon's area centroid, unless a point already kept (grid
/// points first, then such centroids in facet order) lies within spacing / 2 of it.
/// A box hull gives exactly the Box rule's points (positions up to rounding).
/// Throws std::invalid_argument naming the link on: an unknown link, a bad face name,
/// spacing or radius <= 0, and (naming the file too) what linkCollisionHull throws.
std::vector<ContactPointSpec> linkContactPoints(const HandDescription& desc, const std::string& link,
                                                const LinkContactSampling& sampling);

}  // namespace handsim
