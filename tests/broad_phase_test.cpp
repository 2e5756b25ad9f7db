// Broad phase (contact/broad_phase.h): the bounds are lower bounds of every shape's signed
// distance, the pruned union query is the brute-force query bit for bit, and whole grasps
// run with the broad phase give the brute force's trajectory, contacts and quality.
#include "contact/broad_phase.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "contact/convex_mesh.h"
#include "tests/experiments_test_util.h"

using namespace handsim;

namespace {

// A random convex hull of 8..60 points in a ball of radius ~r about c.
std::shared_ptr<const ConvexMesh> randomHull(std::mt19937_64& rng, const SimTK::Vec3& c, double r) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> count(8, 60);
  std::vector<SimTK::Vec3> pts;
  const SimTK::Vec3 stretch(1 + 0.8 * u(rng), 1 + 0.8 * u(rng), 1 + 0.8 * u(rng));
  for (int i = count(rng); i > 0; --i)
    pts.push_back(c + r * SimTK::Vec3(stretch[0] * u(rng), stretch[1] * u(rng), stretch[2] * u(rng)));
  return std::make_shared<const ConvexMesh>(convexHullOf(pts, "random"));
}

// A union of n parts: random hulls and primitives, each at a random pose.
ContactObjectSpec randomUnion(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-1, 1);
  ContactObjectSpec spec;
  spec.name = "u";
  spec.shape = ObjectShape::Union;
  for (int k = 0; k < n; ++k) {
    ContactObjectPart part;
    const int kind = k % 5;
    part.shape = kind < 2 ? ObjectShape::ConvexMesh : kind == 2 ? ObjectShape::Box : kind == 3 ? ObjectShape::Cylinder : ObjectShape::Sphere;
    if (part.shape == ObjectShape::ConvexMesh) part.mesh = randomHull(rng, 0.01 * SimTK::Vec3(u(rng), u(rng), u(rng)), 0.02);
    part.box_half_extents_m = SimTK::Vec3(0.005 + 0.01 * std::abs(u(rng)), 0.005 + 0.01 * std::abs(u(rng)), 0.005 + 0.01 * std::abs(u(rng)));
    part.radius_m = 0.005 + 0.01 * std::abs(u(rng));
    part.cylinder_half_length_m = 0.005 + 0.02 * std::abs(u(rng));
    part.X_OP = SimTK::Transform(SimTK::Rotation(SimTK::BodyRotationSequence, M_PI * u(rng), SimTK::XAxis, M_PI * u(rng),
                                                 SimTK::YAxis, M_PI * u(rng), SimTK::ZAxis),
                                 0.05 * SimTK::Vec3(u(rng), u(rng), u(rng)));
    spec.parts.push_back(part);
  }
  return spec;
}

SimTK::Vec3 randomPoint(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-1, 1);
  return scale * SimTK::Vec3(u(rng), u(rng), u(rng));
}

}  // namespace

// lowerBound <= the signed distance, for every shape and for whole unions and their parts,
// at points inside, near and far (the oracle: surfaceQuery itself).
TEST(BroadPhase, BoundsAreLowerBoundsOfEveryShape) {
  std::mt19937_64 rng(7);
  int checked = 0, tight = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const ContactObjectSpec spec = randomUnion(rng, 1 + trial % 12);
    const ObjectBound b = objectBound(spec);
    ASSERT_EQ(b.parts.size(), spec.parts.size());
    for (int i = 0; i < 400; ++i) {
      const SimTK::Vec3 p = randomPoint(rng, i % 2 ? 0.08 : 0.4);
      const double s = surfaceQuery(spec, p).signed_distance_m;
      EXPECT_LE(objectLowerBound(b, p), s) << trial << " " << p;
      for (size_t k = 0; k < spec.parts.size(); ++k)
        EXPECT_LE(lowerBound(b.parts[k], p), partSurfaceQuery(spec.parts[k], ~spec.parts[k].X_OP * p).signed_distance_m);
      ++checked;
      tight += objectLowerBound(b, p) > 0.5 * s && s > 0;
    }
  }
  // not vacuous: far away the bound is within a factor 2 of the distance
  EXPECT_GT(tight, checked / 10);
}

// The pruned union query returns surfaceQuery's distance and normal, bit for bit.
TEST(BroadPhase, PrunedUnionQueryIsTheBruteForceBitForBit) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    const ContactObjectSpec spec = randomUnion(rng, 1 + trial % 30);
    const ObjectBound b = objectBound(spec);
    for (int i = 0; i < 500; ++i) {
      const SimTK::Vec3 p = randomPoint(rng, i % 3 == 0 ? 0.3 : 0.07);
      const SurfaceQuery brute = surfaceQuery(spec, p), fast = surfaceQueryPruned(spec, b, p);
      ASSERT_EQ(brute.signed_distance_m, fast.signed_distance_m) << trial << " " << p;
      ASSERT_EQ(SimTK::Vec3(brute.n_O), SimTK::Vec3(fast.n_O)) << trial << " " << p;
    }
  }
  // with spec.bound, surfaceQuery itself prunes: still the exhaustive bits
  std::mt19937_64 rng2(3);
  ContactObjectSpec bounded = randomUnion(rng2, 27);
  bounded.bound = std::make_shared<const ObjectBound>(objectBound(bounded));
  for (int i = 0; i < 2000; ++i) {
    const SimTK::Vec3 p = randomPoint(rng2, 0.1);
    ASSERT_EQ(surfaceQuery(bounded, p).signed_distance_m, surfaceQueryExhaustive(bounded, p).signed_distance_m);
    ASSERT_EQ(SimTK::Vec3(surfaceQuery(bounded, p).n_O), SimTK::Vec3(surfaceQueryExhaustive(bounded, p).n_O));
  }
  // a single mesh, a box and a half-space pass through unchanged
  ContactObjectSpec box;
  box.shape = ObjectShape::Box;
  box.box_half_extents_m = SimTK::Vec3(0.01, 0.02, 0.03);
  const SimTK::Vec3 p(0.02, -0.01, 0.05);
  EXPECT_EQ(surfaceQueryPruned(box, objectBound(box), p).signed_distance_m, surfaceQuery(box, p).signed_distance_m);
}

