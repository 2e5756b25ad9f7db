// Object geometry: signed distance and normal against closed forms and
// finite differences (n = ∇d, |∇d| = 1 off the medial axis), mass
// properties of uniform solids, and validation messages. Union objects: mass
// properties vs the parallel-axis closed form and vs the one box a split box
// makes, s = min of the parts and an L-shape's hand-computed distances, the
// max radius vs closed forms and surface sampling, an OBJ with two groups.
#include "contact/contact_object.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "contact/convex_mesh.h"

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


// ---- union objects (non-convex: a union of convex parts) ----

constexpr double kMassRelTol = 1e-12;       // relative: the same sums in another order
constexpr double kRadiusSampleTol = 1e-5;   // m: 400 x 400 surface stations: chord error ~ r (π/800)²/2 ≈ 2e-7 m

ContactObjectPart boxPart(const SimTK::Vec3& half_m, const SimTK::Vec3& p_OP) {
  ContactObjectPart p;
  p.shape = ObjectShape::Box;
  p.box_half_extents_m = half_m;
  p.X_OP.updP() = p_OP;  // identity rotation (a default Rotation temporary trips GCC 12's -Warray-bounds in Vec.h)
  return p;
}

ContactObjectPart boxPart(const SimTK::Vec3& half_m, const SimTK::Vec3& p_OP, const SimTK::Rotation& R_OP) {
  ContactObjectPart p = boxPart(half_m, p_OP);
  p.X_OP.updR() = R_OP;
  return p;
}

ContactObjectSpec unionOf(std::vector<ContactObjectPart> parts, double mass_kg = 0.3) {
  ContactObjectSpec s;
  s.name = "union";
  s.shape = ObjectShape::Union;
  s.parts = std::move(parts);
  s.mass_kg = mass_kg;
  return s;
}

// The L-shape (m): foot x 0..0.06, z 0..0.02; post x 0..0.02, z 0..0.06 above it; y ±0.01.
ContactObjectSpec lShape() {
  return unionOf({boxPart({0.03, 0.01, 0.01}, {0.03, 0, 0.01}), boxPart({0.01, 0.01, 0.02}, {0.01, 0, 0.04})});
}

void expectSameMassProperties(const SimTK::MassProperties& a, const SimTK::MassProperties& b, double scale_I) {
  EXPECT_NEAR(a.getMass(), b.getMass(), kMassRelTol * b.getMass());
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a.getMassCenter()[i], b.getMassCenter()[i], 1e-15);
  const SimTK::Mat33 Ia = a.calcInertia().toMat33(), Ib = b.calcInertia().toMat33();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(Ia(i, j), Ib(i, j), kMassRelTol * scale_I) << i << j;
}

TEST(UnionObject, ABoxSplitInTwoHasTheOneBoxMassProperties) {
  // box 60 x 40 x 20 mm, 0.3 kg; split along x at x = -10 mm (unequal halves: m_K ∝ V_K)
  ContactObjectSpec box = shape(ObjectShape::Box);
  box.box_half_extents_m = SimTK::Vec3(0.03, 0.02, 0.01);
  box.mass_kg = 0.3;
  const ContactObjectSpec halves =
      unionOf({boxPart({0.01, 0.02, 0.01}, {-0.02, 0, 0}), boxPart({0.02, 0.02, 0.01}, {0.01, 0, 0})});
  const SimTK::MassProperties one = objectMassProperties(box), two = objectMassProperties(halves);
  const double scale_I = one.calcInertia().getMoments().norm();
  expectSameMassProperties(two, one, scale_I);
  // the same with the box (and its halves) off O and turned: X_OP of both parts composed with X
  const SimTK::Transform X(SimTK::Rotation(0.7, SimTK::UnitVec3(1, 2, 3)), SimTK::Vec3(0.05, -0.02, 0.01));
  ContactObjectSpec one_off = unionOf({boxPart({0.03, 0.02, 0.01}, X.p(), X.R())});
  ContactObjectSpec two_off = halves;
  for (ContactObjectPart& p : two_off.parts) p.X_OP = X * p.X_OP;
  expectSameMassProperties(objectMassProperties(two_off), objectMassProperties(one_off), scale_I);
  EXPECT_NEAR(objectMaxRadius(halves), objectMaxRadius(box), 1e-15);
}

