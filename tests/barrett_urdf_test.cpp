// The BarrettHand geometry read from its URDF (model/barrett_urdf.h): GraspIt!'s
// BH8-262 and the telemanipulation paper's variant; the variant's Simbody FK
// against that paper's own equations; the two variants' fingertip paths compared;
// bad layouts refused.
#include "model/barrett_urdf.h"

#include <gtest/gtest.h>

#include <cmath>

#include "control/finger_ik.h"
#include "model/model_error.h"
#include "tests/test_util.h"
#include "model/units.h"

using namespace handsim;

namespace {

constexpr double kReadTol = 1e-12;  // numbers read back from the URDF text (17 digits)
constexpr double kFkTol_m = 1e-12;  // FK: a few hundred flops on 0.1 m lengths
constexpr int kSamples = 500;

const HandDescription& telemanipulationHand() {
  static const HandDescription d = loadUrdfFile(test::handPath("barrett_bh8_telemanipulation.urdf"));
  return d;
}

// The telemanipulation paper's finger FK, its eqs. 2, 3 and 8 with its numbers
// (φ2 = 2.46°, φ3 = 50°) and the link lengths of barrett_bh8.urdf:
// p_K = (0, l1 + l2 cos θk2 + l3 cos(θk2 + θk3), l2 sin θk2 + l3 sin(θk2 + θk3)),
// θk2 = θF2 + φ2, θk3 = θF3 + φ3; eq. 9: p_H = R_z(ψ) p_K + t, with the finger
// bases and spread directions of barrett_bh8.urdf (F1 at x = +25 mm turning
// by -s, F2 at -25 mm by +s, F3 at the origin turned by π).
Eigen::Vector3d paperTipInHand(int finger, double spread, double thF2, double thF3) {
  const double l1 = 0.050, l2 = 0.070, l3 = 0.055, phi2 = 2.46 * kDeg, phi3 = 50 * kDeg;
  const double th2 = thF2 + phi2, th3 = thF3 + phi3;
  const Eigen::Vector3d p_K(0, l1 + l2 * std::cos(th2) + l3 * std::cos(th2 + th3), l2 * std::sin(th2) + l3 * std::sin(th2 + th3));
  const double psi = finger == 0 ? -spread : finger == 1 ? spread : M_PI;
  const Eigen::Vector3d t(finger == 0 ? 0.025 : finger == 1 ? -0.025 : 0, 0, 0);
  return Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) * p_K + t;
}

}  // namespace

TEST(BarrettUrdf, GraspItUrdfGivesTheDefaultGeometry) {
  const BarrettGeometry g = barrettGeometryFromUrdf(test::barrettDescription()), d;
  for (auto [read, def] : {std::pair{g.l1_m, d.l1_m}, {g.l2_m, d.l2_m}, {g.l3_m, d.l3_m}, {g.phi2_rad, d.phi2_rad},
                           {g.phi3_rad, d.phi3_rad}, {g.finger_offset_x_m, d.finger_offset_x_m},
                           {g.coupling, d.coupling}, {g.spread_max_rad, d.spread_max_rad},
                           {g.proximal_max_rad, d.proximal_max_rad}, {g.distal_max_rad, d.distal_max_rad}})
    EXPECT_NEAR(read, def, kReadTol);
}

TEST(BarrettUrdf, TelemanipulationVariantFkMatchesThePapersEquations) {
  const BarrettGeometry g = barrettGeometryFromUrdf(telemanipulationHand());
  EXPECT_NEAR(g.phi2_rad, 2.46 * kDeg, kReadTol);
  EXPECT_NEAR(g.phi3_rad, 50 * kDeg, kReadTol);
  ModelOptions opt;
  opt.enforce_mimic = false;  // every joint over its whole range
  HandModel model(telemanipulationHand(), opt);
  model.finalize();
  SimTK::State s = model.makeState();
  test::Rng rng(4);
  double worst_paper = 0, worst_closed_form = 0;
  for (int i = 0; i < kSamples; ++i) {
    SimTK::Vector q(model.numActuated());
    for (int a = 0; a < q.size(); ++a) {
      const JointInfo& j = model.joints()[model.actuatedJoints()[a]];
      q[a] = rng.uniform(j.lower, j.upper);
    }
    setActuatedQ(model, s, q);
    model.system().realize(s, SimTK::Stage::Position);
    auto qOf = [&](const std::string& n) { return s.getQ()[model.joints()[model.jointIndex(n)].q_index]; };
    for (int f = 0; f < 3; ++f) {
      const std::string k = "f" + std::to_string(f + 1);
      const double spread = f == 2 ? 0 : qOf(k + "_spread");
      const SimTK::Vec3 p = stationLocationInWorld(model, s, k + "_tip", SimTK::Vec3(0));
      const Eigen::Vector3d p_W(p[0], p[1], p[2]);
      worst_paper = std::max(worst_paper, (p_W - paperTipInHand(f, spread, qOf(k + "_j2"), qOf(k + "_j3"))).norm());
      const Eigen::Vector3d closed = barrettTipInHand(g, static_cast<BarrettFinger>(f), spread, qOf(k + "_j2"), qOf(k + "_j3"));
      worst_closed_form = std::max(worst_closed_form, (p_W - closed).norm());
    }
  }
  EXPECT_LE(worst_paper, kFkTol_m);
  EXPECT_LE(worst_closed_form, kFkTol_m);
}

