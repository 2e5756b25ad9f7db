#include "contact/convex_mesh.h"

#include <libqhullcpp/Qhull.h>
#include <libqhullcpp/QhullError.h>
#include <libqhullcpp/QhullFacet.h>
#include <libqhullcpp/QhullFacetList.h>
#include <libqhullcpp/QhullHyperplane.h>
#include <libqhullcpp/QhullPoint.h>
#include <libqhullcpp/QhullVertex.h>
#include <libqhullcpp/QhullVertexSet.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace handsim {

namespace {

constexpr std::uintmax_t kStlHeaderBytes = 80;
constexpr std::uintmax_t kStlTriangleBytes = 50;  // normal + 3 vertices (12 float32) + uint16 attribute

[[noreturn]] void meshError(const std::string& source, const std::string& what) {
  throw std::invalid_argument("mesh file " + source + ": " + what);
}

[[noreturn]] void lineError(const std::string& source, int line, const std::string& what) {
  throw std::invalid_argument(source + ":" + std::to_string(line) + ": " + what);
}

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// One coordinate token: the whole token must be a finite number.
double coordinate(const std::string& source, int line, const std::string& token) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(token, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != token.size()) lineError(source, line, "expected a number, got '" + token + "'");
  if (!std::isfinite(v)) lineError(source, line, "non-finite coordinate '" + token + "'");
  return v;
}

// Text formats: `keyword x y z ...` lines (OBJ: "v", ASCII STL: "vertex").
std::vector<SimTK::Vec3> readTextVertices(const std::string& path, const std::string& keyword, double scale) {
  std::ifstream in(path);
  if (!in) meshError(path, "cannot read");
  std::vector<SimTK::Vec3> out;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    const size_t hash = text.find('#');
    if (hash != std::string::npos) text.erase(hash);
    std::istringstream ss(text);
    std::string head;
    if (!(ss >> head) || head != keyword) continue;
    std::vector<std::string> tokens;
    for (std::string t; ss >> t;) tokens.push_back(t);
    if (tokens.size() < 3)
      lineError(path, line, "expected '" + keyword + " x y z', got " + std::to_string(tokens.size()) + " number(s)");
    SimTK::Vec3 p;
    for (int i = 0; i < 3; ++i) p[i] = scale * coordinate(path, line, tokens[i]);
    out.push_back(p);
  }
  if (in.bad()) meshError(path, "read error");
  return out;
}

std::uint32_t littleEndian32(const unsigned char* b) {
  return static_cast<std::uint32_t>(b[0]) | static_cast<std::uint32_t>(b[1]) << 8 |
         static_cast<std::uint32_t>(b[2]) << 16 | static_cast<std::uint32_t>(b[3]) << 24;
}

float littleEndianFloat(const unsigned char* b) {
  const std::uint32_t bits = littleEndian32(b);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

std::vector<SimTK::Vec3> readBinaryStl(const std::string& path, std::uintmax_t size, double scale) {
  std::ifstream in(path, std::ios::binary);
  if (!in) meshError(path, "cannot read");
  std::vector<unsigned char> bytes(size);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size)))
    meshError(path, "read error");
  const std::uint32_t count = littleEndian32(bytes.data() + kStlHeaderBytes);
  std::vector<SimTK::Vec3> out;
  out.reserve(3 * static_cast<size_t>(count));
  for (std::uint32_t t = 0; t < count; ++t) {
    const unsigned char* tri = bytes.data() + kStlHeaderBytes + 4 + kStlTriangleBytes * t;
    for (int v = 0; v < 3; ++v) {
      SimTK::Vec3 p;
      for (int i = 0; i < 3; ++i) {
        const float x = littleEndianFloat(tri + 12 + 12 * v + 4 * i);
        if (!std::isfinite(x))
          meshError(path, "non-finite coordinate in triangle " + std::to_string(t) + " (binary STL)");
        p[i] = scale * static_cast<double>(x);
      }
      out.push_back(p);
    }
  }
  return out;
}