TEST(UnionObject, TwoDisjointBoxesMatchTheParallelAxisClosedForm) {
  // box A 40 x 20 x 10 mm at (−30, 0, 0); box B 20 x 20 x 60 mm at (25, 10, 5), turned 90° about z_O
  const SimTK::Vec3 hA(0.02, 0.01, 0.005), cA(-0.03, 0, 0);
  const SimTK::Vec3 hB(0.01, 0.01, 0.03), cB(0.025, 0.01, 0.005);
  const double m = 0.5;
  const ContactObjectSpec u =
      unionOf({boxPart(hA, cA), boxPart(hB, cB, SimTK::Rotation(M_PI / 2, SimTK::ZAxis))}, m);
  // closed form: m_K = m V_K / V; c = Σ m_K c_K / m; I_O = Σ [I_K,c + m_K (|c_K|² 1 − c_K c_Kᵀ)]
  const double VA = 8 * hA[0] * hA[1] * hA[2], VB = 8 * hB[0] * hB[1] * hB[2];
  const double mA = m * VA / (VA + VB), mB = m * VB / (VA + VB);
  const SimTK::Vec3 c = (mA * cA + mB * cB) / m;
  auto boxCentral = [](double mk, double a, double b, double cc) {  // full-edge/2 half extents along x, y, z of O
    return SimTK::Vec3(mk * (b * b + cc * cc) / 3, mk * (a * a + cc * cc) / 3, mk * (a * a + b * b) / 3);
  };
  const SimTK::Vec3 IA = boxCentral(mA, hA[0], hA[1], hA[2]);
  const SimTK::Vec3 IB = boxCentral(mB, hB[1], hB[0], hB[2]);  // turned 90° about z: x and y extents swap
  double I[3][3] = {};
  for (int i = 0; i < 3; ++i) I[i][i] = IA[i] + IB[i];
  for (const auto& [mk, ck] : {std::pair<double, SimTK::Vec3>{mA, cA}, std::pair<double, SimTK::Vec3>{mB, cB}})
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) I[i][j] += mk * ((i == j ? ck.normSqr() : 0) - ck[i] * ck[j]);
  const SimTK::MassProperties mp = objectMassProperties(u);
  EXPECT_NEAR(mp.getMass(), m, kMassRelTol * m);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(mp.getMassCenter()[i], c[i], 1e-15);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(objectCenterOfMass(u)[i], c[i], 1e-15);
  const SimTK::Mat33 Iu = mp.calcInertia().toMat33();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(Iu(i, j), I[i][j], kMassRelTol * std::abs(I[0][0])) << i << j;
  EXPECT_NE(Iu(0, 1), 0);  // the product of inertia of the offset parts is there, and checked
}

TEST(UnionObject, SignedDistanceIsTheMinimumOverThePartsWithThePartsNormal) {
  // a box, a turned cylinder, a sphere and a tetrahedron mesh, overlapping or not
  auto mesh = std::make_shared<const ConvexMesh>(
      convexHullOf({{0, 0, 0}, {0.03, 0, 0}, {0, 0.03, 0}, {0, 0, 0.03}}, "tetra"));
  ContactObjectPart cyl, ball, tet;
  cyl.shape = ObjectShape::Cylinder;
  cyl.radius_m = 0.01;
  cyl.cylinder_half_length_m = 0.03;
  cyl.X_OP = SimTK::Transform(SimTK::Rotation(M_PI / 2, SimTK::YAxis), SimTK::Vec3(0, 0.02, 0.01));
  ball.shape = ObjectShape::Sphere;
  ball.radius_m = 0.015;
  ball.X_OP = SimTK::Transform(SimTK::Vec3(0.04, -0.02, 0));
  tet.shape = ObjectShape::ConvexMesh;
  tet.mesh = mesh;
  tet.X_OP = SimTK::Transform(SimTK::Rotation(0.4, SimTK::XAxis), SimTK::Vec3(-0.05, 0, 0));
  const ContactObjectSpec u = unionOf({boxPart({0.02, 0.01, 0.015}, {0, 0, 0}), cyl, ball, tet});
  // each part as an object of its own, queried in its own frame
  std::vector<ContactObjectSpec> alone;
  for (const ContactObjectPart& p : u.parts) {
    ContactObjectSpec s = shape(p.shape);
    s.box_half_extents_m = p.box_half_extents_m;
    s.radius_m = p.radius_m;
    s.cylinder_half_length_m = p.cylinder_half_length_m;
    s.mesh = p.mesh;
    alone.push_back(s);
  }
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> x(-0.08, 0.08);
  int inside = 0;
  for (int k = 0; k < 2000; ++k) {
    const SimTK::Vec3 p_O(x(rng), x(rng), x(rng));
    double best = INFINITY;
    SimTK::Vec3 n_best(0);
    for (size_t i = 0; i < alone.size(); ++i) {
      const SurfaceQuery q = surfaceQuery(alone[i], ~u.parts[i].X_OP * p_O);
      if (q.signed_distance_m < best) best = q.signed_distance_m, n_best = (u.parts[i].X_OP.R() * q.n_O).asVec3();
    }
    const SurfaceQuery q = surfaceQuery(u, p_O);
    EXPECT_NEAR(q.signed_distance_m, best, kExactTol) << p_O;
    EXPECT_NEAR((q.n_O - n_best).norm(), 0, kExactTol) << p_O;
    inside += q.signed_distance_m < 0;
  }
  EXPECT_GT(inside, 10);  // the sample reaches inside the parts too
}

