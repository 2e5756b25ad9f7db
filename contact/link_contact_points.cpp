#include "contact/link_contact_points.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <stdexcept>

namespace handsim {

namespace {

// A grid point counts as inside the inset polygon up to this much rounding (m).
constexpr double kInsetTol_m = 1e-12;
// Two hull planes are the same facet when normals and offsets agree this well.
constexpr double kSamePlaneTol = 1e-12;
// Edges whose lengths differ by less than this fraction tie for the longest.
constexpr double kEdgeTieRelTol = 1e-12;

const std::vector<std::string> kAllFaces{"+x", "-x", "+y", "-y", "+z", "-z"};

// n stations evenly over [-h, h] (the centre when n = 1)
std::vector<double> stations(double half, int n) {
  if (n == 1) return {0.0};
  std::vector<double> s;
  for (int i = 0; i < n; ++i) s.push_back(-half + 2 * half * i / (n - 1));
  return s;
}

int count(double extent, double spacing) { return std::max(1, static_cast<int>(std::floor(extent / spacing + 1e-9)) + 1); }

// The face names asked for, "all" expanded to the six; throws on a bad name.
std::vector<std::string> selectedFaces(const std::vector<std::string>& faces, const std::string& link) {
  std::vector<std::string> out;
  for (const std::string& face : faces) {
    if (face == "all") {
      for (const std::string& f : kAllFaces)
        if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
      continue;
    }
    if (face.size() != 2 || (face[0] != '+' && face[0] != '-') || face[1] < 'x' || face[1] > 'z')
      throw std::invalid_argument("contact points of link '" + link + "': face '" + face +
                                  "' (expected +x, -x, +y, -y, +z, -z or all)");
    if (std::find(out.begin(), out.end(), face) == out.end()) out.push_back(face);
  }
  return out;
}

// Face of G a facet with outward normal n_G belongs to: the dominant axis (first on ties) and its sign.
std::string faceOfNormal(const SimTK::Vec3& n_G) {
  int ax = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(n_G[k]) > std::abs(n_G[ax])) ax = k;
  return std::string(n_G[ax] >= 0 ? "+" : "-") + static_cast<char>('x' + ax);
}

struct Point2 {
  double a = 0, b = 0;  // coordinates along u, v (m)
};

double cross2(const Point2& e, const Point2& w) { return e.a * w.b - e.b * w.a; }

// One hull facet plane n·p = d, its polygon in the plane basis (u, v = n × u), CCW about n.
struct FacetPolygon {
  SimTK::UnitVec3 n;
  double d = 0;
  SimTK::Vec3 u, v;
  std::vector<Point2> poly;
};

// The polygon of plane i: hull vertices on it, ordered CCW about n from the lowest-index vertex;
// u along its longest edge (first on ties), v = n × u.
FacetPolygon facetPolygon(const ConvexMesh& hull, size_t i) {
  FacetPolygon f;
  f.n = hull.normals_O[i];
  f.d = hull.offsets_m[i];
  // the facet's vertices, CCW about n (convex_mesh.h), from the lowest-index one
  std::vector<int> ids = hull.facet_vertices[i];
  std::rotate(ids.begin(), std::min_element(ids.begin(), ids.end()), ids.end());
  std::vector<SimTK::Vec3> ring;
  for (int k : ids) ring.push_back(hull.vertices_O[static_cast<size_t>(k)]);
  // u = direction of the longest edge (first on ties)
  size_t longest = 0;
  double longest_m = -1;
  for (size_t k = 0; k < ring.size(); ++k) {
    const double len = (ring[(k + 1) % ring.size()] - ring[k]).norm();
    if (len > longest_m * (1 + kEdgeTieRelTol)) {
      longest = k;
      longest_m = len;
    }
  }
  const SimTK::Vec3 e = ring[(longest + 1) % ring.size()] - ring[longest];
  f.u = e / e.norm();
  f.v = SimTK::cross(f.n, f.u);
  for (const SimTK::Vec3& p : ring) f.poly.push_back({SimTK::dot(p, f.u), SimTK::dot(p, f.v)});
  return f;
}

// Smallest distance of q inside every edge of the CCW polygon (< 0 outside).
double insetDistance(const std::vector<Point2>& poly, const Point2& q) {
  double dmin = INFINITY;
  for (size_t k = 0; k < poly.size(); ++k) {
    const Point2& p0 = poly[k];
    const Point2& p1 = poly[(k + 1) % poly.size()];
    const Point2 e{p1.a - p0.a, p1.b - p0.b};
    const double len = std::hypot(e.a, e.b);
    if (len == 0) continue;
    // left of the edge (inside a CCW polygon): cross(e, q - p0) / |e|
    dmin = std::min(dmin, cross2(e, {q.a - p0.a, q.b - p0.b}) / len);
  }
  return dmin;
}

// Area centroid of a CCW polygon (the vertex mean if its area vanishes).
Point2 polygonCentroid(const std::vector<Point2>& poly) {
  double area2 = 0, ca = 0, cb = 0;
  for (size_t k = 0; k < poly.size(); ++k) {
    const Point2& p0 = poly[k];
    const Point2& p1 = poly[(k + 1) % poly.size()];
    // shoelace: 2A = Σ cross(p_k, p_k+1), centroid = Σ (p_k + p_k+1) cross / (6A)
    const double w = cross2(p0, p1);
    area2 += w;
    ca += (p0.a + p1.a) * w;
    cb += (p0.b + p1.b) * w;
  }
  if (std::abs(area2) > 0) return {ca / (3 * area2), cb / (3 * area2)};
  Point2 m;
  for (const Point2& p : poly) m.a += p.a / static_cast<double>(poly.size()), m.b += p.b / static_cast<double>(poly.size());
  return m;
}

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return std::tolower(ch); });
  return ext;
}