// The grouped plane-distance query returns meshPlaneDistance's value and plane, bit for
// bit, on random hulls (8..60 points, up to ~100 facets) and the repo's meshes.
TEST(BroadPhase, GroupedPlaneDistanceIsTheFullScanBitForBit) {
  std::mt19937_64 rng(5);
  std::vector<std::shared_ptr<const ConvexMesh>> hulls;
  for (int k = 0; k < 60; ++k) hulls.push_back(randomHull(rng, randomPoint(rng, 0.02), 0.03));
  for (const char* f : {"/experiments/data/meshes/flask.obj"})
    for (const ObjGroup& g : readObjGroups(std::string(HANDSIM_SOURCE_DIR) + f, 1e-3))
      hulls.push_back(std::make_shared<const ConvexMesh>(convexHullOf(g.vertices, g.name)));
  double evaluated_far = 0, facets_far = 0;
  for (const auto& h : hulls) {
    const FacetClusters fc = facetClusters(*h);
    size_t members = 0;
    for (const FacetCluster& g : fc.clusters) members += g.facets.size();
    ASSERT_EQ(members, h->normals_O.size());
    for (int i = 0; i < 300; ++i) {
      const SimTK::Vec3 p = h->centroid_O + randomPoint(rng, i % 3 == 0 ? 0.3 : 0.04);
      int plane_brute = -1, plane_fast = -2, evaluated = 0;
      const double brute = meshPlaneDistance(*h, p, &plane_brute), fast = meshPlaneDistancePruned(*h, fc, p, &plane_fast, &evaluated);
      ASSERT_EQ(brute, fast) << p;
      ASSERT_EQ(plane_brute, plane_fast) << p;
      if (i % 3 == 0) evaluated_far += evaluated, facets_far += static_cast<double>(h->normals_O.size());
    }
  }
  // sub-linear where it matters (points a few hull sizes away): well under half the planes
  EXPECT_LT(evaluated_far, 0.5 * facets_far) << evaluated_far / facets_far;
}

namespace {

// Every number of two CSV files agrees to `tol` (relative to max(1, |x|)); the headers match.
void expectCsvClose(const std::string& a, const std::string& b, double tol) {
  std::istringstream ia(handsim::test::slurp(a)), ib(handsim::test::slurp(b));
  std::string la, lb;
  ASSERT_TRUE(std::getline(ia, la) && std::getline(ib, lb)) << a;
  ASSERT_EQ(la, lb) << a;
  int rows = 0;
  double worst = 0;
  while (std::getline(ia, la)) {
    ASSERT_TRUE(std::getline(ib, lb)) << b << " has fewer rows";
    std::istringstream fa(la), fb(lb);
    for (std::string x, y; std::getline(fa, x, ',') && std::getline(fb, y, ',');) {
      char* end = nullptr;
      const double u = std::strtod(x.c_str(), &end);
      if (end == x.c_str()) {
        EXPECT_EQ(x, y);
        continue;
      }
      const double v = std::strtod(y.c_str(), nullptr);
      if (std::isnan(u) && std::isnan(v)) continue;
      worst = std::max(worst, std::abs(u - v) / std::max(1.0, std::abs(u)));
    }
    ++rows;
  }
  EXPECT_FALSE(std::getline(ib, lb)) << b << " has more rows";
  EXPECT_LE(worst, tol) << a << " vs " << b << " over " << rows << " rows";
  EXPECT_GT(rows, 0);
}

}  // namespace

// Whole grasps, broad phase on and off (contact_model.broad_phase): the trajectory (every
// joint, every pair's penetration and force where the kind logs them), the contacts and the
// grasp quality agree to 1e-12: no contact is missed and none is added.
TEST(BroadPhase, WholeGraspsMatchTheBruteForce) {
  for (const std::string file : {"four_finger_grasp_flask.yaml", "gripper_grasp_phone.yaml", "barrett_grasp_cylinder.yaml"}) {
    const std::string dir = handsim::test::freshDir(file);
    YAML::Node root = YAML::LoadFile(handsim::test::shippedConfig(file));
    root["duration_s"] = std::min(1.0, root["duration_s"].as<double>());
    root["contact_model"]["broad_phase"] = false;
    const RunOutcome brute = runExperiment(parseConfig(root, handsim::test::shippedConfig(file)), dir + "/brute");
    root["contact_model"]["broad_phase"] = true;
    const RunOutcome fast = runExperiment(parseConfig(root, handsim::test::shippedConfig(file)), dir + "/fast");
    ASSERT_TRUE(brute.ok && fast.ok) << file;
    expectCsvClose(dir + "/brute/trajectory.csv", dir + "/fast/trajectory.csv", 1e-12);
    for (const std::string extra : {"contacts.csv", "grasp.csv"})
      if (std::filesystem::exists(dir + "/brute/" + extra)) expectCsvClose(dir + "/brute/" + extra, dir + "/fast/" + extra, 1e-12);
    for (const auto& [name, v] : brute.metrics.items()) {
      if (!v.is_number()) continue;
      EXPECT_NEAR(v.get<double>(), fast.metrics[name].get<double>(), 1e-12 * std::max(1.0, std::abs(v.get<double>()))) << file << " " << name;
    }
  }
}
