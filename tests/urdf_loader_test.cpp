// URDF loader: good files parse exactly; every bad-input case names the element.
#include "model/urdf_loader.h"

#include <gtest/gtest.h>

#include "model/model_error.h"
#include "tests/test_util.h"

using namespace handsim;

namespace {

// A one-link revolute arm with pluggable fragments.
std::string arm(const std::string& link2_inertial =
                    R"(<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>)",
                const std::string& joint_extra = R"(<limit lower="-1" upper="1" effort="1" velocity="1"/>)",
                const std::string& parent = "base") {
  return R"(<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <joint name="shoulder" type="revolute">
    <parent link=")" + parent + R"("/><child link="upper"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>)" + joint_extra + R"(
  </joint>
  <link name="upper">)" + link2_inertial + R"(</link>
</robot>)";
}

std::string errorOf(const std::string& xml) {
  try {
    parseUrdfString(xml, "test.urdf");
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(UrdfLoader, ParsesShippedBarrettHand) {
  const HandDescription& d = test::barrettDescription();
  EXPECT_EQ(d.name, "barrett_bh8");
  EXPECT_EQ(d.root_link, "palm");
  const int j3 = d.findJoint("f2_j3");
  ASSERT_GE(j3, 0);
  EXPECT_TRUE(d.joints[j3].mimic.present);
  EXPECT_EQ(d.joints[j3].mimic.leader, "f2_j2");
  EXPECT_DOUBLE_EQ(d.joints[j3].mimic.multiplier, 1.0 / 3.0);
  EXPECT_NEAR(d.joints[j3].upper, 48.0 * M_PI / 180, 1e-15);
  // parents come before children
  for (const auto& j : d.joints) {
    EXPECT_LT(d.findLink(j.parent), d.findLink(j.child)) << j.name;
  }
}

TEST(UrdfLoader, InertialFrameRotationIsApplied) {
  // Inertia diag(1, 2, 2.5) in a frame turned 90° about z: in the link frame it is diag(2, 1, 2.5).
  const std::string xml = arm(
      R"(<inertial><origin xyz="0.1 0.2 0.3" rpy="0 0 1.5707963267948966"/><mass value="2"/>
         <inertia ixx="1" ixy="0" ixz="0" iyy="2" iyz="0" izz="2.5"/></inertial>)");
  const HandDescription d = parseUrdfString(xml, "rot.urdf");
  const LinkSpec& l = d.links[d.findLink("upper")];
  const double tol = 1e-15;
  EXPECT_NEAR(l.p_LCom[0], 0.1, tol);
  EXPECT_NEAR(l.p_LCom[2], 0.3, tol);
  const SimTK::Mat33 I = l.I_Com_L.toMat33();
  EXPECT_NEAR(I(0, 0), 2, 1e-14);
  EXPECT_NEAR(I(1, 1), 1, 1e-14);
  EXPECT_NEAR(I(2, 2), 2.5, 1e-14);
  EXPECT_NEAR(I(0, 1), 0, 1e-14);
}

TEST(UrdfLoader, MalformedXmlNamesTheFile) {
  const std::string msg = errorOf("<robot name='x'><link name='a'></robot");
  EXPECT_NE(msg.find("test.urdf"), std::string::npos) << msg;
}

TEST(UrdfLoader, MissingParentLinkNamesIt) {
  const std::string msg = errorOf(arm(
      R"(<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>)",
      R"(<limit lower="-1" upper="1" effort="1" velocity="1"/>)", "no_such_link"));
  EXPECT_NE(msg.find("no_such_link"), std::string::npos) << msg;
  EXPECT_NE(msg.find("test.urdf"), std::string::npos) << msg;
}

TEST(UrdfLoader, UnknownMimicLeaderNamesJointAndLeader) {
  const std::string msg = errorOf(arm(
      R"(<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>)",
      R"(<limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="ghost" multiplier="2"/>)"));
  EXPECT_NE(msg.find("shoulder"), std::string::npos) << msg;
  EXPECT_NE(msg.find("ghost"), std::string::npos) << msg;
}

TEST(UrdfLoader, MimicCycleIsRejected) {
  const std::string xml = R"(<robot name="c"><link name="b"/>
    <joint name="a1" type="continuous"><parent link="b"/><child link="l1"/><axis xyz="0 0 1"/><mimic joint="a2"/></joint>
    <link name="l1"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
    <joint name="a2" type="continuous"><parent link="l1"/><child link="l2"/><axis xyz="0 0 1"/><mimic joint="a1"/></joint>
    <link name="l2"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
    </robot>)";
  const std::string msg = errorOf(xml);
  EXPECT_NE(msg.find("cycle"), std::string::npos) << msg;
}

TEST(UrdfLoader, NonPositiveMassNamesLinkAndElement) {
  const std::string msg =
      errorOf(arm(R"(<inertial><mass value="-0.5"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>)"));
  EXPECT_NE(msg.find("link 'upper'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("mass"), std::string::npos) << msg;
  const std::string zero =
      errorOf(arm(R"(<inertial><mass value="0"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>)"));
  EXPECT_NE(zero.find("mass"), std::string::npos) << zero;
}

TEST(UrdfLoader, NonPositiveDefiniteInertiaNamesLinkWhenStrict) {
  UrdfOptions strict;
  strict.inertia = InertiaPolicy::Strict;
  std::string msg;
  try {
    parseUrdfString(arm(R"(<inertial><mass value="1"/><inertia ixx="1" ixy="2" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>)"),
                    "test.urdf", "", strict);
  } catch (const ModelError& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("link 'upper'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("positive definite"), std::string::npos) << msg;
  // an unphysical tensor (triangle inequality): repaired by default (tests/inertia_repair_test.cpp)
  EXPECT_EQ(errorOf(arm(R"(<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="5"/></inertial>)")), "");
}

TEST(UrdfLoader, LowerAboveUpperNamesJoint) {
  const std::string msg = errorOf(arm(
      R"(<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>)",
      R"(<limit lower="1" upper="-1" effort="1" velocity="1"/>)"));
  EXPECT_NE(msg.find("joint 'shoulder'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("lower"), std::string::npos) << msg;
}

TEST(UrdfLoader, MasslessMovingTerminalLinkIsAnError) {
  const std::string msg = errorOf(arm(""));
  EXPECT_NE(msg.find("link 'upper'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("<inertial>"), std::string::npos) << msg;
}

TEST(UrdfLoader, MasslessLinksAllowedWhereValid) {
  // Massless root, and a massless intermediate link with a massive child.
  const std::string xml = R"(<robot name="ok"><link name="b"/>
    <joint name="a1" type="continuous"><parent link="b"/><child link="l1"/><axis xyz="0 0 1"/></joint>
    <link name="l1"/>
    <joint name="a2" type="continuous"><parent link="l1"/><child link="l2"/><origin xyz="1 0 0"/><axis xyz="0 0 1"/></joint>
    <link name="l2"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
    </robot>)";
  EXPECT_NO_THROW(parseUrdfString(xml, "ok.urdf"));
}

TEST(UrdfLoader, MissingFileNamesPath) {
  try {
    loadUrdfFile("/nonexistent/hand.urdf");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/hand.urdf"), std::string::npos);
  }
}

// Regression (hostile input): joints that do not form a tree are refused with the joints
// named, not followed into a stack overflow (a child that is an ancestor, a joint whose
// parent is its child) or listed twice (a link with two parent joints).
namespace {
std::string urdfError(const std::string& corpus_file) {
  try {
    loadUrdfFile(std::string(HANDSIM_SOURCE_DIR) + "/tests/fuzz/corpus/urdf/" + corpus_file);
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(UrdfLoader, RefusesJointsThatDoNotFormATree) {
  // tip -> link1 (link1's ancestor): link1 then has two parents, j1 and j3
  const std::string back = urdfError("loop_child_is_ancestor.urdf");
  EXPECT_NE(back.find("link 'link1' has two parent joints, 'j1' and 'j3'"), std::string::npos) << back;
  // a -> b -> c -> a beside the tree: a loop, its joints named
  const std::string loop = urdfError("loop_detached_cycle.urdf");
  EXPECT_NE(loop.find("joints form a loop through link 'a' (joints jca, jbc, jab)"), std::string::npos) << loop;
  const std::string self = urdfError("loop_self.urdf");
  EXPECT_NE(self.find("joint 'jself'"), std::string::npos) << self;
  EXPECT_NE(self.find("same link 'l1'"), std::string::npos) << self;
  const std::string two = urdfError("two_parents.urdf");
  EXPECT_NE(two.find("link 'b' has two parent joints"), std::string::npos) << two;
  EXPECT_NE(two.find("'jab'"), std::string::npos) << two;
  EXPECT_NE(two.find("'jb'"), std::string::npos) << two;
}

// A chain of 3,000 links loads (no recursion deep enough to overflow), and more links
// than the loader's bound are refused with the bound in the message.
TEST(UrdfLoader, LongChainsLoadAndTheLinkCountIsBounded) {
  auto chain = [](int n) {
    std::string x = "<robot name=\"c\">";
    for (int i = 0; i <= n; ++i)
      x += "<link name=\"l" + std::to_string(i) +
           "\"><inertial><mass value=\"0.01\"/><inertia ixx=\"1e-6\" ixy=\"0\" ixz=\"0\" iyy=\"1e-6\" iyz=\"0\" izz=\"1e-6\"/></inertial></link>";
    for (int i = 0; i < n; ++i)
      x += "<joint name=\"j" + std::to_string(i) + "\" type=\"fixed\"><parent link=\"l" + std::to_string(i) +
           "\"/><child link=\"l" + std::to_string(i + 1) + "\"/></joint>";
    return x + "</robot>";
  };
  const HandDescription d = parseUrdfString(chain(3000), "chain.urdf");
  EXPECT_EQ(d.links.size(), 3001u);
  EXPECT_EQ(d.joints.back().child, "l3000");
  try {
    parseUrdfString(chain(5000), "long.urdf");
    ADD_FAILURE() << "5001 links accepted";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("at most 4096"), std::string::npos) << e.what();
  }
}

// A control character in a name (it would break the CSV header and the viewer's JSON).
TEST(UrdfLoader, RefusesControlCharactersInNames) {
  const std::string xml = "<robot name=\"r\"><link name=\"base\"/><joint name=\"a&#10;b\" type=\"fixed\"><parent link=\"base\"/>"
                          "<child link=\"l\"/></joint><link name=\"l\"/></robot>";
  try {
    parseUrdfString(xml, "names.urdf");
    ADD_FAILURE() << "accepted";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("control character"), std::string::npos) << e.what();
  }
}
