// Tactile pads (contact/tactile_pad.h):
//  - a point load anywhere on a pad: the taxels sum to its normal force, and their centre
//    of pressure is the load's point (bilinear split: exact inside the taxel centres'
//    hull; outside it, the point clamped to that hull);
//  - a jaw's face pressed on a box that covers half of it, through the contact model: the
//    taxels under the box carry the contact forces (their sum is the reported normal force
//    on the link), those away from it read nothing.
#include <gtest/gtest.h>

#include <random>

#include "contact/link_contact_points.h"
#include "contact/tactile_pad.h"
#include "tests/contact_test_util.h"

namespace handsim {
namespace {

constexpr double kSumTol = 1e-12;      // relative: a sum of four weights times F
constexpr double kCopTol_m = 1e-12;    // bilinear weights reproduce the point

TactilePad facePad() {
  TactilePad p;
  p.name = "pad";
  p.link = "jaw_a";
  p.o_L = SimTK::Vec3(-0.02, -0.005, -0.01);  // jaw A's -y face corner
  p.u_L = SimTK::UnitVec3(1, 0, 0);
  p.v_L = SimTK::UnitVec3(0, 0, 1);
  p.size_u_m = 0.04;
  p.size_v_m = 0.02;
  p.pitch_m = 0.005;  // 8 x 4 taxels
  return p;
}

ContactReport pointLoad(const SimTK::Vec3& p_W, double fn_N) {
  ContactReport c;
  c.point = "p";
  c.object = "o";
  c.active = true;
  c.normal_force_N = fn_N;
  c.p_WContact = p_W;
  return c;
}

TEST(TactilePad, PointLoadSumsToItsForceAtItsPoint) {
  const TactilePad pad = facePad();
  const SimTK::Transform X_WL(SimTK::Rotation(0.3, SimTK::UnitVec3(1, 2, 3)), SimTK::Vec3(0.1, -0.2, 0.05));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, pad.size_u_m), v(0, pad.size_v_m), f(0.1, 5);
  const double cu = 0.005, cv = 0.005;
  for (int trial = 0; trial < 500; ++trial) {
    const double pu = u(rng), pv = v(rng), F = f(rng);
    const SimTK::Vec3 p_L = pad.o_L + pu * SimTK::Vec3(pad.u_L) + pv * SimTK::Vec3(pad.v_L);
    const TactileReading r = readPad(pad, X_WL, {pointLoad(X_WL * p_L, F)}, {"jaw_a"});
    ASSERT_EQ(r.n_u, 8);
    ASSERT_EQ(r.n_v, 4);
    double sum = 0;
    for (double x : r.fn_N) sum += x;
    EXPECT_NEAR(sum, F, kSumTol * F);
    EXPECT_DOUBLE_EQ(r.total_fn_N, F);
    // the point, clamped to the taxel centres' hull [c/2, size - c/2]
    const double eu = std::clamp(pu, cu / 2, pad.size_u_m - cu / 2), ev = std::clamp(pv, cv / 2, pad.size_v_m - cv / 2);
    EXPECT_NEAR(r.cop_uv_m[0], eu, kCopTol_m) << pu;
    EXPECT_NEAR(r.cop_uv_m[1], ev, kCopTol_m) << pv;
  }
  // off the pad (beyond its edge, or too far from its plane), or on another link: nothing
  const SimTK::Vec3 off = X_WL * (pad.o_L + SimTK::Vec3(0.05, 0, 0.01));
  const SimTK::Vec3 above = X_WL * (pad.o_L + SimTK::Vec3(0.01, -0.01, 0.01));
  EXPECT_EQ(readPad(pad, X_WL, {pointLoad(off, 1), pointLoad(above, 1)}, {"jaw_a", "jaw_a"}).total_fn_N, 0);
  EXPECT_EQ(readPad(pad, X_WL, {pointLoad(X_WL * (pad.o_L + SimTK::Vec3(0.01, 0, 0.01)), 1)}, {"jaw_b"}).total_fn_N, 0);
}

TEST(TactilePad, HalfCoveredFaceReadsWhereTheBoxPresses) {
  const HandDescription& desc = testing::twoJawGripper();
  LinkContactSampling s;
  s.spacing_m = 0.002;
  s.box_faces = {"-y"};
  std::vector<ContactPointSpec> points = linkContactPoints(desc, "jaw_a", s);
  // a fixed box under jaw A covering x > 0 of its face, top at y = 0.0151: 0.1 mm into the face (at y = 0.015)
  ContactObjectSpec box;
  box.name = "box";
  box.shape = ObjectShape::Box;
  box.box_half_extents_m = SimTK::Vec3(0.02, 0.01, 0.02);
  box.X_WO = SimTK::Transform(SimTK::Vec3(0.02, 0.0051, 0));
  box.material = testing::material(1e4, 0);
  ModelOptions mo;
  mo.gravity_W = SimTK::Vec3(0);
  HandModel model(desc, mo);
  ContactModel contact(model, {box}, points);
  model.finalize();
  SimTK::State st = model.makeState();
  model.system().realize(st, SimTK::Stage::Velocity);
  const std::vector<ContactReport> rep = contact.report(st);
  double fn_link = 0;
  for (const ContactReport& c : rep) fn_link += c.active ? c.normal_force_N : 0;
  ASSERT_GT(fn_link, 0);
  const LinkInfo& li = model.link("jaw_a");
  const SimTK::Transform X_WL = model.matter().getMobilizedBody(li.mobod).getBodyTransform(st) * li.X_BL;
  const TactileReading r = readPad(facePad(), X_WL, rep, std::vector<std::string>(rep.size(), "jaw_a"), 1e-9);
  double sum = 0;
  for (double x : r.fn_N) sum += x;
  EXPECT_NEAR(sum, fn_link, 1e-9 * fn_link);
  for (int i = 0; i < r.n_u; ++i)
    for (int j = 0; j < r.n_v; ++j) {
      const double centre_x = -0.02 + (i + 0.5) * 0.005;
      const double f = r.fn_N[static_cast<size_t>(i * r.n_v + j)];
      if (centre_x <= -0.0075) EXPECT_EQ(f, 0) << i << "," << j;  // beyond a taxel's reach of the box
      if (centre_x >= 0.0025) EXPECT_GT(f, 0) << i << "," << j;   // under the box
    }
  // the pressed half: a centre of pressure in the box's half (u > 20 mm), mid-face in v
  EXPECT_GT(r.cop_uv_m[0], 0.02);
  EXPECT_NEAR(r.cop_uv_m[1], 0.01, 1e-9);
  EXPECT_NEAR(r.contact_area_m2, 0.5 * 0.04 * 0.02, 0.25 * 0.04 * 0.02);
}

TEST(TactilePad, BadPadsAreRefused) {
  TactilePad p = facePad();
  p.pitch_m = 0;
  EXPECT_THROW(validatePad(p), std::invalid_argument);
  p = facePad();
  p.v_L = p.u_L;
  EXPECT_THROW(validatePad(p), std::invalid_argument);
  p = facePad();
  p.pitch_m = 1e-6;
  EXPECT_THROW(validatePad(p), std::invalid_argument);
}

}  // namespace
}  // namespace handsim
