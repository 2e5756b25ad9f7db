// Object geometry: signed distance and normal against closed forms and
// finite differences (n = ∇d, |∇d| = 1 off the medial axis), mass
// properties of uniform solids, and validation messages.
#include "contact/contact_object.h"

#include <gtest/gtest.h>

#include <cmath>

namespace handsim {
namespace {

constexpr double kExactTol = 1e-14;  // m, closed-form distances
constexpr double kFdTol = 1e-6;      // normal vs central difference of d (h = 1e-7 m)

ContactObjectSpec shape(ObjectShape kind) {
  ContactObjectSpec s;
  s.name = "obj";
  s.shape = kind;
  s.box_half_extents_m = SimTK::Vec3(0.02, 0.03, 0.04);
  s.radius_m = 0.025;
  s.cylinder_half_length_m = 0.035;
  return s;
}

TEST(ContactObject, ClosedFormDistances) {
  EXPECT_NEAR(surfaceQuery(shape(ObjectShape::HalfSpace), {0.3, -2, 0.01}).signed_distance_m, 0.01, kExactTol);
  EXPECT_NEAR(surfaceQuery(shape(ObjectShape::Sphere), {0.03, 0.04, 0}).signed_distance_m, 0.05 - 0.025, kExactTol);
  // box: face, edge, corner, inside (nearest face)
  const ContactObjectSpec box = shape(ObjectShape::Box);
  EXPECT_NEAR(surfaceQuery(box, {0.025, 0, 0}).signed_distance_m, 0.005, kExactTol);
  EXPECT_NEAR(surfaceQuery(box, {0.023, 0.034, 0}).signed_distance_m, 0.005, kExactTol);
  EXPECT_NEAR(surfaceQuery(box, {0.021, 0.032, 0.042}).signed_distance_m, 0.003, kExactTol);
  const SurfaceQuery in = surfaceQuery(box, {0.019, 0, 0});
  EXPECT_NEAR(in.signed_distance_m, -0.001, kExactTol);
  EXPECT_NEAR(in.n_O[0], 1, kExactTol);
  // cylinder: side, cap, rim
  const ContactObjectSpec cyl = shape(ObjectShape::Cylinder);
  EXPECT_NEAR(surfaceQuery(cyl, {0.018, 0.024, 0}).signed_distance_m, 0.005, kExactTol);
  EXPECT_NEAR(surfaceQuery(cyl, {0, 0.01, -0.04}).signed_distance_m, 0.005, kExactTol);
  EXPECT_NEAR(surfaceQuery(cyl, {0.028, 0, 0.039}).signed_distance_m, 0.005, kExactTol);
}

TEST(ContactObject, NormalIsTheGradientOfTheDistance) {
  const SimTK::Vec3 points[] = {{0.031, 0.012, -0.017}, {0.004, -0.05, 0.02}, {0.011, 0.007, 0.003},
                                {-0.03, 0.04, 0.05}, {0.001, 0.002, -0.033}};
  for (ObjectShape kind : {ObjectShape::HalfSpace, ObjectShape::Sphere, ObjectShape::Box, ObjectShape::Cylinder}) {
    const ContactObjectSpec spec = shape(kind);
    for (const SimTK::Vec3& p : points) {
      const SurfaceQuery q = surfaceQuery(spec, p);
      const double h = 1e-7;
      for (int i = 0; i < 3; ++i) {
        SimTK::Vec3 dp(0);
        dp[i] = h;
        const double g = (surfaceQuery(spec, p + dp).signed_distance_m - surfaceQuery(spec, p - dp).signed_distance_m) / (2 * h);
        EXPECT_NEAR(g, q.n_O[i], kFdTol) << objectShapeName(kind) << " at " << p;
      }
    }
  }
}

TEST(ContactObject, WallHelperFacesTheGivenNormal) {
  const ContactObjectSpec wall = makeWall("w", {0.1, 0, 0}, SimTK::UnitVec3(-1, 0, 0), ContactMaterial{});
  // a point at x = 0.09 is 1 cm outside, at x = 0.101 1 mm inside
  EXPECT_NEAR(surfaceQuery(wall, ~wall.X_WO * SimTK::Vec3(0.09, 0.3, 0.2)).signed_distance_m, 0.01, kExactTol);
  EXPECT_NEAR(surfaceQuery(wall, ~wall.X_WO * SimTK::Vec3(0.101, 0, 0)).signed_distance_m, -0.001, kExactTol);
}

TEST(ContactObject, UniformSolidMassProperties) {
  ContactObjectSpec s = shape(ObjectShape::Sphere);
  s.mass_kg = 2;
  EXPECT_NEAR(objectMassProperties(s).getUnitInertia().getMoments()[0] * 2, 0.4 * 2 * 0.025 * 0.025, 1e-15);
  s = shape(ObjectShape::Cylinder);
  s.mass_kg = 2;
  // I_zz = m R² / 2
  EXPECT_NEAR(objectMassProperties(s).calcInertia().getMoments()[2], 0.5 * 2 * 0.025 * 0.025, 1e-15);
}

TEST(ContactObject, ValidationNamesTheKey) {
  auto expectMessage = [](const ContactObjectSpec& spec, const std::string& needle) {
    try {
      validateObject(spec);
      FAIL() << "expected an error mentioning " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("'obj'"), std::string::npos) << e.what();
    }
  };
  ContactObjectSpec s = shape(ObjectShape::Box);
  s.material.stiffness_N_per_m = -1;
  expectMessage(s, "stiffness_N_per_m");
  s = shape(ObjectShape::Box);
  s.material.damping_N_s_per_m = -0.1;
  expectMessage(s, "damping_N_s_per_m");
  s = shape(ObjectShape::Box);
  s.box_half_extents_m[1] = 0;
  expectMessage(s, "box_half_extents_m");
  s = shape(ObjectShape::Sphere);
  s.radius_m = -0.01;
  expectMessage(s, "radius_m");
  s = shape(ObjectShape::Cylinder);
  s.cylinder_half_length_m = 0;
  expectMessage(s, "cylinder_half_length_m");
  s = shape(ObjectShape::HalfSpace);
  s.free = true;
  expectMessage(s, "halfspace");
  s = shape(ObjectShape::Sphere);
  s.free = true;
  s.mass_kg = 0;
  expectMessage(s, "mass_kg");
  s = shape(ObjectShape::Box);
  s.material.mu_static = 0.1;
  s.material.mu_dynamic = 0.2;
  expectMessage(s, "mu_static");
  s = shape(ObjectShape::Box);
  s.shape = static_cast<ObjectShape>(17);
  expectMessage(s, "shape");
  try {
    objectShapeFromName("torus");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("torus"), std::string::npos);
  }
}

}  // namespace
}  // namespace handsim