// repeated[i]: plane i equals (within kSamePlaneTol in n and d) a plane j < i. Planes
// sorted by a generic linear key k = a·n + b d: equal planes differ in k by at most
// (|a| + b) kSamePlaneTol, so only neighbours in that window are compared.
std::vector<bool> repeatedPlanes(const ConvexMesh& hull) {
  const size_t n = hull.normals_O.size();
  const SimTK::Vec3 a(0.5377, 0.6947, 0.4771);
  const double b = 0.3119, window = 2 * (a.norm() + b) * kSamePlaneTol;
  std::vector<double> k(n);
  for (size_t i = 0; i < n; ++i) k[i] = SimTK::dot(a, hull.normals_O[i]) + b * hull.offsets_m[i];
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t x, size_t y) { return k[x] < k[y] || (k[x] == k[y] && x < y); });
  std::vector<bool> repeated(n, false);
  for (size_t s = 0; s < n; ++s) {
    const size_t i = order[s];
    for (size_t t = s; t-- > 0 && k[i] - k[order[t]] <= window;) {
      const size_t j = order[t];
      if (j < i && (hull.normals_O[j] - hull.normals_O[i]).norm() < kSamePlaneTol &&
          std::abs(hull.offsets_m[j] - hull.offsets_m[i]) < kSamePlaneTol)
        repeated[i] = true;
    }
    for (size_t t = s + 1; t < n && k[order[t]] - k[i] <= window; ++t) {
      const size_t j = order[t];
      if (j < i && (hull.normals_O[j] - hull.normals_O[i]).norm() < kSamePlaneTol &&
          std::abs(hull.offsets_m[j] - hull.offsets_m[i]) < kSamePlaneTol)
        repeated[i] = true;
    }
  }
  return repeated;
}

