// Contact spheres on URDF collision primitives (contact/link_contact_points.h):
// every box-face sphere is tangent to its face from inside and lies within the
// face; cylinder spheres sweep the cylinder; bad input names the link.
#include "contact/link_contact_points.h"

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace handsim {
namespace {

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

}  // namespace
}  // namespace handsim
