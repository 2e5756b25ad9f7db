// The objects.N section (experiments/object_config.h) for union objects:
// `shape: union` with `parts:`, a shape-mesh OBJ with several o/g groups, the
// conversion to a ContactObjectSpec, the resolved record round-trip, and bad
// input naming file:line and objects.N.parts.K.key.
#include "experiments/object_config.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "contact/contact_object.h"
#include "contact/convex_mesh.h"
#include "experiments/config.h"

namespace handsim {
namespace {

constexpr double kExactTol = 1e-15;  // m: mm in the file scaled to m, poses composed once

struct TempConfig {
  explicit TempConfig(const std::string& text)
      : path(testing::TempDir() + "/" + testing::UnitTest::GetInstance()->current_test_info()->name() +
             ".object_config_test_tmp.yaml") {
    std::ofstream(path) << text;
  }
  ~TempConfig() { std::remove(path.c_str()); }
  std::string path;
};

std::string errorOf(const std::string& text) {
  TempConfig c(text);
  try {
    loadConfig(c.path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

const std::string kHand = "hand:\n  urdf: " + std::string(HANDSIM_SOURCE_DIR) + "/model/hands/planar_finger.urdf\n";
const std::string kContacts = "contacts:\n  - link: tip\n";
const std::string kMeshDir = std::string(HANDSIM_TEST_DATA_DIR) + "/meshes/";

// lines 1-2 are kHand; the object starts on line 3
const std::string kUnion =
    "objects:\n"                                    // 3
    "  - name: ell\n"                               // 4
    "    shape: union\n"                            // 5
    "    position_mm: [100, 0, 0]\n"                // 6
    "    rpy_deg: [0, 0, 90]\n"                     // 7
    "    parts:\n"                                  // 8
    "      - shape: box\n"                          // 9
    "        position_mm: [30, 0, 10]\n"            // 10
    "        size_mm: [60, 20, 20]\n"               // 11
    "      - shape: cylinder\n"                     // 12
    "        position_mm: [10, 0, 40]\n"            // 13
    "        rpy_deg: [90, 0, 0]\n"                 // 14
    "        radius_mm: 10\n"                       // 15
    "        length_mm: 40\n";                      // 16

TEST(ObjectConfig, UnionPartsParseAndConvertToAUnionSpec) {
  TempConfig c(kHand + kUnion + kContacts);
  const Config cfg = loadConfig(c.path);
  ASSERT_EQ(cfg.objects.size(), 1u);
  const ObjectConfig& o = cfg.objects[0];
  ASSERT_EQ(o.parts.size(), 2u);
  EXPECT_EQ(o.parts[1].shape, "cylinder");
  EXPECT_NEAR(o.parts[1].rpy_rad[0], M_PI / 2, kExactTol);
  const ContactObjectSpec s = toContactObjectSpec(o);
  ASSERT_EQ(s.shape, ObjectShape::Union);
  ASSERT_EQ(s.parts.size(), 2u);
  EXPECT_NO_THROW(validateObject(s));
  EXPECT_EQ(s.parts[0].shape, ObjectShape::Box);
  EXPECT_NEAR((s.parts[0].box_half_extents_m - SimTK::Vec3(0.03, 0.01, 0.01)).norm(), 0, kExactTol);
  EXPECT_NEAR((s.parts[0].X_OP.p() - SimTK::Vec3(0.03, 0, 0.01)).norm(), 0, kExactTol);
  EXPECT_EQ(s.parts[1].shape, ObjectShape::Cylinder);
  EXPECT_NEAR(s.parts[1].radius_m, 0.01, kExactTol);
  EXPECT_NEAR(s.parts[1].cylinder_half_length_m, 0.02, kExactTol);
  // rpy (90, 0, 0): the cylinder's axis z_P along −y_O
  EXPECT_NEAR((s.parts[1].X_OP.R() * SimTK::Vec3(0, 0, 1) - SimTK::Vec3(0, -1, 0)).norm(), 0, kExactTol);
  // the object pose: rpy (0, 0, 90) turns O's x onto World y
  EXPECT_NEAR((s.X_WO.R() * SimTK::Vec3(1, 0, 0) - SimTK::Vec3(0, 1, 0)).norm(), 0, kExactTol);
  // a World point 5 mm beyond the box part's far end face (x_O = 60 mm): s = 5 mm, n = +x_O = World +y
  const SimTK::Vec3 p_W = s.X_WO * SimTK::Vec3(0.065, 0, 0.01);
  const SurfaceQuery q = surfaceQuery(s, ~s.X_WO * p_W);
  EXPECT_NEAR(q.signed_distance_m, 0.005, kExactTol);
  EXPECT_NEAR((s.X_WO.R() * q.n_O - SimTK::Vec3(0, 1, 0)).norm(), 0, kExactTol);
}

TEST(ObjectConfig, UnionRecordIsValidInputAndReparsesToTheSameConfig) {
  TempConfig c(kHand + kUnion + kContacts);
  const Config a = loadConfig(c.path);
  const std::string yaml = configToYaml(a);
  EXPECT_NE(yaml.find("parts:"), std::string::npos) << yaml;
  const Config b = parseConfig(YAML::Load(yaml), c.path);
  EXPECT_EQ(configToYaml(b), yaml);
  EXPECT_EQ(configToJson(b), configToJson(a));
  ASSERT_EQ(b.objects[0].parts.size(), 2u);
  EXPECT_EQ(b.objects[0].parts[1].position_m, a.objects[0].parts[1].position_m);
  EXPECT_EQ(b.objects[0].parts[1].rpy_rad, a.objects[0].parts[1].rpy_rad);
  // parts are recorded for a union only: a box's record has no parts key
  TempConfig box(kHand + "objects:\n  - {name: b, shape: box, size_mm: [10, 10, 10], position_mm: [80, 0, 0]}\n" + kContacts);
  EXPECT_EQ(configToYaml(loadConfig(box.path)).find("parts"), std::string::npos);
}

TEST(ObjectConfig, BadUnionInputNamesFileLineAndKey) {
  const std::string file = ".object_config_test_tmp.yaml:";
  // no parts
  std::string e = errorOf(kHand + "objects:\n  - name: u\n    shape: union\n" + kContacts);
  EXPECT_NE(e.find(file + "4: objects.0.parts: required for shape 'union'"), std::string::npos) << e;
  e = errorOf(kHand + "objects:\n  - name: u\n    shape: union\n    parts: []\n" + kContacts);
  EXPECT_NE(e.find(file + "6: objects.0.parts: required for shape 'union'"), std::string::npos) << e;
  // a nested union
  std::string text = kUnion;
  text.replace(text.find("shape: cylinder"), 15, "shape: union");
  e = errorOf(kHand + text + kContacts);
  EXPECT_NE(e.find(file + "12: objects.0.parts.1.shape: a part cannot be a union (no nested unions)"), std::string::npos) << e;
  // a nested parts list is an unknown key of a part
  e = errorOf(kHand + kUnion + "        parts: []\n" + kContacts);
  EXPECT_NE(e.find(file + "17: objects.0.parts.1.parts: unknown key"), std::string::npos) << e;
  // a misspelt part key: the nearest valid one
  text = kUnion;
  text.replace(text.find("radius_mm"), 9, "radius_m");
  e = errorOf(kHand + text + kContacts);
  EXPECT_NE(e.find(file + "15: objects.0.parts.1.radius_m: unknown key; did you mean 'radius_mm'?"), std::string::npos) << e;
  // a part without its size, without a shape, with an unknown shape, a half-space part
  text = kUnion;
  text.erase(text.find("        size_mm: [60, 20, 20]\n"), 30);
  e = errorOf(kHand + text + kContacts);
  EXPECT_NE(e.find("objects.0.parts.0.size_mm: required for a box"), std::string::npos) << e;
  EXPECT_NE(e.find(file + "9:"), std::string::npos) << e;  // the part's first line
  text = kUnion;
  text.erase(text.find("shape: box\n        "), 19);
  e = errorOf(kHand + text + kContacts);
  EXPECT_NE(e.find("objects.0.parts.0.shape: required: box | sphere | cylinder | mesh"), std::string::npos) << e;
  text = kUnion;
  text.replace(text.find("shape: cylinder"), 15, "shape: half_space");
  e = errorOf(kHand + text + kContacts);
  EXPECT_NE(e.find(file + "12: objects.0.parts.1.shape: 'half_space' is not one of: box, sphere, cylinder, mesh"), std::string::npos)
      << e;
  // parts on another shape; mesh_file on a non-mesh part; a mesh part's file error
  e = errorOf(kHand + "objects:\n  - name: b\n    shape: box\n    size_mm: [1, 1, 1]\n    parts:\n      - {shape: sphere, radius_mm: 1}\n" +
              kContacts);
  // (the line of the list's first entry: yaml-cpp marks a block sequence at its first '-')
  EXPECT_NE(e.find(file + "8: objects.0.parts: only used with shape: union (shape is 'box')"), std::string::npos) << e;
  e = errorOf(kHand + kUnion + "        mesh_file: " + kMeshDir + "box_20x30x40.obj\n" + kContacts);
  EXPECT_NE(e.find(file + "17: objects.0.parts.1.mesh_file: only used with shape: mesh"), std::string::npos) << e;
  e = errorOf(kHand + kUnion + "      - shape: mesh\n        mesh_file: " + kMeshDir + "empty.obj\n" + kContacts);
  EXPECT_NE(e.find(file + "18: objects.0.parts.2.mesh_file: "), std::string::npos) << e;
  EXPECT_NE(e.find("no vertices"), std::string::npos) << e;
  e = errorOf(kHand + "objects:\n  - name: u\n    shape: union\n    parts: {shape: box}\n" + kContacts);
  EXPECT_NE(e.find(file + "6: objects.0.parts: expected a list"), std::string::npos) << e;
}

TEST(ObjectConfig, MeshWithSeveralObjGroupsIsAUnionOfTheirHulls) {
  TempConfig c(kHand + "objects:\n  - name: ell\n    shape: mesh\n    mesh_file: " + kMeshDir +
               "lshape_two_groups.obj\n    position_mm: [100, 0, 0]\n" + kContacts);
  const Config cfg = loadConfig(c.path);
  const ObjectConfig& o = cfg.objects[0];
  EXPECT_FALSE(o.mesh);
  const ContactObjectSpec s = toContactObjectSpec(o);
  ASSERT_EQ(s.shape, ObjectShape::Union);
  ASSERT_EQ(s.parts.size(), 2u);
  EXPECT_NO_THROW(validateObject(s));
  // the same L-shape given as two box parts: the same volumes, centre of mass and radius
  TempConfig b(kHand +
               "objects:\n  - name: ell\n    shape: union\n    position_mm: [100, 0, 0]\n    parts:\n"
               "      - {shape: box, position_mm: [30, 0, 10], size_mm: [60, 20, 20]}\n"
               "      - {shape: box, position_mm: [10, 0, 40], size_mm: [20, 20, 40]}\n" +
               kContacts);
  const ContactObjectSpec boxes = toContactObjectSpec(loadConfig(b.path).objects[0]);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(objectCenterOfMass(s)[i], objectCenterOfMass(boxes)[i], kExactTol);
  EXPECT_NEAR(objectMaxRadius(s), objectMaxRadius(boxes), kExactTol);
  for (size_t k = 0; k < 2; ++k) EXPECT_NEAR(partVolume(s.parts[k]), partVolume(boxes.parts[k]), 1e-18);
  // the record keeps mesh_file (no parts); it reparses to the same union
  const std::string yaml = configToYaml(cfg);
  EXPECT_EQ(yaml.find("parts"), std::string::npos) << yaml;
  EXPECT_EQ(toContactObjectSpec(parseConfig(YAML::Load(yaml), c.path).objects[0]).parts.size(), 2u);
  // a one-group file stays one convex mesh
  TempConfig one(kHand + "objects:\n  - name: b\n    shape: mesh\n    mesh_file: " + kMeshDir +
                 "box_20x30x40.obj\n    position_mm: [100, 0, 0]\n" + kContacts);
  const Config single_cfg = loadConfig(one.path);
  const ObjectConfig& single = single_cfg.objects[0];
  ASSERT_TRUE(single.mesh);
  EXPECT_TRUE(single.parts.empty());
  EXPECT_EQ(toContactObjectSpec(single).shape, ObjectShape::ConvexMesh);
}

}  // namespace
}  // namespace handsim
