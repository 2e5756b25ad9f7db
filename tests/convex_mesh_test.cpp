// Convex mesh objects (contact/convex_mesh.h): OBJ / ASCII STL / binary STL
// vertices, the Qhull H-representation, the plane-distance surface query
// against the analytic box, uniform-solid mass properties against closed forms
// (box, right tetrahedron, parallel-axis shift) and bad input.
#include "contact/convex_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "contact/contact_object.h"

namespace fs = std::filesystem;

namespace handsim {
namespace {

constexpr double kGeomTol = 1e-12;    // m: plane offsets, distances, centroids (mm-sized data scaled to m)
constexpr double kRelTol = 1e-12;     // relative: volume, mass, inertia
constexpr double kMassKg = 0.3;

const std::string kMeshDir = std::string(HANDSIM_TEST_DATA_DIR) + "/meshes/";
const SimTK::Vec3 kBoxHalf_m(0.010, 0.015, 0.020);  // tests/data/meshes/box_20x30x40.*

std::string tempPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "handsim_convex_mesh_test";
  fs::create_directories(dir);
  return (dir / (testing::UnitTest::GetInstance()->current_test_info()->name() + ("_" + name))).string();
}

// Binary STL of the 20 x 30 x 40 mm box (mm), its own triangulation; a header
// starting with "solid" (as some exporters write) must still read as binary.
std::string writeBinaryBoxStl() {
  const std::string path = tempPath("box.stl");
  std::ofstream out(path, std::ios::binary);
  char header[80] = {};
  const std::string text = "solid written by convex_mesh_test (binary)";
  std::copy(text.begin(), text.end(), header);
  out.write(header, 80);
  auto u32 = [&](std::uint32_t v) {
    const unsigned char b[4] = {static_cast<unsigned char>(v), static_cast<unsigned char>(v >> 8),
                                static_cast<unsigned char>(v >> 16), static_cast<unsigned char>(v >> 24)};
    out.write(reinterpret_cast<const char*>(b), 4);
  };
  auto f32 = [&](float f) {
    std::uint32_t bits;
    std::memcpy(&bits, &f, 4);
    u32(bits);
  };
  auto corner = [](int k) {
    return std::array<float, 3>{k & 4 ? 10.f : -10.f, k & 2 ? 15.f : -15.f, k & 1 ? 20.f : -20.f};
  };
  const int quads[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  u32(12);
  for (const auto& q : quads)
    for (const std::array<int, 3>& tri : {std::array<int, 3>{q[0], q[1], q[2]}, std::array<int, 3>{q[0], q[2], q[3]}}) {
      for (int i = 0; i < 3; ++i) f32(0);  // normal: unused
      for (int v : tri)
        for (float x : corner(v)) f32(x);
      out.put(0).put(0);
    }
  return path;
}

ContactObjectSpec boxSpec() {
  ContactObjectSpec s;
  s.name = "box";
  s.shape = ObjectShape::Box;
  s.box_half_extents_m = kBoxHalf_m;
  s.mass_kg = kMassKg;
  return s;
}

ContactObjectSpec meshSpec(std::shared_ptr<const ConvexMesh> mesh) {
  ContactObjectSpec s;
  s.name = "mesh";
  s.shape = ObjectShape::ConvexMesh;
  s.mesh = std::move(mesh);
  s.mass_kg = kMassKg;
  return s;
}

std::string errorOf(const std::string& path) {
  try {
    loadConvexMesh(path);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(ConvexMesh, BoxHullHasSixAxisPlanesAtTheHalfExtents) {
  const auto mesh = loadConvexMesh(kMeshDir + "box_20x30x40.obj");
  ASSERT_EQ(mesh->normals_O.size(), 6u);
  ASSERT_EQ(mesh->offsets_m.size(), 6u);
  EXPECT_EQ(mesh->vertices_O.size(), 8u);
  EXPECT_EQ(mesh->triangles.size(), 12u);  // 6 quads fanned
  int seen[3][2] = {};
  for (size_t i = 0; i < 6; ++i) {
    const SimTK::UnitVec3& n = mesh->normals_O[i];
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(n[k]) > std::abs(n[axis])) axis = k;
    EXPECT_NEAR(std::abs(n[axis]), 1, kGeomTol);
    EXPECT_NEAR(mesh->offsets_m[i], kBoxHalf_m[axis], kGeomTol) << "plane " << i;
    ++seen[axis][n[axis] > 0 ? 1 : 0];
  }
  for (const auto& axis : seen) EXPECT_TRUE(axis[0] == 1 && axis[1] == 1);
  // every vertex satisfies every plane (n·v <= d)
  for (const SimTK::Vec3& v : mesh->vertices_O) EXPECT_LE(meshPlaneDistance(*mesh, v), kGeomTol);
}

TEST(ConvexMesh, SurfaceQueryEqualsTheBoxInsideAndInFaceRegions) {
  const ContactObjectSpec box = boxSpec(), mesh = meshSpec(loadConvexMesh(kMeshDir + "box_20x30x40.obj"));
  validateObject(mesh);
  int inside = 0, face = 0, edge = 0;
  // a 9 x 9 x 9 grid over ±1.6 h: inside, face regions (one gap > 0), edge/corner regions (>= 2 gaps > 0)
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j)
      for (int k = -4; k <= 4; ++k) {
        const SimTK::Vec3 p(0.4 * i * kBoxHalf_m[0] + 1e-4, 0.4 * j * kBoxHalf_m[1] - 2e-4, 0.4 * k * kBoxHalf_m[2] + 3e-4);
        const SurfaceQuery qb = surfaceQuery(box, p), qm = surfaceQuery(mesh, p);
        int outside_axes = 0;
        double max_gap = -INFINITY;
        for (int a = 0; a < 3; ++a) {
          const double gap = std::abs(p[a]) - kBoxHalf_m[a];
          outside_axes += gap > 0 ? 1 : 0;
          max_gap = std::max(max_gap, gap);
        }
        if (outside_axes <= 1) {
          (outside_axes == 0 ? inside : face) += 1;
          EXPECT_NEAR(qm.signed_distance_m, qb.signed_distance_m, kGeomTol) << p;
          for (int a = 0; a < 3; ++a) EXPECT_NEAR(qm.n_O[a], qb.n_O[a], kGeomTol) << p;
        } else {
          ++edge;
          // a lower bound of the Euclidean distance with the exact sign: the largest axis gap
          EXPECT_LE(qm.signed_distance_m, qb.signed_distance_m + kGeomTol) << p;
          EXPECT_GT(qm.signed_distance_m, 0) << p;
          EXPECT_NEAR(qm.signed_distance_m, max_gap, kGeomTol) << p;
        }
      }
  EXPECT_GT(inside, 50);
  EXPECT_GT(face, 50);
  EXPECT_GT(edge, 50);
}

TEST(ConvexMesh, BoxMassPropertiesEqualTheClosedForm) {
  const auto mesh = loadConvexMesh(kMeshDir + "box_20x30x40.obj");
  const double a = 2 * kBoxHalf_m[0], b = 2 * kBoxHalf_m[1], c = 2 * kBoxHalf_m[2];
  EXPECT_NEAR(mesh->volume_m3, a * b * c, kRelTol * a * b * c);
  const SimTK::MassProperties mp = objectMassProperties(meshSpec(mesh));
  EXPECT_NEAR(mp.getMass(), kMassKg, kRelTol * kMassKg);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(mp.getMassCenter()[i], 0, kGeomTol);
  // I_xx = m (b² + c²) / 12 (full edges), no products
  const SimTK::Vec3 expected(kMassKg * (b * b + c * c) / 12, kMassKg * (a * a + c * c) / 12, kMassKg * (a * a + b * b) / 12);
  const SimTK::Inertia I = mp.calcInertia();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(I.getMoments()[i], expected[i], kRelTol * expected[i]) << i;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(I.getProducts()[i], 0, kRelTol * expected[0]) << i;
  // and the analytic box's own mass properties agree
  const SimTK::Inertia Ib = objectMassProperties(boxSpec()).calcInertia();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(I.getMoments()[i], Ib.getMoments()[i], kRelTol * expected[i]);
  EXPECT_NEAR(mesh->max_radius_m, kBoxHalf_m.norm(), kGeomTol);
  EXPECT_NEAR(objectMaxRadius(meshSpec(mesh)), objectMaxRadius(boxSpec()), kGeomTol);
}

TEST(ConvexMesh, TetrahedronCentroidAndInertiaAboutTheFileOrigin) {
  // corner tetrahedron, legs a: V = a³/6, centroid a/4 (1,1,1); about O:
  // ∫x² dm = m a²/10, ∫xy dm = m a²/20 -> I_xx = m a²/5, I_xy = -m a²/20
  const auto mesh = loadConvexMesh(kMeshDir + "tetra_30mm.obj");
  const double a = 0.030;
  EXPECT_EQ(mesh->normals_O.size(), 4u);
  EXPECT_NEAR(mesh->volume_m3, a * a * a / 6, kRelTol * a * a * a);
  const SimTK::MassProperties mp = objectMassProperties(meshSpec(mesh));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(mp.getMassCenter()[i], a / 4, kGeomTol);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(objectCenterOfMass(meshSpec(mesh))[i], a / 4, kGeomTol);
  const SimTK::Inertia I = mp.calcInertia();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(I.getMoments()[i], kMassKg * a * a / 5, kRelTol * kMassKg * a * a);
    EXPECT_NEAR(I.getProducts()[i], -kMassKg * a * a / 20, kRelTol * kMassKg * a * a);
  }
  // farthest vertex from the centroid: (a, 0, 0) and its permutations
  EXPECT_NEAR(mesh->max_radius_m, a * std::sqrt(0.75 * 0.75 + 2 * 0.25 * 0.25), kGeomTol);
}

TEST(ConvexMesh, OffCentreBoxFollowsTheParallelAxisTheorem) {
  // the box's corners shifted by c: centroid c, I_O = I_box + m (|c|² 1 − c cᵀ)
  const SimTK::Vec3 c(0.005, -0.007, 0.011);
  std::vector<SimTK::Vec3> pts;
  for (int k = 0; k < 8; ++k)
    pts.push_back(c + SimTK::Vec3(k & 4 ? kBoxHalf_m[0] : -kBoxHalf_m[0], k & 2 ? kBoxHalf_m[1] : -kBoxHalf_m[1],
                                  k & 1 ? kBoxHalf_m[2] : -kBoxHalf_m[2]));
  const ConvexMesh mesh = convexHullOf(pts, "shifted box");
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(mesh.centroid_O[i], c[i], kGeomTol);
  const SimTK::Inertia I = convexMeshMassProperties(mesh, kMassKg).calcInertia();
  const SimTK::Mat33 Ibox = objectMassProperties(boxSpec()).calcInertia().toMat33();
  SimTK::Mat33 expected = Ibox;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) expected(i, j) += kMassKg * ((i == j ? c.normSqr() : 0.0) - c[i] * c[j]);
  const SimTK::Mat33 got = I.toMat33();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(got(i, j), expected(i, j), kRelTol * expected(0, 0)) << i << j;
  EXPECT_NEAR(mesh.max_radius_m, kBoxHalf_m.norm(), kGeomTol);  // from the centroid, not from O
}

