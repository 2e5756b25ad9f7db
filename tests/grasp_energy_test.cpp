// Grasp-planning energies (contact/grasp_energy.h) against hand-computed
// cases: contact energy of contacts at known distances and normals, the
// potential-quality scale at known distances and angles, the +1 branch, and
// -eps of scaled cones against the GWS code's eps of the same unit-scale grasp.
#include "contact/grasp_energy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace handsim {
namespace {

constexpr double kDistanceTol_mm = 1e-9;  // exact closed-form distances, in mm
constexpr double kScaleTol = 1e-12;       // cos evaluated at exact arguments
constexpr double kEpsilonTol = 1e-9;      // fast partial-hull eps vs the full hull (1e-13 rel.) with margin
constexpr double kSphereRadius_m = 0.05;

ContactObjectSpec sphere() {
  ContactObjectSpec s;
  s.name = "ball";
  s.shape = ObjectShape::Sphere;
  s.radius_m = kSphereRadius_m;
  return s;
}

ContactObjectSpec box() {
  ContactObjectSpec s;
  s.name = "box";
  s.shape = ObjectShape::Box;
  s.box_half_extents_m = {0.04, 0.03, 0.02};
  return s;
}

SimTK::Vec3 v3(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }

// Six axis directions: a force-closure grasp of a sphere with friction.
std::vector<Eigen::Vector3d> axes() {
  return {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
}

// Contacts at distance gap_m outside the sphere along each direction, the link normal pointing
// at the centre (opposite the outward normal there).
std::vector<VirtualContact> sphereContacts(const std::vector<Eigen::Vector3d>& dirs, double gap_m) {
  std::vector<VirtualContact> c;
  for (const Eigen::Vector3d& d : dirs)
    c.push_back({v3((kSphereRadius_m + gap_m) * d.normalized()), SimTK::UnitVec3(v3(-d.normalized()))});
  return c;
}

std::vector<GraspContact> graspContacts(const std::vector<VirtualContact>& vc, double mu) {
  std::vector<GraspContact> g;
  for (const VirtualContact& c : vc) {
    GraspContact k;
    k.p_O = {c.p_O[0], c.p_O[1], c.p_O[2]};
    k.n_O = {c.n_link_O[0], c.n_link_O[1], c.n_link_O[2]};
    k.mu = mu;
    g.push_back(k);
  }
  return g;
}

TEST(GraspEnergy, ContactEnergyOfHandComputedContacts) {
  // Sphere R = 50 mm. Contact A at (0, 0, 80 mm): d = 30 mm, n_O = +z; link normal 60 deg
  // from -z: n_link . (-n_O) = cos 60 = 1/2 -> 30 + 50 (1 - 1/2) = 55 mm.
  const double a = M_PI / 3;
  const VirtualContact A{{0, 0, 0.080}, SimTK::UnitVec3(std::sin(a), 0, -std::cos(a))};
  EXPECT_NEAR(contactEnergy_mm(sphere(), {A}), 55.0, kDistanceTol_mm);
  // Contact B 5 mm inside the +x face of a box (hx = 40 mm), link normal -x: |d| = 5, aligned -> 5 mm.
  const VirtualContact B{{0.035, 0, 0}, SimTK::UnitVec3(-1, 0, 0)};
  EXPECT_NEAR(contactEnergy_mm(box(), {B}), 5.0, kDistanceTol_mm);
  const VirtualContactMeasure mB = measureVirtualContact(box(), B);
  EXPECT_NEAR(mB.signed_distance_mm, -5.0, kDistanceTol_mm);
  EXPECT_NEAR(mB.cos_angle, 1.0, kScaleTol);
  // Contact C on the sphere at (50 mm, 0, 0) with the link normal pointing away (+x, the
  // worst alignment): 0 + 50 (1 - (-1)) = 100 mm. Mean of A and C: (55 + 100) / 2.
  const VirtualContact C{{0.05, 0, 0}, SimTK::UnitVec3(1, 0, 0)};
  EXPECT_NEAR(contactEnergy_mm(sphere(), {A, C}), (55.0 + 100.0) / 2, kDistanceTol_mm);
  EXPECT_THROW(contactEnergy_mm(sphere(), {}), std::invalid_argument);
}

TEST(GraspEnergy, PotentialQualityScaleAtKnownDistancesAndAngles) {
  // f = cos(pi d / 50) + 1: d = 0 -> 2, 25 -> 1, 50 -> 0, beyond -> 0
  EXPECT_NEAR(potentialQualityScale(0.0, 1.0), 2.0, kScaleTol);
  EXPECT_NEAR(potentialQualityScale(25.0, 1.0), 1.0, kScaleTol);
  EXPECT_NEAR(potentialQualityScale(50.0, 1.0), 0.0, kScaleTol);
  EXPECT_EQ(potentialQualityScale(60.0, 1.0), 0.0);
  EXPECT_NEAR(potentialQualityScale(-25.0, 1.0), 1.0, kScaleTol);  // penetration: its depth
  // the angle only gates: 30 deg keeps f, 46 deg zeroes it
  EXPECT_NEAR(potentialQualityScale(25.0, std::cos(M_PI / 6)), 1.0, kScaleTol);
  EXPECT_EQ(potentialQualityScale(0.0, std::cos(46.0 * M_PI / 180)), 0.0);
  EXPECT_GT(potentialQualityScale(0.0, std::cos(44.0 * M_PI / 180)), 0.0);
}

TEST(GraspEnergy, PotentialQualityIsPlusOneWithFewerThanThreeValidContacts) {
  // two contacts on the surface (f = 2) and one 60 mm away (f = 0)
  std::vector<VirtualContact> c = sphereContacts({{1, 0, 0}, {-1, 0, 0}}, 0.0);
  c.push_back(sphereContacts({{0, 1, 0}}, 0.060)[0]);
  PotentialQualityResult r = potentialQualityEnergy(sphere(), c);
  EXPECT_EQ(r.energy, 1.0);
  EXPECT_EQ(r.valid_contacts, 2);
  // a third at d with f = 0.2 < 0.25: cos(pi d / 50) = -0.8 -> d = 50 acos(-0.8) / pi mm
  const double d_mm = 50.0 * std::acos(-0.8) / M_PI;
  c.back() = sphereContacts({{0, 1, 0}}, 1e-3 * d_mm)[0];
  r = potentialQualityEnergy(sphere(), c);
  EXPECT_NEAR(r.scales.back(), 0.2, kScaleTol);
  EXPECT_EQ(r.valid_contacts, 2);
  EXPECT_EQ(r.used_contacts, 3);
  EXPECT_EQ(r.energy, 1.0);
}

TEST(GraspEnergy, PotentialQualityIsMinusTheScaledEpsilon) {
  const double mu = 0.5;
  // On the surface (f = 2): every wrench doubles, eps doubles: E = -2 eps(unit grasp).
  const std::vector<VirtualContact> on = sphereContacts(axes(), 0.0);
  const GwsResult unit_on = evaluateGrasp(graspContacts(on, mu), Eigen::Vector3d::Zero(), kSphereRadius_m);
  ASSERT_TRUE(unit_on.force_closure);
  PotentialQualityOptions o;
  o.mu = mu;
  const PotentialQualityResult r_on = potentialQualityEnergy(sphere(), on, o);
  EXPECT_EQ(r_on.valid_contacts, 6);
  for (double f : r_on.scales) EXPECT_NEAR(f, 2.0, kScaleTol);
  EXPECT_NEAR(r_on.energy, -2.0 * unit_on.epsilon, kEpsilonTol);
  // 25 mm out (f = 1): E = -eps of the same contacts at unit scale.
  const std::vector<VirtualContact> out = sphereContacts(axes(), 0.025);
  const GwsResult unit_out = evaluateGrasp(graspContacts(out, mu), Eigen::Vector3d::Zero(), kSphereRadius_m);
  ASSERT_TRUE(unit_out.force_closure);
  const PotentialQualityResult r_out = potentialQualityEnergy(sphere(), out, o);
  EXPECT_NEAR(r_out.energy, -unit_out.epsilon, kEpsilonTol);
  // Three equatorial contacts at 120 deg on the surface: valid, E = -2 eps (0 if not closure).
  std::vector<Eigen::Vector3d> eq;
  for (int i = 0; i < 3; ++i) eq.emplace_back(std::cos(2 * M_PI * i / 3), std::sin(2 * M_PI * i / 3), 0);
  const std::vector<VirtualContact> three = sphereContacts(eq, 0.0);
  const GwsResult unit3 = evaluateGrasp(graspContacts(three, mu), Eigen::Vector3d::Zero(), kSphereRadius_m);
  ASSERT_TRUE(unit3.force_closure);
  const PotentialQualityResult r3 = potentialQualityEnergy(sphere(), three, o);
  EXPECT_EQ(r3.valid_contacts, 3);
  EXPECT_NEAR(r3.energy, -2.0 * unit3.epsilon, kEpsilonTol);
}

TEST(GraspEnergy, HalfSpaceHasNoPotentialQuality) {
  ContactObjectSpec wall = makeWall("wall", {0, 0, 0}, SimTK::UnitVec3(0, 0, 1), ContactMaterial{});
  EXPECT_THROW(potentialQualityEnergy(wall, sphereContacts(axes(), 0.0)), std::invalid_argument);
  PotentialQualityOptions o;
  o.mu = -1;
  EXPECT_THROW(potentialQualityEnergy(sphere(), sphereContacts(axes(), 0.0), o), std::invalid_argument);
}

}  // namespace
}  // namespace handsim

