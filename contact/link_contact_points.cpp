#include "contact/link_contact_points.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace handsim {

namespace {

// n stations evenly over [-h, h] (the centre when n = 1)
std::vector<double> stations(double half, int n) {
  if (n == 1) return {0.0};
  std::vector<double> s;
  for (int i = 0; i < n; ++i) s.push_back(-half + 2 * half * i / (n - 1));
  return s;
}

int count(double extent, double spacing) { return std::max(1, static_cast<int>(std::floor(extent / spacing + 1e-9)) + 1); }

}  // namespace

std::vector<ContactPointSpec> linkContactPoints(const HandDescription& desc, const std::string& link,
                                                const LinkContactSampling& sampling) {
  const int li = desc.findLink(link);
  if (li < 0) throw std::invalid_argument("contact points: no link '" + link + "' in " + desc.source);
  if (!(sampling.spacing_m > 0)) throw std::invalid_argument("contact points of link '" + link + "': spacing must be > 0");
  if (!(sampling.box_sphere_radius_m > 0))
    throw std::invalid_argument("contact points of link '" + link + "': box sphere radius must be > 0");
  std::vector<ContactPointSpec> out;
  const auto& shapes = desc.links[li].collisions;
  for (size_t k = 0; k < shapes.size(); ++k) {
    const CollisionShape& c = shapes[k];
    const std::string base = link + "/" + std::to_string(k);
    auto add = [&](const std::string& name, const SimTK::Vec3& p_G, double r) {
      ContactPointSpec p;
      p.name = name;
      p.link = link;
      // p_L = X_LG p_G
      p.p_L = c.X_LG * p_G;
      p.radius_m = r;
      out.push_back(p);
    };
    switch (c.kind) {
      case CollisionShape::Kind::Sphere:
        add(base + "/sphere", SimTK::Vec3(0), c.radius_m);
        break;
      case CollisionShape::Kind::Cylinder: {
        const double R = c.radius_m;
        const int n = count(std::max(0.0, c.length_m - 2 * R), sampling.spacing_m);
        const std::vector<double> z = stations(std::max(0.0, c.length_m / 2 - R), n);
        for (int i = 0; i < n; ++i) add(base + "/cyl/" + std::to_string(i), SimTK::Vec3(0, 0, z[i]), R);
        break;
      }
      case CollisionShape::Kind::Box: {
        const SimTK::Vec3 h = c.box_size_m / 2;
        const double r = std::min({sampling.box_sphere_radius_m, h[0], h[1], h[2]});
        for (const std::string& face : sampling.box_faces) {
          if (face.size() != 2 || (face[0] != '+' && face[0] != '-') || face[1] < 'x' || face[1] > 'z')
            throw std::invalid_argument("contact points of link '" + link + "': box face '" + face +
                                        "' (expected +x, -x, +y, -y, +z or -z)");
          const int ax = face[1] - 'x', u = (ax + 1) % 3, v = (ax + 2) % 3;
          const double s = face[0] == '+' ? 1.0 : -1.0;
          const int nu = count(2 * (h[u] - r), sampling.spacing_m), nv = count(2 * (h[v] - r), sampling.spacing_m);
          const std::vector<double> su = stations(h[u] - r, nu), sv = stations(h[v] - r, nv);
          for (int i = 0; i < nu; ++i) {
            for (int j = 0; j < nv; ++j) {
              // centre at depth r below the face: p_G[ax] = ±(h - r)
              SimTK::Vec3 p(0);
              p[ax] = s * (h[ax] - r);
              p[u] = su[i];
              p[v] = sv[j];
              add(base + "/" + face + "/" + std::to_string(i) + "_" + std::to_string(j), p, r);
            }
          }
        }
        break;
      }
      case CollisionShape::Kind::Mesh:
        throw std::invalid_argument("contact points of link '" + link + "': mesh collision '" + c.mesh_filename +
                                    "' is not supported (use box, cylinder or sphere primitives)");
    }
  }
  return out;
}

}  // namespace handsim