TEST(ConvexMesh, ObjAsciiStlAndBinaryStlGiveIdenticalHulls) {
  const auto obj = loadConvexMesh(kMeshDir + "box_20x30x40.obj");
  const auto ascii = loadConvexMesh(kMeshDir + "box_20x30x40_ascii.stl");
  const auto binary = loadConvexMesh(writeBinaryBoxStl());
  EXPECT_EQ(readMeshVertices(kMeshDir + "box_20x30x40_ascii.stl", 1e-3).size(), 36u);  // 12 triangles, repeats kept
  for (const auto& other : {ascii, binary}) {
    ASSERT_EQ(other->vertices_O.size(), obj->vertices_O.size());
    ASSERT_EQ(other->normals_O.size(), obj->normals_O.size());
    for (size_t k = 0; k < obj->vertices_O.size(); ++k) EXPECT_EQ(other->vertices_O[k], obj->vertices_O[k]) << k;
    for (size_t i = 0; i < obj->normals_O.size(); ++i) {
      EXPECT_EQ(other->normals_O[i].asVec3(), obj->normals_O[i].asVec3()) << i;
      EXPECT_EQ(other->offsets_m[i], obj->offsets_m[i]) << i;
    }
    EXPECT_EQ(other->volume_m3, obj->volume_m3);
    EXPECT_EQ(other->centroid_O, obj->centroid_O);
  }
}