std::vector<SimTK::Vec3> readStl(const std::string& path, double scale) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) meshError(path, "cannot read: " + ec.message());
  if (size >= kStlHeaderBytes + 4) {
    std::ifstream in(path, std::ios::binary);
    unsigned char head[kStlHeaderBytes + 4];
    if (!in.read(reinterpret_cast<char*>(head), sizeof head)) meshError(path, "read error");
    const std::uintmax_t count = littleEndian32(head + kStlHeaderBytes);
    // binary iff the size matches its triangle count (ASCII files may also start with "solid")
    if (size == kStlHeaderBytes + 4 + kStlTriangleBytes * count) return readBinaryStl(path, size, scale);
    const std::string start(reinterpret_cast<const char*>(head), 5);
    if (start != "solid")
      meshError(path, "binary STL header says " + std::to_string(count) + " triangles (" +
                          std::to_string(kStlHeaderBytes + 4 + kStlTriangleBytes * count) + " bytes), the file has " +
                          std::to_string(size) + " bytes");
  }
  return readTextVertices(path, "vertex", scale);
}

// Unit inertia-like second moment of a tetrahedron (0, a, b, c): ∫ q qᵀ dV
// = V/20 (a aᵀ + b bᵀ + c cᵀ + s sᵀ), s = a + b + c.
SimTK::Mat33 tetraSecondMoment(double volume, const SimTK::Vec3& a, const SimTK::Vec3& b, const SimTK::Vec3& c) {
  const SimTK::Vec3 s = a + b + c;
  return (volume / 20) * (a * ~a + b * ~b + c * ~c + s * ~s);
}

}  // namespace

std::vector<SimTK::Vec3> readMeshVertices(const std::string& path, double scale_to_m) {
  if (!(std::isfinite(scale_to_m) && scale_to_m > 0))
    meshError(path, "scale to metres must be finite and > 0, got " + std::to_string(scale_to_m));
  const std::string ext = lowerExtension(path);
  if (ext != ".obj" && ext != ".stl")
    meshError(path, "unknown mesh extension '" + ext + "' (expected .obj or .stl)");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) meshError(path, "file not found");
  std::vector<SimTK::Vec3> out = ext == ".obj" ? readTextVertices(path, "v", scale_to_m) : readStl(path, scale_to_m);
  if (out.empty()) meshError(path, "empty mesh: no vertices");
  return out;
}

