// Simbody hand models against closed-form kinematics and Lagrangian dynamics.
#include "model/hand_model.h"

#include <gtest/gtest.h>

#include <limits>

#include "model/barrett_kinematics.h"
#include "model/model_error.h"
#include "model/planar_dynamics.h"
#include "model/planar_kinematics.h"
#include "tests/test_util.h"
#include "tests/planar_finger_inertia.h"

using namespace handsim;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// FK: a few hundred flops on 0.1 m lengths; the required bound.
constexpr double kFkTol_m = 1e-12;
// M, Cq̇ + G: relative to the largest entry.
constexpr double kDynRelTol = 1e-10;
constexpr int kSamples = 1000;

Eigen::Vector3d toEigen(const SimTK::Vec3& v) { return {v[0], v[1], v[2]}; }

}  // namespace

TEST(HandModel, BarrettSummary) {
  HandModel model(test::barrettDescription());
  model.finalize();
  EXPECT_EQ(model.numActuated(), 4);
  EXPECT_EQ(model.numCouplings(), 4);
  EXPECT_EQ(model.matter().getNumMobilities(), 8);
  // palm + F1's and F2's spread knuckles + three (proximal + distal) phalanges:
  // F3 has no knuckle link of its own (it is fixed to the palm)
  EXPECT_NEAR(model.totalMass(), 0.50573 + 2 * 0.14109 + 3 * (0.062139 + 0.041377), 1e-12);
  const std::string json = model.summaryJson();
  EXPECT_NE(json.find("\"dofs\": 4"), std::string::npos);
  EXPECT_NE(json.find("\"follower\": \"f1_j3\""), std::string::npos);
}

TEST(HandModel, FixedJointWeldsMassIntoParentBody) {
  // F3's mount (f3_link1, massless in the URDF) given a knuckle's mass here: welded
  // into the palm, the palm body's mass is their sum, and the system COM equals
  // the mass-weighted link COMs computed here independently.
  HandDescription desc = test::barrettDescription();
  LinkSpec& mount = desc.links[desc.findLink("f3_link1")];
  ASSERT_FALSE(mount.has_inertial);
  mount = desc.links[desc.findLink("f1_link1")];
  mount.name = "f3_link1";
  HandModel model(desc);
  model.finalize();
  SimTK::State s = model.makeState();
  const SimTK::MobilizedBody& palm = model.matter().getMobilizedBody(model.link("palm").mobod);
  EXPECT_EQ(model.link("f3_link1").mobod, model.link("palm").mobod);
  EXPECT_NEAR(palm.getBodyMass(s), 0.50573 + 0.14109, 1e-14);
  model.system().realize(s, SimTK::Stage::Position);
  SimTK::Vec3 first_moment(0);
  double m = 0;
  const HandDescription& d = model.description();
  for (const auto& l : d.links) {
    if (!l.has_inertial) continue;
    first_moment += l.mass_kg * stationLocationInWorld(model, s, l.name, l.p_LCom);
    m += l.mass_kg;
  }
  const SimTK::Vec3 com = model.matter().calcSystemMassCenterLocationInGround(s);
  EXPECT_LT((com - first_moment / m).norm(), 1e-15);
}

TEST(HandModel, PlanarFingerFkMatchesClosedForm) {
  HandModel model(test::planarDescription());
  model.finalize();
  SimTK::State s = model.makeState();
  test::Rng rng(1);
  const PlanarFingerGeometry g;
  double worst = 0;
  for (int i = 0; i < kSamples; ++i) {
    const Eigen::Vector2d q(rng.uniform(-M_PI, M_PI), rng.uniform(-M_PI, M_PI));
    setActuatedQ(model, s, SimTK::Vector(SimTK::Vec2(q[0], q[1])));
    model.system().realize(s, SimTK::Stage::Position);
    const SimTK::Vec3 p_W = stationLocationInWorld(model, s, "tip", SimTK::Vec3(0));
    const Eigen::Vector2d p = planarFk(g, q);
    // plane (x, y) = World (x, z); the plane's normal y_W stays 0
    worst = std::max({worst, std::abs(p_W[0] - p[0]), std::abs(p_W[2] - p[1]), std::abs(p_W[1])});
  }
  EXPECT_LE(worst, kFkTol_m);
}