TEST(ConvexMesh, ScaleToMetres) {
  // the same file read as metres (scale 1) is 1000 x larger: volume 1e9 x
  const auto mm = loadConvexMesh(kMeshDir + "box_20x30x40.obj");
  const auto m = loadConvexMesh(kMeshDir + "box_20x30x40.obj", 1.0);
  EXPECT_NEAR(m->volume_m3, 1e9 * mm->volume_m3, kRelTol * m->volume_m3);
}

TEST(ConvexMesh, BadInputNamesTheFileAndLine) {
  testing::internal::CaptureStderr();
  const std::string empty = errorOf(kMeshDir + "empty.obj");
  EXPECT_NE(empty.find("empty.obj"), std::string::npos) << empty;
  EXPECT_NE(empty.find("no vertices"), std::string::npos) << empty;
  const std::string coplanar = errorOf(kMeshDir + "coplanar.obj");
  EXPECT_NE(coplanar.find("coplanar.obj"), std::string::npos) << coplanar;
  EXPECT_NE(coplanar.find("coplanar (no volume)"), std::string::npos) << coplanar;
  const std::string missing = errorOf(kMeshDir + "no_such_mesh.obj");
  EXPECT_NE(missing.find("no_such_mesh.obj"), std::string::npos) << missing;
  EXPECT_NE(missing.find("not found"), std::string::npos) << missing;
  const std::string bad = errorOf(kMeshDir + "bad_line.obj");
  EXPECT_NE(bad.find("bad_line.obj:4:"), std::string::npos) << bad;
  EXPECT_NE(bad.find("'1O'"), std::string::npos) << bad;
  const std::string ext = errorOf(kMeshDir + "box.ply");
  EXPECT_NE(ext.find("unknown mesh extension '.ply'"), std::string::npos) << ext;
  const std::string nan_path = tempPath("nan.obj");
  writeText(nan_path, "v 0 0 0\nv 1 0 0\nv 0 nan 0\nv 0 0 1\n");
  const std::string nan = errorOf(nan_path);
  EXPECT_NE(nan.find(":3: non-finite"), std::string::npos) << nan;
  const std::string colinear_path = tempPath("colinear.obj");
  writeText(colinear_path, "v 0 0 0\nv 1 1 1\nv 2 2 2\nv 3 3 3\nv 5 5 5\n");
  EXPECT_NE(errorOf(colinear_path).find("colinear"), std::string::npos) << errorOf(colinear_path);
  const std::string three_path = tempPath("three.obj");
  writeText(three_path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 0 0\n");
  EXPECT_NE(errorOf(three_path).find("3 distinct vertices"), std::string::npos) << errorOf(three_path);
  const std::string short_path = tempPath("short.obj");
  writeText(short_path, "v 0 0 0\nv 1 0\n");
  EXPECT_NE(errorOf(short_path).find("short.obj:2:"), std::string::npos) << errorOf(short_path);
  // a binary STL whose header promises more triangles than the file holds
  const std::string truncated = tempPath("truncated.stl");
  {
    std::ofstream out(truncated, std::ios::binary);
    const std::string header(80, 'x');
    out.write(header.data(), 80);
    const unsigned char count[4] = {5, 0, 0, 0};
    out.write(reinterpret_cast<const char*>(count), 4);
    out.write(std::string(50, '\0').data(), 50);
  }
  EXPECT_NE(errorOf(truncated).find("5 triangles"), std::string::npos) << errorOf(truncated);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");  // nothing printed (Qhull is never reached or is silenced)
  // a mesh object without its mesh is refused by validateObject
  try {
    validateObject(meshSpec(nullptr));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mesh"), std::string::npos) << e.what();
  }
}

TEST(ConvexMesh, FreeMeshObjectHasItsCentreOfMassOffTheOrigin) {
  const auto mesh = loadConvexMesh(kMeshDir + "tetra_30mm.obj");
  ContactObjectSpec s = meshSpec(mesh);
  s.free = true;
  validateObject(s);
  EXPECT_EQ(objectShapeFromName("mesh"), ObjectShape::ConvexMesh);
  EXPECT_STREQ(objectShapeName(ObjectShape::ConvexMesh), "mesh");
  const SimTK::MassProperties mp = objectMassProperties(s);
  EXPECT_EQ(mp.getMassCenter(), mesh->centroid_O);
  // central inertia = I_O − m (|c|² 1 − c cᵀ) is positive definite
  const SimTK::Inertia central = mp.calcCentralInertia();
  for (int i = 0; i < 3; ++i) EXPECT_GT(central.getMoments()[i], 0);
}

// OBJ groups (readObjGroups): the vertices each o/g group's faces reference.
std::vector<SimTK::Vec3> sortedMm(std::vector<SimTK::Vec3> v) {
  for (SimTK::Vec3& p : v) p = SimTK::Vec3(std::round(p[0] * 1e3), std::round(p[1] * 1e3), std::round(p[2] * 1e3));
  std::sort(v.begin(), v.end(), [](const SimTK::Vec3& a, const SimTK::Vec3& b) {
    return std::lexicographical_compare(&a[0], &a[0] + 3, &b[0], &b[0] + 3);
  });
  return v;
}

std::vector<SimTK::Vec3> boxCornersMm(double x0, double x1, double y0, double y1, double z0, double z1) {
  std::vector<SimTK::Vec3> c;
  for (double x : {x0, x1})
    for (double y : {y0, y1})
      for (double z : {z0, z1}) c.push_back({x * 1e-3, y * 1e-3, z * 1e-3});
  return sortedMm(c);
}

TEST(ConvexMesh, ObjGroupsCollectTheVerticesOfTheirFaces) {
  // tests/data/meshes/lshape_two_groups.obj: absolute, i/t/n, i//n and negative indices,
  // an `o` line without faces (dropped) and a vertex no face uses (in no group)
  const std::vector<ObjGroup> g = readObjGroups(kMeshDir + "lshape_two_groups.obj", 1e-3);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[0].name, "foot");
  EXPECT_EQ(g[1].name, "post");
  EXPECT_EQ(g[0].line, 6);
  EXPECT_EQ(sortedMm(g[0].vertices), boxCornersMm(0, 60, -10, 10, 0, 20));
  EXPECT_EQ(sortedMm(g[1].vertices), boxCornersMm(0, 20, -10, 10, 20, 60));
  // a file without o/g lines, or without faces, is one group; readMeshVertices is unchanged
  const std::vector<ObjGroup> one = readObjGroups(kMeshDir + "box_20x30x40.obj", 1e-3);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(sortedMm(one[0].vertices), sortedMm(readMeshVertices(kMeshDir + "box_20x30x40.obj", 1e-3)));
  EXPECT_EQ(readMeshVertices(kMeshDir + "lshape_two_groups.obj", 1e-3).size(), 17u);
}

