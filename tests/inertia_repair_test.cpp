// Inertia repair (model/inertia_repair.h) and the URDF loader's inertia policy:
// the repaired moments are physical and the change is the smallest (checked by
// the projection's optimality conditions and against Dykstra's alternating
// projections, an independent algorithm); point masses are accepted.
#include "model/inertia_repair.h"

#include <gtest/gtest.h>

#include <random>

#include "model/hand_model.h"
#include "model/model_error.h"
#include "model/urdf_loader.h"

using namespace handsim;

namespace {

constexpr double kEps = 1e-15;
// a repair is a few flops on O(1) moments: round-off scale
constexpr double kExactTol = 64 * kEps;
// Dykstra's iteration converges linearly; 20000 sweeps reach ~1e-10 on these cones
constexpr double kDykstraTol = 1e-8;

SimTK::Vec3 dykstra(const SimTK::Vec3& l) {
  // alternating projections onto the halfspaces a_k·μ ≥ 0 with Dykstra's corrections
  SimTK::Vec3 x = l, p[3] = {SimTK::Vec3(0), SimTK::Vec3(0), SimTK::Vec3(0)};
  for (int it = 0; it < 20000; ++it)
    for (int k = 0; k < 3; ++k) {
      SimTK::Vec3 a(1);
      a[k] = -1;
      const SimTK::Vec3 y = x + p[k];
      const double v = ~a * y;
      const SimTK::Vec3 z = v >= 0 ? y : SimTK::Vec3(y - (v / 3) * a);
      p[k] = y - z;
      x = z;
    }
  return x;
}

SimTK::Mat33 diag(const SimTK::Vec3& d) {
  return SimTK::Mat33(d[0], 0, 0,
                      0, d[1], 0,
                      0, 0, d[2]);
}

std::string arm(const std::string& inertia, const std::string& origin = "0 0 0") {
  return R"(<robot name="arm"><link name="base"/>
    <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
      <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <link name="upper"><inertial><origin xyz=")" + origin + R"("/><mass value="2"/>)" + inertia +
         R"(</inertial></link></robot>)";
}

}  // namespace

TEST(InertiaRepair, ClosedFormProjectionOntoFace) {
  // (1, 1, 3): v = 3 - 1 - 1 = 1 moved equally along (1, 1, -1): (4/3, 4/3, 8/3)
  const SimTK::Vec3 mu = nearestPhysicalMoments(SimTK::Vec3(1, 1, 3));
  EXPECT_NEAR(mu[0], 4.0 / 3, kExactTol);
  EXPECT_NEAR(mu[1], 4.0 / 3, kExactTol);
  EXPECT_NEAR(mu[2], 8.0 / 3, kExactTol);
  EXPECT_TRUE(isPhysicalMoments(mu));
}

TEST(InertiaRepair, PhysicalMomentsAndPointMassUntouched) {
  for (const SimTK::Vec3& l : {SimTK::Vec3(1, 2, 3), SimTK::Vec3(1, 1, 2), SimTK::Vec3(0, 0, 0), SimTK::Vec3(0, 5, 5)}) {
    EXPECT_TRUE(isPhysicalMoments(l)) << l;
    EXPECT_EQ(nearestPhysicalMoments(l), l);
  }
  EXPECT_FALSE(isPhysicalMoments(SimTK::Vec3(-1e-3, 1, 1)));
}

TEST(InertiaRepair, OptimalityConditionsAndDykstraAgree) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> u(-1, 3);
  int repaired = 0;
  for (int n = 0; n < 300; ++n) {
    const SimTK::Vec3 l(u(rng), u(rng), u(rng));
    const SimTK::Vec3 mu = nearestPhysicalMoments(l);
    ASSERT_TRUE(isPhysicalMoments(mu)) << l;
    if (isPhysicalMoments(l)) continue;
    ++repaired;
    // projection onto a cone: (λ − μ)·μ = 0 and (λ − μ)·r ≤ 0 for K's generators r
    const SimTK::Vec3 d = l - mu;
    EXPECT_NEAR(~d * mu, 0, kExactTol * 16) << l;
    for (const SimTK::Vec3& r : {SimTK::Vec3(0, 1, 1), SimTK::Vec3(1, 0, 1), SimTK::Vec3(1, 1, 0)})
      EXPECT_LE(~d * r, kExactTol * 16) << l;
    // an independent algorithm gives the same point
    const SimTK::Vec3 dk = dykstra(l);
    EXPECT_LT((dk - mu).norm(), kDykstraTol) << l << " " << mu << " " << dk;
  }
  EXPECT_GT(repaired, 100);  // the sample covers faces, edges and the apex
}

