// Contact spheres on URDF collision geometry (contact/link_contact_points.h):
// every box-face sphere is tangent to its face from inside and lies within the
// face; cylinder spheres sweep the cylinder; a mesh that is a box (OBJ, ASCII
// and binary STL, scaled by <mesh scale>, found by relative and package://
// paths) gives exactly the box rule's points; a fine polygonal prism touches a
// half-space like the cylinder primitive within the polygon's sagitta; bad
// input names the link and the file.
#include "contact/link_contact_points.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "model/hand_model.h"
#include "tests/test_util.h"

namespace handsim {
namespace {

namespace fs = std::filesystem;

constexpr double kGeomTol = 1e-12;  // m: exact placement up to rounding

TEST(LinkContactPoints, BoxFaceSpheresAreTangentToTheFace) {
  const HandDescription& d = test::barrettDescription();
  LinkContactSampling s;
  s.spacing_m = 0.01;
  s.box_sphere_radius_m = 0.001;
  const auto pts = linkContactPoints(d, "f1_link2", s);
  const CollisionShape& box = d.links[d.findLink("f1_link2")].collisions.at(0);
  const SimTK::Vec3 h = box.box_size_m / 2;
  // 20 x 70 mm face, 18 x 68 mm for the centres: 2 x 7 points
  EXPECT_EQ(pts.size(), 14u);
  for (const auto& p : pts) {
    const SimTK::Vec3 p_G = ~box.X_LG * p.p_L;
    // sphere top = face: z_G + r = h_z
    EXPECT_NEAR(p_G[2] + p.radius_m, h[2], kGeomTol) << p.name;
    // its face normal is the box's +z, and the face point p_L + r n_L lies on the face
    EXPECT_LE((p.n_L - box.X_LG.R() * SimTK::Vec3(0, 0, 1)).norm(), kGeomTol) << p.name;
    EXPECT_NEAR((~box.X_LG * (p.p_L + p.radius_m * p.n_L))[2], h[2], kGeomTol) << p.name;
    EXPECT_LE(std::abs(p_G[0]), h[0] - p.radius_m + kGeomTol);
    EXPECT_LE(std::abs(p_G[1]), h[1] - p.radius_m + kGeomTol);
    EXPECT_EQ(p.link, "f1_link2");
  }
}

TEST(LinkContactPoints, CylinderIsSweptBySpheresOfItsRadius) {
  const HandDescription& d = test::planarDescription();
  LinkContactSampling s;
  s.spacing_m = 0.01;
  const auto pts = linkContactPoints(d, "link1", s);
  // length 50 mm, radius 5 mm: centres over 40 mm every 10 mm
  ASSERT_EQ(pts.size(), 5u);
  for (const auto& p : pts) {
    EXPECT_DOUBLE_EQ(p.radius_m, 0.005);
    EXPECT_EQ(p.n_L, SimTK::Vec3(0));  // no face
    EXPECT_NEAR(p.p_L[1], 0, kGeomTol);
    EXPECT_NEAR(p.p_L[2], 0, kGeomTol);
  }
  EXPECT_NEAR(pts.front().p_L[0], 0.005, kGeomTol);
  EXPECT_NEAR(pts.back().p_L[0], 0.045, kGeomTol);
}

TEST(LinkContactPoints, BadInputNamesTheLink) {
  const HandDescription& d = test::barrettDescription();
  LinkContactSampling s;
  s.box_faces = {"+w"};
  try {
    linkContactPoints(d, "f2_link3", s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("f2_link3"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("+w"), std::string::npos);
  }
  EXPECT_THROW(linkContactPoints(d, "no_such_link", {}), std::invalid_argument);
  s.box_faces = {"+z"};
  s.spacing_m = 0;
  EXPECT_THROW(linkContactPoints(d, "f1_link2", s), std::invalid_argument);
}

// ---- mesh collision geometry ----

// A box of full edge lengths size_m centred at the origin: its 8 corners and 12 outward triangles.
struct BoxMesh {
  std::vector<SimTK::Vec3> v;
  std::vector<std::array<int, 3>> tri;
};

BoxMesh boxMesh(const SimTK::Vec3& size_m) {
  BoxMesh m;
  for (int i = 0; i < 8; ++i)
    m.v.emplace_back((i & 1 ? 0.5 : -0.5) * size_m[0], (i & 2 ? 0.5 : -0.5) * size_m[1], (i & 4 ? 0.5 : -0.5) * size_m[2]);
  // faces as corner quads (CCW from outside), split in two
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.tri.push_back({q[0], q[1], q[2]});
    m.tri.push_back({q[0], q[2], q[3]});
  }
  return m;
}

std::string meshDir() {
  const fs::path d = fs::temp_directory_path() / "handsim_link_contact_points_test";
  fs::create_directories(d);
  return d.string();
}

std::string num17(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

std::string writeObj(const std::string& path, const std::vector<SimTK::Vec3>& v, const std::vector<std::array<int, 3>>& tri) {
  std::ofstream out(path);
  out << "# test mesh\no box\n";
  for (const auto& p : v) out << "v " << num17(p[0]) << " " << num17(p[1]) << " " << num17(p[2]) << "\n";
  for (const auto& t : tri) out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  return path;
}

std::string writeAsciiStl(const std::string& path, const BoxMesh& m) {
  std::ofstream out(path);
  out << "solid box\n";
  for (const auto& t : m.tri) {
    out << " facet normal 0 0 0\n  outer loop\n";
    for (int k : t) out << "   vertex " << num17(m.v[k][0]) << " " << num17(m.v[k][1]) << " " << num17(m.v[k][2]) << "\n";
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid box\n";
  return path;
}

std::string writeBinaryStl(const std::string& path, const BoxMesh& m) {
  std::ofstream out(path, std::ios::binary);
  const std::string header(80, ' ');
  out.write(header.data(), 80);
  auto u32 = [&](std::uint32_t x) {
    for (int b = 0; b < 4; ++b) out.put(static_cast<char>((x >> (8 * b)) & 0xff));
  };
  auto f32 = [&](double x) {
    const float f = static_cast<float>(x);
    std::uint32_t bits;
    std::memcpy(&bits, &f, 4);
    u32(bits);
  };
  u32(static_cast<std::uint32_t>(m.tri.size()));
  for (const auto& t : m.tri) {
    for (int i = 0; i < 3; ++i) f32(0);
    for (int k : t)
      for (int i = 0; i < 3; ++i) f32(m.v[k][i]);
    out.put(0).put(0);
  }
  return path;
}

// Dyadic edge lengths: exact in float32 (binary STL) and in decimal (17 digits).
const SimTK::Vec3 kBoxSize_m(0.046875, 0.03125, 0.0625);
const char* const kOrigin = R"(<origin xyz="0.01 -0.02 0.03" rpy="0.3 -0.2 0.5"/>)";

// A two-link URDF: `mesh` carries <geometry_xml>, `box` the box primitive of kBoxSize_m, same origin.
std::string twoLinkUrdf(const std::string& geometry_xml) {
  std::ostringstream u;
  u << R"(<robot name="t"><link name="base"/>)"
    << R"(<link name="mesh"><inertial><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>)"
    << "<collision>" << kOrigin << "<geometry>" << geometry_xml << "</geometry></collision></link>"
    << R"(<link name="box"><inertial><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>)"
    << "<collision>" << kOrigin << R"(<geometry><box size=")" << num17(kBoxSize_m[0]) << " " << num17(kBoxSize_m[1])
    << " " << num17(kBoxSize_m[2]) << R"("/></geometry></collision></link>)"
    << R"(<joint name="jm" type="revolute"><parent link="base"/><child link="mesh"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>)"
    << R"(<joint name="jb" type="revolute"><parent link="base"/><child link="box"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>)"
    << "</robot>";
  return u.str();
}

std::string meshXml(const std::string& filename, const std::string& scale = "") {
  return R"(<mesh filename=")" + filename + "\"" + (scale.empty() ? "" : " scale=\"" + scale + "\"") + "/>";
}

// Every point of `expected` matched one-to-one by a point of `got` at the same place (kGeomTol) and radius.
void expectSamePoints(const std::vector<ContactPointSpec>& got, const std::vector<ContactPointSpec>& expected,
                      const std::string& what) {
  ASSERT_EQ(got.size(), expected.size()) << what;
  std::vector<bool> used(got.size(), false);
  for (const auto& e : expected) {
    size_t best = got.size();
    double best_m = INFINITY;
    // nearest in position and face normal (adjacent faces' corner spheres share a centre)
    for (size_t k = 0; k < got.size(); ++k) {
      const double d = (got[k].p_L - e.p_L).norm() + (got[k].n_L - e.n_L).norm();
      if (!used[k] && d < best_m) best_m = d, best = k;
    }
    ASSERT_LT(best, got.size()) << what;
    EXPECT_LE(best_m, kGeomTol) << what << ": box point " << e.name << " has no mesh twin";
    EXPECT_DOUBLE_EQ(got[best].radius_m, e.radius_m) << what << " " << e.name;
    // the hull facet's normal (Qhull) is the box face's axis
    EXPECT_LE((got[best].n_L - e.n_L).norm(), kGeomTol) << what << " " << e.name;
    used[best] = true;
  }
}

// The mesh link's points equal the box link's for +z, each face alone, and all six.
void expectBoxRule(const HandDescription& d, const std::string& what) {
  ASSERT_EQ(d.links[d.findLink("mesh")].collisions.size(), 1u) << what;
  for (double spacing_m : {0.01, 0.015}) {
    LinkContactSampling s;
    s.spacing_m = spacing_m;
    s.box_sphere_radius_m = 0.0015;
    std::vector<std::vector<std::string>> face_sets = {{"+z"}, {"all"}};
    for (const char* f : {"+x", "-x", "+y", "-y", "-z"}) face_sets.push_back({f});
    for (const auto& faces : face_sets) {
      s.box_faces = faces;
      const auto mesh = linkContactPoints(d, "mesh", s), box = linkContactPoints(d, "box", s);
      ASSERT_FALSE(box.empty());
      expectSamePoints(mesh, box, what + " faces " + faces[0] + " spacing " + num17(spacing_m));
      for (const auto& p : mesh) EXPECT_EQ(p.name.rfind("mesh/0/mesh/", 0), 0u) << p.name;
    }
  }
}

TEST(LinkContactPoints, BoxMeshInObjAsciiAndBinaryStlGivesTheBoxRulesPoints) {
  const BoxMesh m = boxMesh(kBoxSize_m);
  const std::string dir = meshDir();
  const std::string obj = writeObj(dir + "/box.obj", m.v, m.tri);
  const std::string ascii = writeAsciiStl(dir + "/box_ascii.stl", m);
  const std::string binary = writeBinaryStl(dir + "/box_binary.STL", m);  // extension case-insensitive
  for (const std::string& f : {obj, ascii, binary}) {
    const HandDescription d = parseUrdfString(twoLinkUrdf(meshXml(f)), "box.urdf");
    expectBoxRule(d, f);
  }
}

TEST(LinkContactPoints, AllFacesIsTheSixFacesOfABox) {
  const HandDescription d = parseUrdfString(twoLinkUrdf(meshXml(meshDir() + "/none.obj")), "all.urdf");
  LinkContactSampling s;
  s.spacing_m = 0.01;
  s.box_faces = {"all"};
  const auto all = linkContactPoints(d, "box", s);
  s.box_faces = {"+x", "-x", "+y", "-y", "+z", "-z"};
  const auto six = linkContactPoints(d, "box", s);
  ASSERT_EQ(all.size(), six.size());
  for (size_t k = 0; k < all.size(); ++k) EXPECT_EQ(all[k].p_L, six[k].p_L) << six[k].name;
}

TEST(LinkContactPoints, MeshScaleIsAppliedPerAxis) {
  // a unit cube in the file, scaled to kBoxSize_m by a non-uniform <mesh scale>
  const BoxMesh unit = boxMesh(SimTK::Vec3(1));
  const std::string obj = writeObj(meshDir() + "/unit_cube.obj", unit.v, unit.tri);
  const std::string scale = num17(kBoxSize_m[0]) + " " + num17(kBoxSize_m[1]) + " " + num17(kBoxSize_m[2]);
  const HandDescription d = parseUrdfString(twoLinkUrdf(meshXml(obj, scale)), "scaled.urdf");
  EXPECT_EQ(d.links[d.findLink("mesh")].collisions.at(0).mesh_scale, kBoxSize_m);
  expectBoxRule(d, "scaled unit cube");
  // without the scale the unit cube's points are not the box's
  const HandDescription unscaled = parseUrdfString(twoLinkUrdf(meshXml(obj)), "unscaled.urdf");
  LinkContactSampling s;
  s.spacing_m = 0.01;
  EXPECT_NE(linkContactPoints(unscaled, "mesh", s).size(), linkContactPoints(unscaled, "box", s).size());
}

TEST(LinkContactPoints, RelativeAndPackageMeshPathsResolve) {
  const BoxMesh m = boxMesh(kBoxSize_m);
  const std::string root = meshDir() + "/ros";
  fs::create_directories(root + "/my_hand/meshes");
  writeBinaryStl(root + "/my_hand/meshes/box.stl", m);
  // relative to the URDF's directory (base_dir)
  const HandDescription rel = parseUrdfString(twoLinkUrdf(meshXml("meshes/box.stl")), "rel.urdf", root + "/my_hand");
  EXPECT_TRUE(rel.warnings.empty());
  EXPECT_EQ(rel.links[rel.findLink("mesh")].collisions.at(0).mesh_path, root + "/my_hand/meshes/box.stl");
  expectBoxRule(rel, "relative path");
  // package:// through $ROS_PACKAGE_PATH
  const char* old = std::getenv("ROS_PACKAGE_PATH");
  const std::string saved = old ? old : "";
  setenv("ROS_PACKAGE_PATH", root.c_str(), 1);
  const HandDescription pkg = parseUrdfString(twoLinkUrdf(meshXml("package://my_hand/meshes/box.stl")), "pkg.urdf");
  if (old) setenv("ROS_PACKAGE_PATH", saved.c_str(), 1); else unsetenv("ROS_PACKAGE_PATH");
  EXPECT_TRUE(pkg.warnings.empty());
  expectBoxRule(pkg, "package://");
}

// Regular N-gon prism of circumradius R (vertices on the circle) and length L along z.
std::string writePrismObj(const std::string& path, int N, double R, double L) {
  std::vector<SimTK::Vec3> v;
  for (int k = 0; k < N; ++k)
    for (double z : {-L / 2, L / 2}) v.emplace_back(R * std::cos(2 * M_PI * k / N), R * std::sin(2 * M_PI * k / N), z);
  return writeObj(path, v, {});
}

std::string rollerUrdf(const std::string& geometry_xml) {
  return R"(<robot name="roller"><link name="base"/>)"
         R"(<link name="roller"><inertial><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>)"
         "<collision><geometry>" + geometry_xml + "</geometry></collision></link>"
         R"(<joint name="roll" type="continuous"><parent link="base"/><child link="roller"/><axis xyz="0 0 1"/></joint></robot>)";
}

// Largest point normal force of the roller pressed δ into the floor y = -(R - δ) at roll angle φ (N).
struct Pressed {
  double max_fn_N = 0;
  int in_contact = 0;
  double z_span_m = 0;  // axial extent (z_L) of the points in contact
};

std::vector<Pressed> pressOntoFloor(const HandDescription& d, const LinkContactSampling& s, double R, double delta_m,
                                    double Ke, const std::vector<double>& roll_rad) {
  ModelOptions o;
  o.gravity_W = SimTK::Vec3(0);
  HandModel model(d, o);
  ContactMaterial mat;
  mat.stiffness_N_per_m = Ke;
  mat.damping_N_s_per_m = 0;
  ContactOptions copt;
  copt.friction = false;
  ContactModel contact(model, {makeWall("floor", SimTK::Vec3(0, -(R - delta_m), 0), SimTK::UnitVec3(0, 1, 0), mat)},
                       linkContactPoints(d, "roller", s), copt);
  model.finalize();
  SimTK::State state = model.makeState();
  std::vector<Pressed> out;
  for (double phi : roll_rad) {
    SimTK::Vector q(1, phi), u(1, 0.0);
    setActuatedQ(model, state, q);
    setActuatedU(model, state, u);
    model.system().realize(state, SimTK::Stage::Velocity);
    Pressed p;
    const std::vector<ContactReport> reports = contact.report(state);  // one object: pair k = point k
    double z_lo = INFINITY, z_hi = -INFINITY;
    for (size_t k = 0; k < reports.size(); ++k) {
      p.max_fn_N = std::max(p.max_fn_N, reports[k].normal_force_N);
      if (!reports[k].active) continue;
      ++p.in_contact;
      z_lo = std::min(z_lo, contact.points()[k].p_L[2]);
      z_hi = std::max(z_hi, contact.points()[k].p_L[2]);
    }
    p.z_span_m = p.in_contact > 0 ? z_hi - z_lo : 0;
    out.push_back(p);
  }
  return out;
}

TEST(LinkContactPoints, FinePolygonalPrismTouchesLikeTheCylinderWithinTheSagitta) {
  // Oracle: the cylinder primitive (spheres of radius R on the axis: depth δ exactly)
  // through the same ContactModel. The mesh's spheres sit inside the inscribed prism,
  // so their deepest depth lies in [δ - tol, δ]: facet midlines are a sagitta
  // s = R (1 - cos(π/N)) inside the circle, and a facet tilted by up to π/N reaches
  // at most R sin²(π/N) = s (1 + cos(π/N)) less deep (sphere radius r <= the facet's half width).
  const double R = 0.01, L = 0.04, delta_m = 2e-4, Ke = 1e4;
  const int N = 64;
  const double sagitta_m = R * (1 - std::cos(M_PI / N));
  const double depth_tol_m = sagitta_m * (1 + std::cos(M_PI / N));
  LinkContactSampling s;
  s.spacing_m = 0.01;
  s.box_sphere_radius_m = 0.001;
  s.box_faces = {"all"};
  const HandDescription mesh = parseUrdfString(rollerUrdf(meshXml(writePrismObj(meshDir() + "/prism64.obj", N, R, L))), "m.urdf");
  const HandDescription cyl =
      parseUrdfString(rollerUrdf("<cylinder radius=\"" + num17(R) + "\" length=\"" + num17(L) + "\"/>"), "c.urdf");
  std::vector<double> roll;
  for (int k = 0; k <= 16; ++k) roll.push_back(k * (2 * M_PI / N) / 16);  // a vertex, then a facet, at the bottom
  const auto pm = pressOntoFloor(mesh, s, R, delta_m, Ke, roll), pc = pressOntoFloor(cyl, s, R, delta_m, Ke, roll);
  for (size_t k = 0; k < roll.size(); ++k) {
    ASSERT_GT(pc[k].max_fn_N, 0);
    EXPECT_NEAR(pc[k].max_fn_N, Ke * delta_m, Ke * kGeomTol);  // the primitive is exact
    EXPECT_LE(pm[k].max_fn_N, pc[k].max_fn_N + Ke * kGeomTol) << "roll " << roll[k];
    EXPECT_GE(pm[k].max_fn_N, pc[k].max_fn_N - Ke * depth_tol_m) << "roll " << roll[k];
    // the pressed strip carries a line of spheres along the prism, spanning at least the
    // primitive's stations (L - 2R): a facet narrower than 2r is not reduced to its centroid
    EXPECT_GE(pm[k].z_span_m, pc[k].z_span_m) << "roll " << roll[k];
  }
  EXPECT_NEAR(pc[0].z_span_m, L - 2 * R, kGeomTol);
}

std::string errorOf(const HandDescription& d, const std::string& link) {
  try {
    linkContactPoints(d, link, {});
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(LinkContactPoints, BadMeshesNameTheLinkAndTheFile) {
  const std::string dir = meshDir();
  // empty OBJ
  const std::string empty = dir + "/empty.obj";
  std::ofstream(empty) << "# nothing here\n";
  std::string e = errorOf(parseUrdfString(twoLinkUrdf(meshXml(empty)), "e.urdf"), "mesh");
  EXPECT_NE(e.find("link 'mesh'"), std::string::npos) << e;
  EXPECT_NE(e.find(empty), std::string::npos) << e;
  EXPECT_NE(e.find("empty"), std::string::npos) << e;
  // flat: all vertices in a plane
  const std::string flat = writeObj(dir + "/flat.obj", {{0, 0, 0}, {0.01, 0, 0}, {0.01, 0.01, 0}, {0, 0.01, 0}}, {});
  e = errorOf(parseUrdfString(twoLinkUrdf(meshXml(flat)), "f.urdf"), "mesh");
  EXPECT_NE(e.find("link 'mesh'"), std::string::npos) << e;
  EXPECT_NE(e.find(flat), std::string::npos) << e;
  EXPECT_NE(e.find("coplanar"), std::string::npos) << e;
  // a zero scale flattens a solid
  e = errorOf(parseUrdfString(twoLinkUrdf(meshXml(writeObj(dir + "/cube0.obj", boxMesh(SimTK::Vec3(1)).v, {}), "1 0 1")), "z.urdf"), "mesh");
  EXPECT_NE(e.find("scale"), std::string::npos) << e;
  // an unsupported format that exists
  const std::string dae = dir + "/hand.dae";
  std::ofstream(dae) << "<COLLADA/>\n";
  e = errorOf(parseUrdfString(twoLinkUrdf(meshXml(dae)), "d.urdf"), "mesh");
  EXPECT_NE(e.find("link 'mesh'"), std::string::npos) << e;
  EXPECT_NE(e.find(dae), std::string::npos) << e;
  EXPECT_NE(e.find("accepted: .obj, .stl (ASCII or binary)"), std::string::npos) << e;
  // a missing file: the loader skips it with a warning naming link and file
  const std::string missing = dir + "/no_such_mesh.stl";
  const HandDescription d = parseUrdfString(twoLinkUrdf(meshXml(missing)), "m.urdf");
  EXPECT_TRUE(d.links[d.findLink("mesh")].collisions.empty());
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_NE(d.warnings[0].find("link 'mesh'"), std::string::npos) << d.warnings[0];
  EXPECT_NE(d.warnings[0].find(missing), std::string::npos) << d.warnings[0];
  EXPECT_TRUE(linkContactPoints(d, "mesh", {}).empty());
}

}  // namespace
}  // namespace handsim

