// The grasp success test (contact/grasp_validation.h) on a two-jaw gripper squeezing a box
// between its jaws with force F each (the jaws' faces carry 32 spheres each):
//  - friction holds the box along the faces (±x, ±z) while its load m g_test is below
//    the friction limit 2 μ F of the two jaws, and not above it: a light box passes all
//    six directions, a heavy one fails the four along the faces;
//  - without friction nothing resists along the faces: while it slides between them the box
//    moves as a free body, d·(c(t) − c(0)) = g_test t² / 2 (closed form; a hold of 30 ms,
//    while every sphere is on the box: a sphere past the box's trailing edge presses on
//    that edge, with a normal that has a component along the motion);
//  - the initial penetration is the squeeze's δ = F / (N k) (statics of the release).
#include <gtest/gtest.h>

#include <cmath>

#include "contact/grasp_validation.h"
#include "contact/link_contact_points.h"
#include "tests/contact_test_util.h"

namespace handsim {
namespace {

constexpr double kFreeFallRelTol = 1e-6;    // free body: CVODE at accuracy 1e-8 over 1 s
constexpr double kPenetrationRelTol = 1e-6; // the release state is the squeeze's statics
constexpr double kGap_m = 0.03;             // jaw faces apart at q = 0

struct Scene {
  double mass_kg = 0.1, mu = 0.5, squeeze_N = 2, stiffness_N_per_m = 2e4, hold_s = 0.3, accuracy = 1e-6;
};

HoldTestResult hold(const Scene& sc) {
  const HandDescription& desc = testing::twoJawGripper();
  std::vector<ContactPointSpec> points;
  for (const auto& [link, face] : {std::pair{"jaw_a", "-y"}, std::pair{"jaw_b", "+y"}}) {
    LinkContactSampling s;
    s.spacing_m = 0.005;
    s.box_faces = {face};
    for (const ContactPointSpec& p : linkContactPoints(desc, link, s)) points.push_back(p);
  }
  // a box wider than the faces (every sphere on it), 2 cm thick: faces meet it at q = 5 mm
  ContactObjectSpec box;
  box.name = "box";
  box.shape = ObjectShape::Box;
  box.box_half_extents_m = SimTK::Vec3(0.025, 0.01, 0.015);
  box.mass_kg = sc.mass_kg;
  box.material.stiffness_N_per_m = sc.stiffness_N_per_m;
  box.material.damping_N_s_per_m = 5;
  box.material.mu_static = box.material.mu_dynamic = sc.mu;
  ContactOptions co;
  co.friction = sc.mu > 0;
  ModelOptions mo;
  mo.gravity_W = SimTK::Vec3(0, 0, -9.81);  // the hand's; the released object is excluded
  // squeezed: each face 32 spheres deep by δ = F / (32 k)
  const double delta = sc.squeeze_N / (32 * sc.stiffness_N_per_m), q = (kGap_m - 0.02) / 2 + delta;
  SimTK::Vector q_hand(2, q), tau(2, sc.squeeze_N);
  HoldTestOptions o;
  o.kp = {200, 200};  // N/m about the squeezed position
  o.kd = {2, 2};
  o.sim.accuracy = sc.accuracy;
  o.hold_s = sc.hold_s;
  return validateGraspHold(desc, mo, box, points, co, q_hand, tau, o);
}

TEST(GraspValidation, FrictionHoldsALightBoxInEveryDirection) {
  const Scene sc;  // m g = 0.981 N < 2 mu F = 2 N
  const HoldTestResult r = hold(sc);
  ASSERT_EQ(r.directions.size(), 6u);
  for (const HoldDirection& d : r.directions) {
    EXPECT_EQ(d.status, "ok") << d.name;
    EXPECT_TRUE(d.pass_strict) << d.name << ": moved " << d.max_displacement_m << " m, turned " << d.max_rotation_rad;
    EXPECT_GT(d.contacts_at_end, 0) << d.name;
  }
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.directions_passed, 6);
  EXPECT_NEAR(r.initial_penetration_m, sc.squeeze_N / (32 * sc.stiffness_N_per_m),
              kPenetrationRelTol * sc.squeeze_N / (32 * sc.stiffness_N_per_m));
}

TEST(GraspValidation, AHeavyBoxSlipsAlongTheFaces) {
  Scene sc;
  sc.mass_kg = 0.5;  // m g = 4.9 N > 2 mu F = 2 N
  const HoldTestResult r = hold(sc);
  for (const HoldDirection& d : r.directions)
    if (d.name[1] != 'y') {
      EXPECT_FALSE(d.pass_strict) << d.name;
      EXPECT_FALSE(d.pass_bench) << d.name << ": moved " << d.max_displacement_m;
    }
  EXPECT_FALSE(r.success);
  EXPECT_LE(r.directions_passed, 2);
}

TEST(GraspValidation, WithoutFrictionTheBoxFallsFreelyAlongTheFaces) {
  Scene sc;
  sc.mu = 0;
  sc.accuracy = 1e-8;
  sc.hold_s = 0.03;  // 4.4 mm: every sphere still on the box (its trailing end reaches the first sphere at 5 mm)
  const HoldTestResult r = hold(sc);
  const double g = 9.81, t = sc.hold_s;
  for (const HoldDirection& d : r.directions)
    if (d.name[1] != 'y') {
      // x(t) = g t² / 2: no force along a face
      EXPECT_NEAR(SimTK::dot(d.final_offset_W, d.d_W), 0.5 * g * t * t, kFreeFallRelTol * 0.5 * g * t * t)
          << d.name << " offset " << d.final_offset_W;
      EXPECT_GT(d.contacts_at_end, 0) << d.name;  // still between the jaws
    }
}

TEST(GraspValidation, BadInputIsRefused) {
  Scene sc;
  sc.mass_kg = 0;
  EXPECT_THROW(hold(sc), std::invalid_argument);
}

}  // namespace
}  // namespace handsim