ConvexMesh convexHullOf(const std::vector<SimTK::Vec3>& points, const std::string& source) {
  if (points.empty()) meshError(source, "empty mesh: no vertices");
  for (const SimTK::Vec3& p : points)
    if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) meshError(source, "non-finite vertex");
  // distinct points, sorted: the hull does not depend on the input order or repeats
  std::vector<SimTK::Vec3> pts = points;
  auto less = [](const SimTK::Vec3& a, const SimTK::Vec3& b) {
    return std::lexicographical_compare(&a[0], &a[0] + 3, &b[0], &b[0] + 3);
  };
  std::sort(pts.begin(), pts.end(), less);
  pts.erase(std::unique(pts.begin(), pts.end(), [](const SimTK::Vec3& a, const SimTK::Vec3& b) { return a == b; }),
            pts.end());
  if (pts.size() < 4)
    meshError(source, "degenerate mesh: " + std::to_string(pts.size()) + " distinct vertices (a solid needs >= 4)");
  // rank of the centred cloud: < 3 means coplanar or colinear (no volume); Qhull is never asked
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const SimTK::Vec3& p : pts) mean += Eigen::Vector3d(p[0], p[1], p[2]);
  mean /= static_cast<double>(pts.size());
  Eigen::MatrixXd centred(pts.size(), 3);
  for (size_t k = 0; k < pts.size(); ++k)
    centred.row(static_cast<Eigen::Index>(k)) = Eigen::Vector3d(pts[k][0], pts[k][1], pts[k][2]) - mean;
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::MatrixXd>(centred).singularValues();
  if (!(sv(2) > kMeshRankTolerance * sv(0)))
    meshError(source, std::string("degenerate mesh: all vertices are ") + (sv(1) > kMeshRankTolerance * sv(0) ? "coplanar" : "colinear") +
                          " (no volume)");

  std::vector<double> coords;
  coords.reserve(3 * pts.size());
  for (const SimTK::Vec3& p : pts) coords.insert(coords.end(), {p[0], p[1], p[2]});
  ConvexMesh mesh;
  mesh.source = source;
  std::vector<std::vector<int>> facet_points;  // input point ids per facet
  std::ostringstream qhull_messages;
  try {
    orgQhull::Qhull qhull;
    qhull.setErrorStream(&qhull_messages);
    qhull.setOutputStream(&qhull_messages);
    qhull.runQhull("", 3, static_cast<int>(pts.size()), coords.data(), "");
    for (const orgQhull::QhullFacet& facet : qhull.facetList()) {
      const orgQhull::QhullHyperplane plane = facet.hyperplane();
      const SimTK::Vec3 n(plane.coordinates()[0], plane.coordinates()[1], plane.coordinates()[2]);
      mesh.normals_O.push_back(SimTK::UnitVec3(n));
      // Qhull: n·p + offset <= 0 inside; rescale the offset with the renormalised n
      mesh.offsets_m.push_back(-plane.offset() / n.norm());
      std::vector<int> ids;
      for (const orgQhull::QhullVertex& v : facet.vertices()) ids.push_back(static_cast<int>(v.point().id()));
      facet_points.push_back(ids);
    }
  } catch (const orgQhull::QhullError& e) {
    meshError(source, std::string("convex hull failed (qhull): ") + e.what());
  }

  // hull vertices in sorted-input order; facets fanned into outward triangles
  std::map<int, int> vertex_of_point;
  for (const auto& ids : facet_points)
    for (int id : ids) vertex_of_point.emplace(id, 0);
  for (auto& [id, k] : vertex_of_point) {
    k = static_cast<int>(mesh.vertices_O.size());
    mesh.vertices_O.push_back(pts[static_cast<size_t>(id)]);
  }
  for (size_t f = 0; f < facet_points.size(); ++f) {
    // order the facet's vertices counter-clockwise about n: angle in the plane basis (u, v = n × u)
    const SimTK::UnitVec3& n = mesh.normals_O[f];
    std::vector<int> ids = facet_points[f];
    SimTK::Vec3 c(0);
    for (int id : ids) c += pts[static_cast<size_t>(id)];
    c /= static_cast<double>(ids.size());
    const SimTK::UnitVec3 u = n.perp();
    const SimTK::Vec3 v = SimTK::cross(n, u);
    std::vector<std::pair<double, int>> by_angle;
    for (int id : ids) {
      const SimTK::Vec3 r = pts[static_cast<size_t>(id)] - c;
      by_angle.emplace_back(std::atan2(SimTK::dot(r, v), SimTK::dot(r, u)), id);
    }
    std::sort(by_angle.begin(), by_angle.end());
    std::vector<int> ring;
    for (const auto& [angle, id] : by_angle) ring.push_back(vertex_of_point.at(id));
    mesh.facet_vertices.push_back(ring);
    for (size_t k = 1; k + 1 < by_angle.size(); ++k)
      mesh.triangles.push_back({vertex_of_point.at(by_angle[0].second), vertex_of_point.at(by_angle[k].second),
                                vertex_of_point.at(by_angle[k + 1].second)});
  }

  // uniform solid: tetrahedra (r, a, b, c) from a reference point r inside the hull
  SimTK::Vec3 r(0);
  for (const SimTK::Vec3& p : mesh.vertices_O) r += p;
  r /= static_cast<double>(mesh.vertices_O.size());
  double volume = 0;
  SimTK::Vec3 first_moment(0);       // ∫ q dV, q = p − r
  // ∫ q qᵀ dV (zeroed row by row: Mat33(0) trips GCC 12's -Warray-bounds inside Simbody's Vec.h)
  SimTK::Mat33 second_moment(SimTK::Row3(0), SimTK::Row3(0), SimTK::Row3(0));
  for (const auto& t : mesh.triangles) {
    const SimTK::Vec3 a = mesh.vertices_O[t[0]] - r, b = mesh.vertices_O[t[1]] - r, c = mesh.vertices_O[t[2]] - r;
    const double vol = SimTK::dot(a, SimTK::cross(b, c)) / 6;  // > 0 for outward (CCW) triangles
    volume += vol;
    first_moment += vol * (a + b + c) / 4;
    second_moment += tetraSecondMoment(vol, a, b, c);
  }
  if (!(volume > 0)) meshError(source, "degenerate mesh: hull volume " + std::to_string(volume) + " m^3");
  mesh.volume_m3 = volume;
  const SimTK::Vec3 q_com = first_moment / volume;
  mesh.centroid_O = r + q_com;
  // about O: ∫ p pᵀ = ∫ q qᵀ + r (∫q)ᵀ + (∫q) rᵀ + V r rᵀ; I = tr(S) 1 − S, per unit mass / V
  const SimTK::Mat33 S = (second_moment + r * ~first_moment + first_moment * ~r + volume * (r * ~r)) / volume;
  SimTK::Mat33 I = -S;
  for (int k = 0; k < 3; ++k) I(k, k) += S(0, 0) + S(1, 1) + S(2, 2);
  mesh.unit_inertia_O = SimTK::Inertia(SimTK::SymMat33(I(0, 0), I(1, 0), I(1, 1), I(2, 0), I(2, 1), I(2, 2)));
  for (const SimTK::Vec3& p : mesh.vertices_O) mesh.max_radius_m = std::max(mesh.max_radius_m, (p - mesh.centroid_O).norm());
  return mesh;
}