TEST(InertiaRepair, TensorKeepsPrincipalAxes) {
  // I = R diag(1, 1, 3) Rᵀ for a generic R: repaired to R diag(4/3, 4/3, 8/3) Rᵀ
  const SimTK::Rotation R(SimTK::BodyRotationSequence, 0.3, SimTK::XAxis, -0.7, SimTK::YAxis, 1.1, SimTK::ZAxis);
  const SimTK::Mat33 I = R * diag(SimTK::Vec3(1, 1, 3)) * ~R;
  SimTK::Vec3 before, after;
  const SimTK::Mat33 J = nearestPhysicalInertia(I, &before, &after);
  const SimTK::Mat33 expect = R * diag(SimTK::Vec3(4.0 / 3, 4.0 / 3, 8.0 / 3)) * ~R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(J(r, c), expect(r, c), 1e-12);
  EXPECT_NEAR(before[2], 3, 1e-12);
  EXPECT_NEAR(after[2], 8.0 / 3, 1e-12);
  // Frobenius change = |Δλ| = 1/√3
  EXPECT_NEAR((J - I).norm(), 1 / std::sqrt(3.0), 1e-12);
}

TEST(InertiaRepair, LoaderRepairsAndWarnsOrRefusesWhenStrict) {
  const std::string xml = arm(R"(<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.03"/>)");
  const HandDescription d = parseUrdfString(xml, "vendor.urdf");
  ASSERT_EQ(d.inertia_repairs.size(), 1u);
  EXPECT_EQ(d.inertia_repairs[0].link, "upper");
  EXPECT_NEAR(d.links[1].I_Com_L.getMoments()[2], 0.08 / 3, 1e-14);
  EXPECT_NEAR(d.links[1].I_Com_L.getMoments()[0], 0.04 / 3, 1e-14);
  ASSERT_EQ(d.warnings.size(), 1u);
  const std::string& w = d.warnings[0];
  for (const char* part : {"vendor.urdf", "link 'upper'", "triangle", "repaired to", "0.029999999999999999", "0.026666666666666"})
    EXPECT_NE(w.find(part), std::string::npos) << part << " in: " << w;
  // strict: today's refusal
  UrdfOptions strict;
  strict.inertia = InertiaPolicy::Strict;
  try {
    parseUrdfString(xml, "vendor.urdf", "", strict);
    FAIL() << "strict accepted an unphysical inertia";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("triangle"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("link 'upper'"), std::string::npos) << e.what();
  }
  // negative mass and NaN stay errors under repair
  EXPECT_THROW(parseUrdfString(arm(R"(<inertia ixx="nan" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>)"), "x"), ModelError);
}

TEST(InertiaRepair, PointMassLinkHasTheClosedFormMassMatrix) {
  // a 2 kg point mass 0.3 m off the z axis: M = m r²
  const HandDescription d = parseUrdfString(arm(R"(<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>)", "0.3 0 0"), "pm.urdf");
  EXPECT_TRUE(d.inertia_repairs.empty());
  HandModel m(d);
  m.finalize();
  SimTK::State s = m.makeState();
  m.system().realize(s, SimTK::Stage::Position);
  SimTK::Matrix M;
  m.matter().calcM(s, M);
  EXPECT_NEAR(M(0, 0), 2 * 0.09, 1e-14);
  // on the axis, with nothing beyond: a singular mass matrix, refused
  try {
    parseUrdfString(arm(R"(<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>)"), "pm.urdf");
    FAIL() << "a point mass on the joint axis was accepted";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("singular mass matrix"), std::string::npos) << e.what();
  }
}
