// Contact spheres on a hand link's URDF collision primitives (issue 6), for
// ContactModel (contact/contact_force.h): a box gets a grid of small spheres
// tangent to the chosen faces from inside (sphere surface = face at its
// centre); a cylinder is swept by spheres of its radius along its axis; a
// sphere is itself. Frames: shape frame G (URDF collision origin), link frame L.
#pragma once
#include <string>
#include <vector>

#include "contact/contact_force.h"
#include "model/hand_description.h"

namespace handsim {

struct LinkContactSampling {
  double spacing_m = 0.015;            ///< grid / sweep spacing, > 0
  double box_sphere_radius_m = 0.001;  ///< radius of the spheres on box faces, > 0
  /// Box faces to sample, in G: "+x", "-x", "+y", "-y", "+z", "-z".
  std::vector<std::string> box_faces{"+z"};
};

/// Contact points of every collision shape of `link` (names link/<shape>/<face>/<i>_<j>).
/// Box face grid: n_k = max(1, floor((e_k - 2 r) / spacing) + 1) points along each face
/// edge e_k, centres at depth r below the face. Cylinder: spheres of radius R at
/// n = max(1, floor((L - 2R) / spacing) + 1) axial stations. Throws std::invalid_argument
/// naming the link on an unknown link, a mesh shape (not supported), a bad face name,
/// spacing or radius <= 0.
std::vector<ContactPointSpec> linkContactPoints(const HandDescription& desc, const std::string& link,
                                                const LinkContactSampling& sampling);

}  // namespace handsim
