// Hand–hand contact: the contact spheres of one link against the collision solid of
// another (fingers that meet when they close around a small object). Each link's URDF
// collision shapes make one rigid union in the link frame L (O = L); a sphere on link A
// and the solid of link B form a pair when the tree path between their bodies crosses at
// least HandHandOptions::min_joints_apart mobilizers (MuJoCo and Drake filter the
// parent–child pairs the same way) and the link pair is not excluded. Both links feel the
// force: F on A's sphere, −F on B at the same World point.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "contact/contact_object.h"
#include "model/hand_description.h"

namespace handsim {

struct HandHandOptions {
  bool enabled = false;
  /// The material of a hand-on-hand pair (Ke, Be, μ of the spring-damper law).
  ContactMaterial material{"hand", 1e4, 0, 0.5, 0.5};
  /// Fewer mobilizers than this between two bodies: the pair is never tested (>= 1).
  int min_joints_apart = 2;
  /// Link pairs never tested (either order), e.g. neighbours whose shapes overlap at rest.
  std::vector<std::pair<std::string, std::string>> excluded;
};

/// The union of `link`'s URDF collision shapes in its link frame L: a Box (half the
/// URDF size), a Cylinder (half its length along z_G), a Sphere, or a Mesh's convex hull
/// (linkCollisionHull), each part at X_LG. Object name "link:<link>", fixed, the given
/// material. Throws std::invalid_argument naming the link if it has no collision shapes or
/// a mesh cannot be read (linkCollisionHull's message).
ContactObjectSpec linkCollisionSolid(const HandDescription& desc, const std::string& link,
                                     const ContactMaterial& material);

/// The number of mobilizers on the tree path between bodies a and b (0 for the same body).
int mobilizersBetween(const SimTK::SimbodyMatterSubsystem& matter, SimTK::MobilizedBodyIndex a,
                      SimTK::MobilizedBodyIndex b);

/// Whether the link pair {a, b} is listed in `excluded` (either order).
bool handHandExcluded(const HandHandOptions& options, const std::string& a, const std::string& b);

}  // namespace handsim