TEST(ConvexMesh, BadObjFacesNameTheFileAndLine) {
  auto errorOfText = [](const std::string& name, const std::string& text) {
    const std::string path = tempPath(name);
    std::ofstream(path) << text;
    try {
      readObjGroups(path, 1e-3);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string cube = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  std::string e = errorOfText("zero.obj", cube + "g a\nf 0 1 2\n");
  EXPECT_NE(e.find("zero.obj:6: vertex index 0 out of range"), std::string::npos) << e;
  e = errorOfText("far.obj", cube + "f 1 2 5\n");
  EXPECT_NE(e.find("far.obj:5: vertex index 5 out of range (4 vertices"), std::string::npos) << e;
  e = errorOfText("back.obj", cube + "f -1 -2 -5\n");
  EXPECT_NE(e.find("back.obj:5: vertex index -5 out of range"), std::string::npos) << e;
  e = errorOfText("two.obj", cube + "f 1 2\n");
  EXPECT_NE(e.find("two.obj:5: expected 'f v1 v2 v3 ...'"), std::string::npos) << e;
  e = errorOfText("word.obj", cube + "f 1 x/2 3\n");
  EXPECT_NE(e.find("word.obj:5: expected a vertex index, got 'x/2'"), std::string::npos) << e;
  e = errorOfText("not_obj.stl", cube);
  EXPECT_NE(e.find("OBJ files only"), std::string::npos) << e;
}

}  // namespace
}  // namespace handsim
