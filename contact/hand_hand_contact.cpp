#include "contact/hand_hand_contact.h"

#include <memory>
#include <stdexcept>

#include "contact/link_contact_points.h"

namespace handsim {

ContactObjectSpec linkCollisionSolid(const HandDescription& desc, const std::string& link,
                                     const ContactMaterial& material) {
  const int li = desc.findLink(link);
  if (li < 0) throw std::invalid_argument("hand-hand contact: no link '" + link + "' in " + desc.source);
  const std::vector<CollisionShape>& shapes = desc.links[static_cast<size_t>(li)].collisions;
  if (shapes.empty()) throw std::invalid_argument("hand-hand contact: link '" + link + "' has no collision shapes");
  ContactObjectSpec spec;
  spec.name = "link:" + link;
  spec.shape = ObjectShape::Union;
  spec.material = material;
  for (const CollisionShape& c : shapes) {
    ContactObjectPart part;
    part.X_OP = c.X_LG;
    switch (c.kind) {
      case CollisionShape::Kind::Box:
        part.shape = ObjectShape::Box;
        // half extents h = size / 2
        part.box_half_extents_m = c.box_size_m / 2;
        break;
      case CollisionShape::Kind::Sphere:
        part.shape = ObjectShape::Sphere;
        part.radius_m = c.radius_m;
        break;
      case CollisionShape::Kind::Cylinder:
        part.shape = ObjectShape::Cylinder;
        part.radius_m = c.radius_m;
        part.cylinder_half_length_m = c.length_m / 2;
        break;
      case CollisionShape::Kind::Mesh:
        part.shape = ObjectShape::ConvexMesh;
        part.mesh = std::make_shared<const ConvexMesh>(linkCollisionHull(c, link));
        break;
    }
    spec.parts.push_back(part);
  }
  return spec;
}

int mobilizersBetween(const SimTK::SimbodyMatterSubsystem& matter, SimTK::MobilizedBodyIndex a,
                      SimTK::MobilizedBodyIndex b) {
  // a child's index exceeds its parent's: climb the larger until both meet at their
  // lowest common ancestor (no topology realization needed)
  auto parent = [&](SimTK::MobilizedBodyIndex i) {
    return matter.getMobilizedBody(i).getParentMobilizedBody().getMobilizedBodyIndex();
  };
  int n = 0;
  for (; a != b; ++n) {
    if (a > b) a = parent(a);
    else b = parent(b);
  }
  return n;
}

bool handHandExcluded(const HandHandOptions& options, const std::string& a, const std::string& b) {
  for (const auto& [x, y] : options.excluded)
    if ((x == a && y == b) || (x == b && y == a)) return true;
  return false;
}

}  // namespace handsim