// Mesh rule (see the header): points in G on the hull facets of the selected faces.
void meshPoints(const ConvexMesh& hull, const std::vector<std::string>& faces, const LinkContactSampling& sampling,
                const std::string& base,
                const std::function<void(const std::string&, const SimTK::Vec3&, double, const SimTK::Vec3&)>& add) {
  // sphere radius: at most half the hull's smallest bounding-box extent (the box rule's clamp)
  SimTK::Vec3 lo(INFINITY), hi(-INFINITY);
  for (const SimTK::Vec3& p : hull.vertices_O)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  const SimTK::Vec3 h_box = (hi - lo) / 2;
  const double r = std::min({sampling.box_sphere_radius_m, h_box[0], h_box[1], h_box[2]});
  const double spacing = sampling.spacing_m;

  struct Fallback {
    std::string name;
    SimTK::Vec3 p_G, n_G;  // centre, facet's outward normal
  };
  std::vector<Fallback> kept;
  std::vector<Fallback> fallbacks;
  const std::vector<bool> repeated = repeatedPlanes(hull);
  int plane_id = 0;
  for (size_t i = 0; i < hull.normals_O.size(); ++i) {
    if (repeated[i]) continue;  // a plane already seen (Qhull may split a flat facet)
    const int plane = plane_id++;
    if (std::find(faces.begin(), faces.end(), faceOfNormal(hull.normals_O[i])) == faces.end()) continue;
    const FacetPolygon f = facetPolygon(hull, i);
    if (f.poly.size() < 3) continue;
    double a_lo = INFINITY, a_hi = -INFINITY, b_lo = INFINITY, b_hi = -INFINITY;
    for (const Point2& q : f.poly) a_lo = std::min(a_lo, q.a), a_hi = std::max(a_hi, q.a), b_lo = std::min(b_lo, q.b), b_hi = std::max(b_hi, q.b);
    const double e_u = a_hi - a_lo, e_v = b_hi - b_lo;
    const double rho = std::min({r, e_u / 2, e_v / 2});
    // the box rule over the polygon's bounding box inset by rho
    const int nu = count(e_u - 2 * rho, spacing), nv = count(e_v - 2 * rho, spacing);
    const std::vector<double> su = stations(e_u / 2 - rho, nu), sv = stations(e_v / 2 - rho, nv);
    const double a_c = (a_lo + a_hi) / 2, b_c = (b_lo + b_hi) / 2;
    // centre at depth r below the plane: p = a u + b v + (d - r) n
    auto at = [&](const Point2& q) { return q.a * f.u + q.b * f.v + (f.d - r) * SimTK::Vec3(f.n); };
    int n_kept = 0;
    for (int iu = 0; iu < nu; ++iu)
      for (int iv = 0; iv < nv; ++iv) {
        const Point2 q{a_c + su[iu], b_c + sv[iv]};
        if (insetDistance(f.poly, q) < rho - kInsetTol_m) continue;
        kept.push_back({base + "/mesh/" + std::to_string(plane) + "_" + std::to_string(n_kept++), at(q), SimTK::Vec3(f.n)});
      }
    if (n_kept == 0)
      fallbacks.push_back({base + "/mesh/" + std::to_string(plane) + "_0", at(polygonCentroid(f.poly)), SimTK::Vec3(f.n)});
  }
  // thinning: a facet's centroid is dropped when a kept point lies within spacing / 2
  // (kept points hashed in cells of spacing / 2: only the 27 cells around a centroid can hold one)
  const double cell = spacing / 2;
  auto key = [cell](const SimTK::Vec3& p, int dx, int dy, int dz) {
    return std::array<long long, 3>{static_cast<long long>(std::floor(p[0] / cell)) + dx,
                                    static_cast<long long>(std::floor(p[1] / cell)) + dy,
                                    static_cast<long long>(std::floor(p[2] / cell)) + dz};
  };
  std::map<std::array<long long, 3>, std::vector<SimTK::Vec3>> grid;
  for (const auto& kp : kept) grid[key(kp.p_G, 0, 0, 0)].push_back(kp.p_G);
  for (const Fallback& fb : fallbacks) {
    bool near = false;
    for (int dx = -1; dx <= 1 && !near; ++dx)
      for (int dy = -1; dy <= 1 && !near; ++dy)
        for (int dz = -1; dz <= 1 && !near; ++dz) {
          const auto it = grid.find(key(fb.p_G, dx, dy, dz));
          if (it == grid.end()) continue;
          for (const SimTK::Vec3& p : it->second) near = near || (p - fb.p_G).norm() < spacing / 2;
        }
    if (near) continue;
    kept.push_back(fb);
    grid[key(fb.p_G, 0, 0, 0)].push_back(fb.p_G);
  }
  for (const Fallback& k : kept) add(k.name, k.p_G, r, k.n_G);
}

}  // namespace