TEST(UnionObject, LShapeDistancesAndNormalsAtHandPickedPoints) {
  const ContactObjectSpec L = lShape();
  struct Case {
    SimTK::Vec3 p_mm;
    double s_mm;
    SimTK::Vec3 n;
  };
  const double r2 = 1 / std::sqrt(2.0);
  const Case cases[] = {
      {{40, 0, 30}, 10, {0, 0, 1}},                    // in the notch, above the foot
      {{25, 0, 40}, 5, {1, 0, 0}},                     // in the notch, beside the post
      {{25, 0, 25}, 5, {0, 0, 1}},                     // the notch's corner: a tie, the first part (the foot)
      {{70, 0, 30}, std::sqrt(200.0), {r2, 0, r2}},    // beyond the foot's top edge
      {{10, 0, 75}, 15, {0, 0, 1}},                    // above the post
      {{-5, 0, 40}, 5, {-1, 0, 0}},                    // behind the post
      {{55, 0, 10}, -5, {1, 0, 0}},                    // inside the foot, 5 mm from its end face
      // inside the foot under the post: the foot's top face (buried under the post) is 5 mm away,
      // the union's surface 10 mm (the back face x = 0): s = −5 is the documented upper bound
      {{10, 0, 15}, -5, {0, 0, 1}},
  };
  for (const Case& c : cases) {
    const SurfaceQuery q = surfaceQuery(L, c.p_mm * 1e-3);
    EXPECT_NEAR(q.signed_distance_m, c.s_mm * 1e-3, kExactTol) << c.p_mm;
    EXPECT_NEAR((q.n_O - SimTK::UnitVec3(c.n)).norm(), 0, kExactTol) << c.p_mm;
  }
  const double true_depth_m = 0.010;  // (10, 0, 15) mm: the nearest point of the union's surface is on x = 0
  EXPECT_LE(-true_depth_m, surfaceQuery(L, SimTK::Vec3(0.010, 0, 0.015)).signed_distance_m);
}

TEST(UnionObject, MaxRadiusMatchesClosedFormsAndSurfaceSampling) {
  // L-shape: COG (22, 0, 22) mm (volumes 24 and 16 cm³); farthest corners (60, ±10, 0) and (0, ±10, 60)
  const ContactObjectSpec L = lShape();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(objectCenterOfMass(L)[i], SimTK::Vec3(0.022, 0, 0.022)[i], 1e-15);
  EXPECT_NEAR(objectMaxRadius(L), std::sqrt(38.0 * 38 + 10 * 10 + 22 * 22) * 1e-3, kExactTol);
  // sphere + turned cylinder: closed forms vs the largest distance over points sampled on both surfaces
  ContactObjectPart ball, cyl;
  ball.shape = ObjectShape::Sphere;
  ball.radius_m = 0.02;
  ball.X_OP = SimTK::Transform(SimTK::Vec3(0.03, 0.01, -0.01));
  cyl.shape = ObjectShape::Cylinder;
  cyl.radius_m = 0.015;
  cyl.cylinder_half_length_m = 0.05;
  cyl.X_OP = SimTK::Transform(SimTK::Rotation(0.9, SimTK::UnitVec3(1, 1, 0)), SimTK::Vec3(-0.04, 0, 0.02));
  const ContactObjectSpec u = unionOf({ball, cyl});
  const SimTK::Vec3 g = objectCenterOfMass(u);
  const double Vb = 4.0 / 3 * M_PI * std::pow(0.02, 3), Vc = M_PI * 0.015 * 0.015 * 0.1;
  const SimTK::Vec3 g_expected = (Vb * ball.X_OP.p() + Vc * cyl.X_OP.p()) / (Vb + Vc);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(g[i], g_expected[i], 1e-15);
  double sampled = 0;
  const int n = 400;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double a = M_PI * i / n, b = 2 * M_PI * j / n;
      // sphere point; cylinder rim points (both ends) and side points
      const SimTK::Vec3 ps = ball.X_OP * (0.02 * SimTK::Vec3(std::sin(a) * std::cos(b), std::sin(a) * std::sin(b), std::cos(a)));
      const SimTK::Vec3 pc = cyl.X_OP * SimTK::Vec3(0.015 * std::cos(b), 0.015 * std::sin(b), -0.05 + 0.1 * i / n);
      sampled = std::max({sampled, (ps - g).norm(), (pc - g).norm()});
    }
  }
  const double closed = objectMaxRadius(u);
  EXPECT_GE(closed, sampled - 1e-15);
  EXPECT_NEAR(closed, sampled, kRadiusSampleTol);
}

