// Hand-hand contact (contact/hand_hand_contact.h): two jaws of a small gripper, each on
// its own prismatic joint from a base, close into each other. The jaws are two mobilizers
// apart (jaw A - base - jaw B), so their pairs are tested; each jaw and the base are one
// apart, so those are not. Checked against:
//  - statics: constant joint forces F push the jaws together; every sphere of both facing
//    faces penetrates the other jaw by the faces' overlap δ (a sphere's deepest point is on
//    its own face), so F = N k δ with N the spheres of both faces: the jaws stop at their
//    surfaces, overlapping by F / (N k), and without hand-hand contact they pass through;
//  - energy: an undamped, frictionless jaw thrown at the other rebounds, E + W_diss = E0
//    (the contact's elastic energy is part of E);
//  - the brute force: broad phase on and off give the same generalized forces, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "contact/contact_force.h"
#include "sim/integrators.h"
#include "contact/link_contact_points.h"
#include "tests/contact_test_util.h"

namespace handsim {
namespace {

using testing::addJointTorque;
using testing::material;

constexpr double kStaticsRelTol = 1e-4;      // of the overlap δ (settling residue + CVODE at 1e-9)
constexpr double kEnergyRelTol = 1e-6;       // E + W_diss = E0, relative to E0
constexpr double kTightAccuracy = 1e-11;     // integrator accuracy for the energy test
constexpr double kGap_m = 0.03;              // jaw faces apart at q = 0 (0.015 each side)

// The facing faces' spheres: jaw A's -y face, jaw B's +y face.
std::vector<ContactPointSpec> jawPoints() {
  std::vector<ContactPointSpec> out;
  for (const auto& [link, face] : {std::pair{"jaw_a", "-y"}, std::pair{"jaw_b", "+y"}}) {
    LinkContactSampling s;
    s.spacing_m = 0.005;
    s.box_sphere_radius_m = 0.001;
    s.box_faces = {face};
    for (const ContactPointSpec& p : linkContactPoints(testing::twoJawGripper(), link, s)) out.push_back(p);
  }
  return out;
}

ContactOptions handHandOptions(bool enabled, double Ke, double Be, bool broad_phase = true) {
  ContactOptions o;
  o.friction = false;
  o.broad_phase = broad_phase;
  o.hand_hand.enabled = enabled;
  o.hand_hand.material = material(Ke, Be);
  return o;
}

ModelOptions noGravity() {
  ModelOptions o;
  o.gravity_W = SimTK::Vec3(0);
  return o;
}

void setJaws(const HandModel& model, SimTK::State& s, double qa, double qb, double ua = 0, double ub = 0) {
  SimTK::Vector q(2), u(2);
  q[0] = qa, q[1] = qb, u[0] = ua, u[1] = ub;
  setActuatedQ(model, s, q);
  setActuatedU(model, s, u);
  model.system().realize(s, SimTK::Stage::Acceleration);
}

// Constant force F_N on each joint, viscous joint dampers: the closed jaws at rest after t_s.
double closedSum(bool hand_hand, double F_N, double Ke, int* pairs = nullptr) {
  HandModel model(testing::twoJawGripper(), noGravity());
  ContactModel contact(model, {}, jawPoints(), handHandOptions(hand_hand, Ke, 5.0));
  for (const char* j : {"ja", "jb"}) {
    addJointTorque(model, j, F_N);
    testing::addJointDamper(model, j, 5.0);
  }
  model.finalize();
  SimTK::State s = model.makeState();
  setJaws(model, s, 0, 0);
  contact.checkInitialState(s);
  if (pairs) *pairs = contact.numHandHandPairs();
  SimulationOptions sim;
  sim.t_final_s = 1.0;
  sim.sample_dt_s = 0.01;
  sim.accuracy = 1e-9;
  const SimulationResult r = simulate(model, s, sim, [](const SimTK::State&) {});
  EXPECT_EQ(r.status, RunStatus::Ok) << r.reason;
  const SimTK::Vector q = getActuatedQ(model, s);
  return q[0] + q[1];
}

TEST(HandHandContact, ClosingJawsStopAtTheirSurfaces) {
  const double F_N = 2.0, Ke = 1e4;
  int pairs = 0;
  const double sum = closedSum(true, F_N, Ke, &pairs);
  // both faces' spheres: each face a 8 x 4 grid (spacing 5 mm over 40 x 20 mm, inset 1 mm)
  ASSERT_EQ(pairs, 64);
  // F = N k δ: overlap δ = F / (N k)
  const double delta = F_N / (pairs * Ke);
  EXPECT_NEAR(sum - kGap_m, delta, kStaticsRelTol * delta);
  // without hand-hand contact the jaws pass through each other (to the joint limits)
  EXPECT_GT(closedSum(false, F_N, Ke) - kGap_m, 0.01);
}

TEST(HandHandContact, ThrownJawReboundsConservingEnergy) {
  HandModel model(testing::twoJawGripper(), noGravity());
  ContactModel contact(model, {}, jawPoints(), handHandOptions(true, 1e4, 0));
  model.finalize();
  SimTK::State s = model.makeState();
  setJaws(model, s, 0.025, 0, 0.2, 0);  // jaw A 5 mm from B, closing at 0.2 m/s
  const double e0 = model.system().calcEnergy(s);
  double max_err = 0, max_depth = 0;
  SimulationOptions sim;
  sim.t_final_s = 0.06;
  sim.sample_dt_s = 1e-4;
  sim.accuracy = kTightAccuracy;
  const SimulationResult r = simulate(model, s, sim, [&](const SimTK::State& st) {
    // E(t) + W_diss(t) = E0
    max_err = std::max(max_err, std::abs(model.system().calcEnergy(st) + contact.dissipatedEnergy(st) - e0) / e0);
    for (const ContactReport& c : contact.handHandReport(st)) max_depth = std::max(max_depth, c.penetration_m);
  });
  ASSERT_EQ(r.status, RunStatus::Ok) << r.reason;
  ASSERT_GT(max_depth, 0) << "the jaws never met";
  EXPECT_LT(max_err, kEnergyRelTol);
  // momentum exchange of equal masses: A stops, B leaves at A's speed (along -y: u_b < 0)
  const SimTK::Vector u = getActuatedU(model, s);
  EXPECT_NEAR(u[0], 0, 1e-4);
  EXPECT_NEAR(u[1], -0.2, 1e-4);
}

TEST(HandHandContact, BroadPhaseEqualsBruteForceBitForBit) {
  HandModel brute_model(testing::twoJawGripper(), noGravity()), broad_model(testing::twoJawGripper(), noGravity());
  ContactModel brute(brute_model, {}, jawPoints(), handHandOptions(true, 1e4, 3, false));
  ContactModel broad(broad_model, {}, jawPoints(), handHandOptions(true, 1e4, 3, true));
  brute_model.finalize();
  broad_model.finalize();
  SimTK::State sb = brute_model.makeState(), sp = broad_model.makeState();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> q(0.0, 0.02), u(-0.3, 0.3);
  int touching = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double qa = q(rng), qb = q(rng), ua = u(rng), ub = u(rng);
    setJaws(brute_model, sb, qa, qb, ua, ub);
    setJaws(broad_model, sp, qa, qb, ua, ub);
    const SimTK::Vector fb = brute.handGeneralizedForces(sb), fp = broad.handGeneralizedForces(sp);
    for (int k = 0; k < fb.size(); ++k) ASSERT_EQ(fb[k], fp[k]) << "trial " << trial;
    const auto rb = brute.handHandReport(sb), rp = broad.handHandReport(sp);
    ASSERT_EQ(rb.size(), rp.size());
    for (size_t k = 0; k < rb.size(); ++k) EXPECT_EQ(rb[k].point + rb[k].object, rp[k].point + rp[k].object);
    touching += !rb.empty();
  }
  EXPECT_GT(touching, 20);  // the sample covers both regimes
  EXPECT_LT(touching, 180);
}

TEST(HandHandContact, NeighboursAndExcludedPairsAreNotTested) {
  // base spheres too: base-jaw pairs are one mobilizer apart, never tested
  std::vector<ContactPointSpec> points = jawPoints();
  LinkContactSampling s;
  s.box_faces = {"all"};
  for (const ContactPointSpec& p : linkContactPoints(testing::twoJawGripper(), "base", s)) points.push_back(p);
  {
    HandModel model(testing::twoJawGripper(), noGravity());
    ContactModel c(model, {}, points, handHandOptions(true, 1e4, 0));
    EXPECT_EQ(c.numHandHandPairs(), 64);
  }
  {
    HandModel model(testing::twoJawGripper(), noGravity());
    ContactOptions o = handHandOptions(true, 1e4, 0);
    o.hand_hand.min_joints_apart = 1;  // now base-jaw pairs count: 6 base spheres x 2 jaws, 64 jaw spheres vs base
    ContactModel c(model, {}, points, o);
    EXPECT_EQ(c.numHandHandPairs(), 64 + 2 * 6 + 64);
  }
  {
    HandModel model(testing::twoJawGripper(), noGravity());
    ContactOptions o = handHandOptions(true, 1e4, 0);
    o.hand_hand.excluded = {{"jaw_b", "jaw_a"}};
    ContactModel c(model, {}, points, o);
    EXPECT_EQ(c.numHandHandPairs(), 0);
  }
  HandModel model(testing::twoJawGripper(), noGravity());
  ContactOptions o = handHandOptions(true, 1e4, 0);
  o.hand_hand.excluded = {{"jaw_a", "thumb"}};
  try {
    ContactModel c(model, {}, points, o);
    FAIL() << "an unknown excluded link was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no link 'thumb'"), std::string::npos) << e.what();
  }
}

TEST(HandHandContact, StartingInsideEachOtherIsAnErrorNamingBothLinks) {
  HandModel model(testing::twoJawGripper(), noGravity());
  ContactModel contact(model, {}, jawPoints(), handHandOptions(true, 1e4, 0));
  model.finalize();
  SimTK::State s = model.makeState();
  setJaws(model, s, 0.016, 0.016);  // 2 mm overlap
  try {
    contact.checkInitialState(s);
    FAIL() << "overlapping jaws were accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("jaw_a"), std::string::npos) << m;
    EXPECT_NE(m.find("jaw_b"), std::string::npos) << m;
    EXPECT_NE(m.find("exclude"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace handsim