TEST(BarrettUrdf, CartesianIkUsesTheModelsOwnGeometry) {
  // IK then FK on the variant: the IK solves for the simulated hand, not BH8-262
  HandModel model(telemanipulationHand());
  model.finalize();
  SimTK::State s = model.makeState();
  const auto ik = makeBarrettFingerIk(model, BarrettFinger::F3);
  const BarrettGeometry g = barrettGeometryFromUrdf(telemanipulationHand());
  for (double thF2 : {0.2, 0.9, 1.8}) {
    const Eigen::Vector3d target = barrettTipInHand(g, BarrettFinger::F3, 0, thF2, g.coupling * thF2);
    std::vector<double> q;
    std::string reason;
    ASSERT_TRUE(ik->solve(SimTK::Vec3(target[0], target[1], target[2]), q, reason)) << reason;
    ASSERT_EQ(q.size(), 1u);
    SimTK::Vector qa(model.numActuated(), 0.0);
    qa[model.numActuated() - 1] = q[0];  // f3_j2 is the last actuated joint
    setActuatedQ(model, s, qa);
    model.system().realize(s, SimTK::Stage::Position);
    const SimTK::Vec3 p = stationLocationInWorld(model, s, "f3_tip", SimTK::Vec3(0));
    EXPECT_LE((Eigen::Vector3d(p[0], p[1], p[2]) - target).norm(), 1e-9) << thF2;
  }
}

TEST(BarrettUrdf, TheTwoVariantsFingertipPathsDiffer) {
  // the coupled fingertip path θF3 = θF2/3, θF2 in [0, 140°], in the finger frame:
  // the distance at equal joint angles, and from each point of one path to the
  // nearest point of the other (the paths as curves)
  const BarrettGeometry a = barrettGeometryFromUrdf(test::barrettDescription());
  const BarrettGeometry b = barrettGeometryFromUrdf(telemanipulationHand());
  const int n = 2801;
  std::vector<Eigen::Vector3d> pa(n), pb(n);
  double equal_angle_m = 0;
  for (int i = 0; i < n; ++i) {
    const double th = a.proximal_max_rad * i / (n - 1);
    pa[i] = barrettTipInFinger(a, th, a.coupling * th);
    pb[i] = barrettTipInFinger(b, th, b.coupling * th);
    equal_angle_m = std::max(equal_angle_m, (pa[i] - pb[i]).norm());
  }
  double curve_m = 0;
  for (int i = 0; i < n; ++i) {
    double nearest = INFINITY;
    for (int j = 0; j < n; ++j) nearest = std::min(nearest, (pa[i] - pb[j]).norm());
    curve_m = std::max(curve_m, nearest);
  }
  std::printf("BH8-262 vs telemanipulation paper: fingertip paths differ by up to %.3f mm at equal joint angles, "
              "%.3f mm as curves\n", equal_angle_m * 1e3, curve_m * 1e3);
  // the stated figures (README): 7.3 mm as curves, 7.9 mm at equal joint angles
  EXPECT_NEAR(curve_m * 1e3, 7.3, 0.05);
  EXPECT_NEAR(equal_angle_m * 1e3, 7.9, 0.05);
  EXPECT_LE(curve_m, equal_angle_m);
}

TEST(BarrettUrdf, NonBarrettLayoutsAreRefusedNamingTheJoint) {
  try {
    barrettGeometryFromUrdf(test::planarDescription());
    FAIL() << "expected ModelError";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("f1_j2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("planar_finger.urdf"), std::string::npos) << e.what();
  }
  HandDescription d = test::barrettDescription();
  d.joints[d.findJoint("f2_j3")].X_PJ.updP() = SimTK::Vec3(0, 0.071, 0);  // F2's proximal link 1 mm longer
  try {
    barrettGeometryFromUrdf(d);
    FAIL() << "expected ModelError";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("f2 differs from f1"), std::string::npos) << e.what();
  }
}