TEST(UnionObject, ObjWithTwoGroupsIsTheUnionOfTheSameTwoBoxes) {
  const std::vector<ObjGroup> groups =
      readObjGroups(std::string(HANDSIM_TEST_DATA_DIR) + "/meshes/lshape_two_groups.obj", 1e-3);
  ASSERT_EQ(groups.size(), 2u);
  ContactObjectSpec from_obj = unionOf({});
  for (const ObjGroup& g : groups) {
    ContactObjectPart p;
    p.shape = ObjectShape::ConvexMesh;
    p.mesh = std::make_shared<const ConvexMesh>(convexHullOf(g.vertices, g.name));
    from_obj.parts.push_back(p);
  }
  const ContactObjectSpec boxes = lShape();
  ASSERT_NO_THROW(validateObject(from_obj));
  expectSameMassProperties(objectMassProperties(from_obj), objectMassProperties(boxes),
                           objectMassProperties(boxes).calcInertia().getMoments().norm());
  EXPECT_NEAR(objectMaxRadius(from_obj), objectMaxRadius(boxes), 1e-15);
  // distances agree inside and in the face regions (where the mesh's plane distance is exact)
  for (const SimTK::Vec3& p_mm : {SimTK::Vec3(40, 0, 30), SimTK::Vec3(25, 0, 40), SimTK::Vec3(50, 0, 5), SimTK::Vec3(10, 0, 15),
                                  SimTK::Vec3(10, 4, 50), SimTK::Vec3(30, -15, 10), SimTK::Vec3(-3, 2, 30)}) {
    const SurfaceQuery a = surfaceQuery(from_obj, p_mm * 1e-3), b = surfaceQuery(boxes, p_mm * 1e-3);
    EXPECT_NEAR(a.signed_distance_m, b.signed_distance_m, kExactTol) << p_mm;
    EXPECT_NEAR((a.n_O - b.n_O).norm(), 0, kExactTol) << p_mm;
  }
}

TEST(UnionObject, ValidationNamesThePart) {
  auto expectMessage = [](const ContactObjectSpec& s, const std::string& what) {
    try {
      validateObject(s);
      FAIL() << "accepted; expected: " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  EXPECT_NO_THROW(validateObject(lShape()));
  expectMessage(unionOf({}), "at least one part");
  ContactObjectSpec s = lShape();
  s.parts[1].shape = ObjectShape::Union;
  expectMessage(s, "part 1: shape: a part cannot be a union");
  s = lShape();
  s.parts[0].shape = ObjectShape::HalfSpace;
  expectMessage(s, "part 0: shape");
  s = lShape();
  s.parts[1].box_half_extents_m[2] = 0;
  expectMessage(s, "part 1: box_half_extents_m must be > 0");
  s = lShape();
  s.parts[0].shape = ObjectShape::ConvexMesh;
  expectMessage(s, "part 0: mesh");
  EXPECT_EQ(objectShapeFromName("union"), ObjectShape::Union);
  EXPECT_STREQ(objectShapeName(ObjectShape::Union), "union");
}

}  // namespace
}  // namespace handsim