namespace handsim {
namespace {

// The measures overload (the planner's pruned queries) and options.energy_only (its
// not-force-closure certificate) give the object overload's energy, the same bits, on
// random contact sets near a box: force closure or not, one-sided or all round.
TEST(GraspEnergy, MeasuresOverloadAndEnergyOnlyGiveTheSameEnergy) {
  const ContactObjectSpec obj = box();
  std::mt19937_64 rng(3);
  auto u = [&rng] { return std::uniform_real_distribution<double>(-1, 1)(rng); };
  int fc = 0, not_fc = 0;
  for (int n = 0; n < 300; ++n) {
    std::vector<VirtualContact> contacts;
    const int count = 3 + n % 6;
    const bool one_sided = n % 3 == 0;
    for (int i = 0; i < count; ++i) {
      // a point 0..20 mm off a face, its link normal roughly toward the box
      const int face = one_sided ? 0 : static_cast<int>((u() + 1) * 3) % 6;
      const int axis = face / 2;
      const double sign = face % 2 ? -1 : 1;
      SimTK::Vec3 p(u() * 0.04, u() * 0.03, u() * 0.02);
      p[axis] = sign * (obj.box_half_extents_m[axis] + 0.01 * (u() + 1));
      SimTK::Vec3 n_link(0.3 * u(), 0.3 * u(), 0.3 * u());
      n_link[axis] = -sign;
      contacts.push_back({p, SimTK::UnitVec3(n_link)});
    }
    PotentialQualityOptions o;
    o.mu = 0.5;
    const PotentialQualityResult ref = potentialQualityEnergy(obj, contacts, o);
    std::vector<VirtualContactMeasure> m;
    for (const VirtualContact& c : contacts) m.push_back(measureVirtualContact(surfaceQuery(obj, c.p_O), c));
    const PotentialQualityResult same = potentialQualityEnergy(contacts, m, objectCenterOfMass(obj), objectMaxRadius(obj), o);
    o.energy_only = true;
    const PotentialQualityResult fast = potentialQualityEnergy(contacts, m, objectCenterOfMass(obj), objectMaxRadius(obj), o);
    EXPECT_EQ(std::signbit(ref.energy), std::signbit(fast.energy)) << n;
    EXPECT_EQ(ref.energy, same.energy) << n;
    EXPECT_EQ(ref.energy, fast.energy) << n;
    EXPECT_LE(std::abs(ref.energy - fast.energy), 1e-12) << n;
    EXPECT_EQ(ref.valid_contacts, fast.valid_contacts) << n;
    EXPECT_EQ(ref.quality.force_closure, fast.quality.force_closure) << n;
    (ref.quality.force_closure ? fc : not_fc) += 1;
  }
  EXPECT_GT(fc, 0);
  EXPECT_GT(not_fc, 0);
  std::vector<VirtualContact> one(1);
  EXPECT_THROW(potentialQualityEnergy(one, {}, SimTK::Vec3(0), 0.1), std::invalid_argument);
}

// The planner's case: many contacts (10..60, as a hand's near virtual contacts), on a
// tilted cap of the sphere (rarely force closure, and not along a wrench axis, so the
// trial normals seldom prove it and the nearest-point proof must) or all round a box.
// energy_only equals the hull path's energy bit for bit (-0.0 when not force closure).
TEST(GraspEnergy, EnergyOnlyEqualsTheHullOnManyContactSets) {
  std::mt19937_64 rng(5);
  auto u = [&rng] { return std::uniform_real_distribution<double>(-1, 1)(rng); };
  int fc = 0, not_fc = 0, proven = 0;
  for (int n = 0; n < 120; ++n) {
    const bool on_sphere = n % 2 == 0;
    const ContactObjectSpec obj = on_sphere ? sphere() : box();
    const int count = 10 + n % 51;
    Eigen::Vector3d axis(u(), u(), u());
    axis.normalize();
    const double cap = 0.2 + 0.8 * (n % 5) / 4.0;  // 0.2: a narrow cap .. 1: a hemisphere
    std::vector<VirtualContact> contacts;
    for (int i = 0; i < count; ++i) {
      if (on_sphere) {
        Eigen::Vector3d d(u(), u(), u());
        d = (axis + cap * d).normalized();
        const double gap = 0.02 * (u() + 1);  // 0..40 mm off the surface
        contacts.push_back({v3((kSphereRadius_m + gap) * d), SimTK::UnitVec3(v3(-d + 0.2 * Eigen::Vector3d(u(), u(), u())))});
      } else {
        const int face = static_cast<int>((u() + 1) * 3) % 6;
        const int a = face / 2;
        const double sign = face % 2 ? -1 : 1;
        SimTK::Vec3 p(u() * 0.04, u() * 0.03, u() * 0.02);
        p[a] = sign * (obj.box_half_extents_m[a] + 0.01 * (u() + 1));
        SimTK::Vec3 n_link(0.3 * u(), 0.3 * u(), 0.3 * u());
        n_link[a] = -sign;
        contacts.push_back({p, SimTK::UnitVec3(n_link)});
      }
    }
    PotentialQualityOptions o;
    o.mu = 0.3 + 0.7 * (n % 3) / 2.0;
    const PotentialQualityResult ref = potentialQualityEnergy(obj, contacts, o);
    o.energy_only = true;
    const PotentialQualityResult fast = potentialQualityEnergy(obj, contacts, o);
    EXPECT_EQ(std::signbit(ref.energy), std::signbit(fast.energy)) << n;
    EXPECT_EQ(ref.energy, fast.energy) << n;
    EXPECT_EQ(ref.quality.force_closure, fast.quality.force_closure) << n;
    if (ref.valid_contacts < kPotentialQualityMinContacts) continue;
    (ref.quality.force_closure ? fc : not_fc) += 1;
    // energy_only skipped the hull exactly when the nearest-point proof (or a trial normal) fired
    if (!ref.quality.force_closure && fast.quality.num_facets == 0) ++proven;
  }
  EXPECT_GT(fc, 10);
  EXPECT_GT(not_fc, 10);
  EXPECT_EQ(proven, not_fc);  // none of these needed the hull
}

}  // namespace
}  // namespace handsim