TEST(HandModel, BarrettFkMatchesClosedFormUncoupled) {
  // Every joint independent, so spread/proximal/distal sample the whole box of ranges.
  ModelOptions opt;
  opt.enforce_mimic = false;
  HandModel model(test::barrettDescription(), opt);
  model.finalize();
  ASSERT_EQ(model.numActuated(), 8);
  SimTK::State s = model.makeState();
  const BarrettGeometry g;
  test::Rng rng(2);
  double worst = 0;
  for (int i = 0; i < kSamples; ++i) {
    SimTK::Vector q(8);
    for (int a = 0; a < 8; ++a) {
      const JointInfo& j = model.joints()[model.actuatedJoints()[a]];
      q[a] = rng.uniform(j.lower, j.upper);
    }
    setActuatedQ(model, s, q);
    model.system().realize(s, SimTK::Stage::Position);
    auto qOf = [&](const std::string& name) { return s.getQ()[model.joints()[model.jointIndex(name)].q_index]; };
    for (BarrettFinger f : {BarrettFinger::F1, BarrettFinger::F2, BarrettFinger::F3}) {
      const std::string k = f == BarrettFinger::F1 ? "f1" : f == BarrettFinger::F2 ? "f2" : "f3";
      const double spread = f == BarrettFinger::F3 ? 0 : qOf(k + "_spread");
      const Eigen::Vector3d p = barrettTipInHand(g, f, spread, qOf(k + "_j2"), qOf(k + "_j3"));
      const Eigen::Vector3d p_W = toEigen(stationLocationInWorld(model, s, k + "_tip", SimTK::Vec3(0)));
      worst = std::max(worst, (p - p_W).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LE(worst, kFkTol_m);
}

TEST(HandModel, BarrettCoupledStateFollowsOneThird) {
  HandModel model(test::barrettDescription());
  model.finalize();
  SimTK::State s = model.makeState();
  SimTK::Vector qa(4);
  qa[0] = 0.3;
  qa[1] = 1.2;
  qa[2] = 0.6;
  qa[3] = 0.9;
  setActuatedQ(model, s, qa);
  auto qOf = [&](const std::string& name) { return s.getQ()[model.joints()[model.jointIndex(name)].q_index]; };
  EXPECT_DOUBLE_EQ(qOf("f1_j3"), 1.2 / 3);
  EXPECT_DOUBLE_EQ(qOf("f2_spread"), 0.3);
  EXPECT_DOUBLE_EQ(qOf("f3_j3"), 0.9 / 3);
  // The coupled state satisfies the Simbody constraints exactly.
  model.system().realize(s, SimTK::Stage::Position);
  EXPECT_LT(s.getQErr().normInf(), 1e-15);
  // S has 1 at the leaders, 1/3 at the distal followers.
  const SimTK::Matrix S = model.couplingMatrix();
  EXPECT_DOUBLE_EQ(S(model.joints()[model.jointIndex("f2_j3")].q_index, 2), 1.0 / 3);
}

TEST(HandModel, PlanarMassMatrixAndBiasMatchLagrangian) {
  HandModel model(test::planarDescription());
  model.finalize();
  SimTK::State s = model.makeState();
  const PlanarFingerInertia p = handsim::testing::planarFingerInertia();
  test::Rng rng(3);
  double worstM = 0, worstB = 0;
  for (int i = 0; i < kSamples; ++i) {
    const Eigen::Vector2d q(rng.uniform(-M_PI, M_PI), rng.uniform(-M_PI, M_PI));
    const Eigen::Vector2d qd(rng.uniform(-10, 10), rng.uniform(-10, 10));
    setActuatedQ(model, s, SimTK::Vector(SimTK::Vec2(q[0], q[1])));
    setActuatedU(model, s, SimTK::Vector(SimTK::Vec2(qd[0], qd[1])));
    model.system().realize(s, SimTK::Stage::Velocity);
    SimTK::Matrix M;
    model.matter().calcM(s, M);
    const Eigen::Matrix2d Ma = planarMassMatrix(p, q);
    double scaleM = Ma.cwiseAbs().maxCoeff();
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c) worstM = std::max(worstM, std::abs(M(r, c) - Ma(r, c)) / scaleM);
    // residual(q̈ = 0, gravity applied) = C q̇ + G
    SimTK::Vector_<SimTK::SpatialVec> F_gravity = model.gravity().getBodyForces(s);
    SimTK::Vector residual;
    model.matter().calcResidualForceIgnoringConstraints(s, SimTK::Vector(2, 0.0), F_gravity,
                                                        SimTK::Vector(2, 0.0), residual);
    const Eigen::Vector2d b = planarCoriolis(p, q, qd) + planarGravity(p, q);
    const double scaleB = std::max(b.cwiseAbs().maxCoeff(), 1e-300);
    for (int r = 0; r < 2; ++r) worstB = std::max(worstB, std::abs(residual[r] - b[r]) / scaleB);
  }
  EXPECT_LE(worstM, kDynRelTol);
  EXPECT_LE(worstB, kDynRelTol);
  // the tolerances are far above round-off: this guards the oracle itself
  EXPECT_GT(kDynRelTol, 1e3 * kEps);
}

TEST(HandModel, MimicCouplingHoldsInSimulation) {
  // Palm turned so gravity pulls the fingers closed and open; constant motor torques;
  // stops at the limits engage. Distal must follow proximal/3 within 1e-8 rad.
  ModelOptions opt;
  opt.X_WRoot = SimTK::Transform(SimTK::Rotation(M_PI / 2, SimTK::XAxis), SimTK::Vec3(0));
  HandModel model(test::barrettDescription(), opt);
  SimTK::Force::MobilityConstantForce(model.forces(),
                                      model.matter().getMobilizedBody(model.joints()[model.jointIndex("f1_j2")].mobod),
                                      SimTK::MobilizerUIndex(0), 0.05);
  SimTK::Force::MobilityConstantForce(model.forces(),
                                      model.matter().getMobilizedBody(model.joints()[model.jointIndex("f1_spread")].mobod),
                                      SimTK::MobilizerUIndex(0), 0.02);
  model.finalize();
  SimTK::State s = model.makeState();
  SimTK::Vector qa(4, 0.0);
  qa[1] = 0.2;
  qa[2] = 0.5;
  qa[3] = 1.0;
  setActuatedQ(model, s, qa);
  SimTK::RungeKuttaMersonIntegrator integ(model.system());
  integ.setAccuracy(1e-8);
  integ.setConstraintTolerance(1e-10);
  SimTK::TimeStepper ts(model.system(), integ);
  ts.initialize(s);
  double worst = 0;
  double moved = 0;
  for (int k = 1; k <= 50; ++k) {
    ts.stepTo(0.01 * k);
    const SimTK::State& st = integ.getState();
    for (const JointInfo& j : model.joints()) {
      if (!j.coupled) continue;
      const double q = st.getQ()[j.q_index];
      const double ql = st.getQ()[model.joints()[j.leader].q_index];
      worst = std::max(worst, std::abs(q - (j.multiplier * ql + j.offset)));
    }
    moved = std::max(moved, std::abs(st.getQ()[model.joints()[model.jointIndex("f2_j2")].q_index] - 0.5));
  }
  EXPECT_LE(worst, 1e-8);
  EXPECT_GT(moved, 0.01);  // the fingers really moved
}

namespace {

// A force element with its own cache entry, read back at Acceleration: catches an
// NDEBUG layout mismatch between our code and Debian's Simbody (StateImpl.h).
class CachedForce : public SimTK::Force::Custom::Implementation {
 public:
  explicit CachedForce(const SimTK::SimbodyMatterSubsystem& matter) : matter_(matter) {}
  void realizeTopology(SimTK::State& state) const override {
    index_ = matter_.allocateLazyCacheEntry(state, SimTK::Stage::Position, new SimTK::Value<SimTK::Vector>());
  }
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobilityForces) const override {
    SimTK::Vector& cached = SimTK::Value<SimTK::Vector>::updDowncast(matter_.updCacheEntry(state, index_));
    cached = state.getQ() * 2.0;
    matter_.markCacheValueRealized(state, index_);
    mobilityForces -= cached;
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  const SimTK::Vector& cached(const SimTK::State& state) const {
    return SimTK::Value<SimTK::Vector>::downcast(matter_.getCacheEntry(state, index_));
  }

 private:
  const SimTK::SimbodyMatterSubsystem& matter_;
  mutable SimTK::CacheEntryIndex index_;
};

}  // namespace

TEST(HandModel, CustomForceCacheEntrySurvivesRealizeAcceleration) {
  HandModel model(test::planarDescription());
  auto* impl = new CachedForce(model.matter());
  SimTK::Force::Custom force(model.forces(), impl);
  model.finalize();
  SimTK::State s = model.makeState();
  setActuatedQ(model, s, SimTK::Vector(SimTK::Vec2(0.25, -0.5)));
  model.system().realize(s, SimTK::Stage::Acceleration);
  const SimTK::Vector& c = impl->cached(s);
  ASSERT_EQ(c.size(), 2);
  EXPECT_DOUBLE_EQ(c[0], 0.5);
  EXPECT_DOUBLE_EQ(c[1], -1.0);
  EXPECT_TRUE(std::isfinite(s.getUDot()[0]));
}

TEST(HandModel, UnknownNamesAreReported) {
  HandModel model(test::planarDescription());
  try {
    model.jointIndex("j9");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("'j9'"), std::string::npos);
  }
  EXPECT_THROW(model.link("nope"), ModelError);
  EXPECT_THROW(model.makeState(), ModelError);  // before finalize()
}
