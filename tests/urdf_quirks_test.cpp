// URDF files as vendors and ROS packages publish them (tests/data/urdf_quirks/):
// each quirk is accepted with the numbers it says, or rejected naming the element.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "model/hand_model.h"
#include "model/model_error.h"
#include "model/urdf_loader.h"
#include "tests/experiments_test_util.h"

namespace handsim {

inline std::string kQuirksDir() { return std::string(HANDSIM_TEST_DATA_DIR) + "/urdf_quirks/"; }

namespace {

const std::string kQuirks = kQuirksDir();
constexpr double kParseTol = 1e-15;  // numbers are parsed, not computed

const JointSpec& joint(const HandDescription& d, const std::string& n) {
  const int i = d.findJoint(n);
  EXPECT_GE(i, 0) << n;
  return d.joints.at(i);
}
const LinkSpec& link(const HandDescription& d, const std::string& n) {
  const int i = d.findLink(n);
  EXPECT_GE(i, 0) << n;
  return d.links.at(i);
}

std::string rejection(const std::string& file) {
  try {
    loadUrdfFile(kQuirks + file);
  } catch (const ModelError& e) {
    return e.what();
  }
  ADD_FAILURE() << file << " was accepted";
  return "";
}

TEST(UrdfQuirks, XacroOutputWithJointsFirstAndUnknownElementsParses) {
  unsetenv("ROS_PACKAGE_PATH");
  const HandDescription d = loadUrdfFile(kQuirks + "vendor_xacro.urdf");
  EXPECT_EQ(d.name, "vendor_hand");
  EXPECT_EQ(d.root_link, "palm");
  ASSERT_EQ(d.links.size(), 4u);
  ASSERT_EQ(d.joints.size(), 3u);
  // tree order whatever the file order: palm, proximal, distal, tip
  EXPECT_EQ(d.links[0].name, "palm");
  EXPECT_EQ(d.joints[0].name, "knuckle");
  EXPECT_EQ(d.joints[2].name, "tip_follow");
  // origin split over lines with runs of spaces
  const JointSpec& knuckle = joint(d, "knuckle");
  EXPECT_NEAR(knuckle.X_PJ.p()[0], 0.01, kParseTol);
  EXPECT_NEAR(knuckle.X_PJ.p()[1], 0.02, kParseTol);
  EXPECT_NEAR(knuckle.X_PJ.p()[2], 0.03, kParseTol);
  // continuous without <limit>: no limits, effort "not given", damping kept
  EXPECT_EQ(knuckle.type, JointType::Continuous);
  EXPECT_FALSE(knuckle.has_limits);
  EXPECT_EQ(knuckle.effort, 0.0);
  EXPECT_NEAR(knuckle.damping, 0.05, kParseTol);
  // a mass written with a tab and a trailing space
  EXPECT_NEAR(link(d, "proximal").mass_kg, 0.05, kParseTol);
  EXPECT_NEAR(link(d, "proximal").p_LCom[0], 0.02, kParseTol);
  // effort="0" velocity="0": accepted as "not given"; axis normalised
  const JointSpec& middle = joint(d, "middle");
  EXPECT_TRUE(middle.has_limits);
  EXPECT_EQ(middle.effort, 0.0);
  EXPECT_EQ(middle.velocity, 0.0);
  EXPECT_NEAR(middle.upper, 1.5, kParseTol);
  EXPECT_NEAR(middle.axis_J[2], 1.0, kParseTol);
  // <mimic joint="middle"/>: multiplier 1, offset 0
  const JointSpec& follow = joint(d, "tip_follow");
  ASSERT_TRUE(follow.mimic.present);
  EXPECT_EQ(follow.mimic.leader, "middle");
  EXPECT_EQ(follow.mimic.multiplier, 1.0);
  EXPECT_EQ(follow.mimic.offset, 0.0);
  EXPECT_NEAR(follow.effort, 1.5, kParseTol);
}

TEST(UrdfQuirks, UnresolvablePackageMeshesAreSkippedWithAWarning) {
  unsetenv("ROS_PACKAGE_PATH");
  const HandDescription d = loadUrdfFile(kQuirks + "vendor_xacro.urdf");
  // palm: the package:// mesh is dropped, the box stays
  const LinkSpec& palm = link(d, "palm");
  ASSERT_EQ(palm.collisions.size(), 1u);
  EXPECT_EQ(palm.collisions[0].kind, CollisionShape::Kind::Box);
  EXPECT_NEAR(palm.collisions[0].box_size_m[0], 0.08, kParseTol);
  EXPECT_TRUE(link(d, "proximal").collisions.empty());
  // one warning per skipped mesh, naming link, element and file (visual meshes are ignored)
  ASSERT_EQ(d.warnings.size(), 2u);
  EXPECT_NE(d.warnings[0].find("link 'palm' <collision><mesh"), std::string::npos) << d.warnings[0];
  EXPECT_NE(d.warnings[0].find("package://vendor_description/meshes/palm_collision.stl"), std::string::npos);
  EXPECT_NE(d.warnings[1].find("link 'proximal'"), std::string::npos) << d.warnings[1];
  // kinematics and dynamics build without the meshes
  HandModel model(d, ModelOptions{});
  model.finalize();
  EXPECT_EQ(model.numActuated(), 2);  // knuckle, middle (tip_follow mimics middle)
}

TEST(UrdfQuirks, PackageMeshIsFoundThroughRosPackagePath) {
  const std::string root = testing::TempDir() + "/ros_ws";
  std::filesystem::create_directories(root + "/vendor_description/meshes");
  for (const char* f : {"palm_collision.stl", "proximal.stl"})
    std::ofstream(root + "/vendor_description/meshes/" + f) << "solid s\nendsolid s\n";
  setenv("ROS_PACKAGE_PATH", ("/nonexistent:" + root).c_str(), 1);
  const HandDescription d = loadUrdfFile(kQuirks + "vendor_xacro.urdf");
  unsetenv("ROS_PACKAGE_PATH");
  EXPECT_TRUE(d.warnings.empty());
  ASSERT_EQ(link(d, "palm").collisions.size(), 2u);
  EXPECT_EQ(link(d, "palm").collisions[0].mesh_path, root + "/vendor_description/meshes/palm_collision.stl");
}

TEST(UrdfQuirks, RelativeMeshPathsResolveAgainstTheUrdfDirectory) {
  const HandDescription d = loadUrdfFile(kQuirks + "local_mesh.urdf");
  const LinkSpec& base = link(d, "base");
  ASSERT_EQ(base.collisions.size(), 1u);
  EXPECT_EQ(base.collisions[0].mesh_path, kQuirks + "meshes/finger.stl");
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_NE(d.warnings[0].find("meshes/missing.stl"), std::string::npos) << d.warnings[0];
}

TEST(UrdfQuirks, RevoluteWithoutLimitIsRejectedNamingTheJoint) {
  const std::string msg = rejection("revolute_without_limit.urdf");
  EXPECT_NE(msg.find("bad_joint"), std::string::npos) << msg;
  EXPECT_NE(msg.find("revolute_without_limit.urdf"), std::string::npos) << msg;
}

TEST(UrdfQuirks, NonNumericOriginIsRejectedNamingTheElement) {
  const std::string msg = rejection("bad_number.urdf");
  EXPECT_NE(msg.find("zero"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bad_number.urdf"), std::string::npos) << msg;
}

TEST(UrdfQuirks, NegativeEffortIsRejectedNamingTheJoint) {
  const std::string msg = rejection("negative_effort.urdf");
  EXPECT_NE(msg.find("joint 'weak_joint' <limit effort>"), std::string::npos) << msg;
}

}  // namespace
}  // namespace handsim

namespace handsim {
namespace {

// Regression (fuzz_urdf): urdfdom accepts a joint whose parent is its own child; the
// link then hung from nothing and was silently dropped (and its memory leaked).
TEST(UrdfQuirks, JointLoopIsRejectedNamingTheLinkAndJoint) {
  const std::string msg = rejection("joint_loop.urdf");
  EXPECT_NE(msg.find("joint 'j2': its parent and child are the same link 'link2'"), std::string::npos) << msg;
}

}  // namespace
}  // namespace handsim

TEST(UrdfQuirksCli, HandsimModelPrintsTheWarningsAndTheSummary) {
  unsetenv("ROS_PACKAGE_PATH");
  const handsim::test::CliResult r = handsim::test::runCli("model " + handsim::kQuirksDir() + "vendor_xacro.urdf");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("handsim: warning: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("palm_collision.stl"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"name\": \"vendor_hand\""), std::string::npos) << r.out;
}