std::shared_ptr<const ConvexMesh> loadConvexMesh(const std::string& path, double scale_to_m) {
  return std::make_shared<const ConvexMesh>(convexHullOf(readMeshVertices(path, scale_to_m), path));
}

double meshPlaneDistance(const ConvexMesh& mesh, const SimTK::Vec3& p_O, int* plane) {
  double s = -INFINITY;
  int best = 0;
  for (size_t i = 0; i < mesh.normals_O.size(); ++i) {
    const double g = SimTK::dot(mesh.normals_O[i], p_O) - mesh.offsets_m[i];
    if (g > s) {
      s = g;
      best = static_cast<int>(i);
    }
  }
  if (plane) *plane = best;
  return s;
}

SimTK::MassProperties convexMeshMassProperties(const ConvexMesh& mesh, double mass_kg) {
  return SimTK::MassProperties(mass_kg, mesh.centroid_O, mass_kg * mesh.unit_inertia_O);
}

std::vector<ObjGroup> readObjGroups(const std::string& path, double scale_to_m) {
  if (lowerExtension(path) != ".obj") meshError(path, "groups are read from OBJ files only (expected .obj)");
  // the vertex checks (scale, file, v lines, at least one vertex) are readMeshVertices'
  const std::vector<SimTK::Vec3> all = readMeshVertices(path, scale_to_m);
  std::ifstream in(path);
  if (!in) meshError(path, "cannot read");
  std::vector<ObjGroup> groups(1);
  std::vector<std::vector<char>> used(1);   // per group: vertex k already listed
  size_t v_seen = 0;                        // `v` lines read so far (relative indices count back from here)
  bool any_face = false;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    const size_t hash = text.find('#');
    if (hash != std::string::npos) text.erase(hash);
    std::istringstream ss(text);
    std::string head;
    if (!(ss >> head)) continue;
    if (head == "v") {
      ++v_seen;
    } else if (head == "o" || head == "g") {
      // a new group: the rest of the line is its name
      std::string name, word;
      while (ss >> word) name += (name.empty() ? "" : " ") + word;
      groups.push_back({name, line, {}});
      used.emplace_back();
    } else if (head == "f") {
      std::vector<std::string> tokens;
      for (std::string t; ss >> t;) tokens.push_back(t);
      if (tokens.size() < 3) lineError(path, line, "expected 'f v1 v2 v3 ...' (>= 3 vertices), got " + std::to_string(tokens.size()));
      any_face = true;
      for (const std::string& t : tokens) {
        // i, i/t, i//n, i/t/n: the vertex index is the part before the first '/'
        const std::string idx = t.substr(0, t.find('/'));
        long i = 0;
        size_t n_used = 0;
        try {
          i = std::stol(idx, &n_used);
        } catch (const std::exception&) {
          n_used = 0;
        }
        if (idx.empty() || n_used != idx.size()) lineError(path, line, "expected a vertex index, got '" + t + "'");
        // 1-based absolute, or relative to the last v line read (-1: that one)
        const long k = i > 0 ? i - 1 : static_cast<long>(v_seen) + i;
        if (i == 0 || k < 0 || k >= static_cast<long>(v_seen))
          lineError(path, line, "vertex index " + idx + " out of range (" + std::to_string(v_seen) + " vertices read so far)");
        std::vector<char>& u = used.back();
        if (u.size() < all.size()) u.resize(all.size(), 0);
        if (!u[static_cast<size_t>(k)]) {
          u[static_cast<size_t>(k)] = 1;
          groups.back().vertices.push_back(all[static_cast<size_t>(k)]);
        }
      }
    }
  }
  if (in.bad()) meshError(path, "read error");
  if (!any_face) return {ObjGroup{"", 0, all}};
  std::vector<ObjGroup> out;
  for (ObjGroup& g : groups) {
    if (g.vertices.empty()) continue;
    // a convex part is a solid: at least 4 vertices (the hull's own checks catch coplanar ones)
    if (g.vertices.size() < 4)
      lineError(path, g.line, "group '" + g.name + "' has " + std::to_string(g.vertices.size()) +
                                  " vertices in its faces: a convex part needs at least 4");
    out.push_back(std::move(g));
  }
  return out;
}

}  // namespace handsim