ConvexMesh linkCollisionHull(const CollisionShape& shape, const std::string& link) {
  const std::string where = "contact points of link '" + link + "': mesh '" + shape.mesh_filename + "'" +
                            (shape.mesh_path != shape.mesh_filename ? " (file " + shape.mesh_path + ")" : "");
  if (shape.kind != CollisionShape::Kind::Mesh) throw std::invalid_argument(where + ": not a mesh shape");
  const std::string ext = lowerExtension(shape.mesh_path);
  if (ext != ".obj" && ext != ".stl")
    throw std::invalid_argument(where + ": format '" + ext + "' not supported; accepted: .obj, .stl (ASCII or binary)");
  for (int k = 0; k < 3; ++k)
    if (!(std::isfinite(shape.mesh_scale[k]) && shape.mesh_scale[k] != 0))
      throw std::invalid_argument(where + ": <mesh scale> must be finite and non-zero, got " +
                                  std::to_string(shape.mesh_scale[k]) + " on axis " + static_cast<char>('x' + k));
  try {
    // ROS convention: file in metres, then p_G = diag(scale) p_file
    std::vector<SimTK::Vec3> p_G = readMeshVertices(shape.mesh_path, 1.0);
    for (SimTK::Vec3& p : p_G) p = p.elementwiseMultiply(shape.mesh_scale);
    return convexHullOf(p_G, shape.mesh_path);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
}

std::vector<ContactPointSpec> linkContactPoints(const HandDescription& desc, const std::string& link,
                                                const LinkContactSampling& sampling) {
  const int li = desc.findLink(link);
  if (li < 0) throw std::invalid_argument("contact points: no link '" + link + "' in " + desc.source);
  if (!(sampling.spacing_m > 0)) throw std::invalid_argument("contact points of link '" + link + "': spacing must be > 0");
  if (!(sampling.box_sphere_radius_m > 0))
    throw std::invalid_argument("contact points of link '" + link + "': box sphere radius must be > 0");
  const std::vector<std::string> faces = selectedFaces(sampling.box_faces, link);
  std::vector<ContactPointSpec> out;
  const auto& shapes = desc.links[li].collisions;
  for (size_t k = 0; k < shapes.size(); ++k) {
    const CollisionShape& c = shapes[k];
    const std::string base = link + "/" + std::to_string(k);
    auto add = [&](const std::string& name, const SimTK::Vec3& p_G, double r, const SimTK::Vec3& n_G) {
      ContactPointSpec p;
      p.name = name;
      p.link = link;
      // p_L = X_LG p_G, n_L = R_LG n_G
      p.p_L = c.X_LG * p_G;
      p.n_L = c.X_LG.R() * n_G;
      p.radius_m = r;
      out.push_back(p);
    };
    switch (c.kind) {
      case CollisionShape::Kind::Sphere:
        add(base + "/sphere", SimTK::Vec3(0), c.radius_m, SimTK::Vec3(0));
        break;
      case CollisionShape::Kind::Cylinder: {
        const double R = c.radius_m;
        const int n = count(std::max(0.0, c.length_m - 2 * R), sampling.spacing_m);
        const std::vector<double> z = stations(std::max(0.0, c.length_m / 2 - R), n);
        for (int i = 0; i < n; ++i) add(base + "/cyl/" + std::to_string(i), SimTK::Vec3(0, 0, z[i]), R, SimTK::Vec3(0));
        break;
      }
      case CollisionShape::Kind::Box: {
        const SimTK::Vec3 h = c.box_size_m / 2;
        const double r = std::min({sampling.box_sphere_radius_m, h[0], h[1], h[2]});
        for (const std::string& face : faces) {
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
              SimTK::Vec3 n_G(0);
              n_G[ax] = s;
              add(base + "/" + face + "/" + std::to_string(i) + "_" + std::to_string(j), p, r, n_G);
            }
          }
        }
        break;
      }
      case CollisionShape::Kind::Mesh:
        meshPoints(linkCollisionHull(c, link), faces, sampling, base, add);
        break;
    }
  }
  return out;
}

}  // namespace handsim
