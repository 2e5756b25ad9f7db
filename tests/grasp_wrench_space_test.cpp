// L1 grasp wrench space, force closure, eps and volume (contact/grasp_wrench_space.h)
// against independent oracles: polytopes with known volume and inradius,
// grasp theory on a sphere, a brute-force facet enumeration that does not use
// Qhull, the support function, and rigid-motion / duplication / mu invariances.
#include "contact/grasp_wrench_space.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace handsim {
namespace {

constexpr double kOracleTol = 1e-6;      // eps vs an independent computation
constexpr double kInvarianceTol = 1e-9;  // same hull up to round-off (relative)
constexpr double kRoundOffTol = 1e-10;   // Qhull plane/volume round-off on O(1) data
constexpr double kSupportTol = 1e-9;     // "all points on one side" in the facet enumeration
constexpr double kSphereRadius_m = 0.04;
// Fast (partial-hull) eps vs the full Qhull hull, relative to max(1, max_i |w_i|):
// both are the same facet plane up to round-off.
constexpr double kEpsilonMatchTol = 1e-12;

// A point contact on a sphere (centre c, radius R) in unit direction d from
// the centre: p = c + R d, inward normal n = -d.
GraspContact sphereContact(const Eigen::Vector3d& c, const Eigen::Vector3d& d, double mu) {
  GraspContact k;
  k.p_O = c + kSphereRadius_m * d.normalized();
  k.n_O = -d.normalized();
  k.mu = mu;
  return k;
}

std::vector<Eigen::Vector3d> equator120() {
  std::vector<Eigen::Vector3d> d;
  for (int i = 0; i < 3; ++i) {
    const double a = 2.0 * M_PI * i / 3.0;
    d.emplace_back(std::cos(a), std::sin(a), 0.0);
  }
  return d;
}

std::vector<Eigen::Vector3d> tetrahedron() {
  return {Eigen::Vector3d(1, 1, 1).normalized(), Eigen::Vector3d(1, -1, -1).normalized(),
          Eigen::Vector3d(-1, 1, -1).normalized(), Eigen::Vector3d(-1, -1, 1).normalized()};
}

std::vector<GraspContact> sphereGrasp(const std::vector<Eigen::Vector3d>& dirs, double mu) {
  std::vector<GraspContact> g;
  for (const Eigen::Vector3d& d : dirs) g.push_back(sphereContact(Eigen::Vector3d::Zero(), d, mu));
  return g;
}

// Independent oracle (no Qhull): every facet of a full-dimensional 6-D polytope
// is spanned by 6 affinely independent generating points, and a hyperplane
// through 6 such points is a facet plane iff all points lie on one side. So the
// distance from an interior origin to the boundary is the minimum |b| over those
// hyperplanes. The normal through w0..w5 is the generalised cross product of
// (w1-w0, ..., w5-w0): a_k = (-1)^k det(D without column k).
double bruteForceEpsilon(const Wrench6Set& W) {
  const int n = static_cast<int>(W.cols());
  double best = std::numeric_limits<double>::infinity();
  std::vector<int> idx = {0, 1, 2, 3, 4, 5};
  while (true) {
    Eigen::Matrix<double, 5, 6> D;
    for (int r = 0; r < 5; ++r) D.row(r) = (W.col(idx[r + 1]) - W.col(idx[0])).transpose();
    Wrench6 a;
    for (int k = 0; k < 6; ++k) {
      Eigen::Matrix<double, 5, 5> minor;
      int cc = 0;
      for (int c = 0; c < 6; ++c) {
        if (c != k) minor.col(cc++) = D.col(c);
      }
      a(k) = ((k % 2) ? -1.0 : 1.0) * minor.determinant();
    }
    if (a.norm() > 1e-10) {
      a.normalize();
      const double b = a.dot(W.col(idx[0]));
      const Eigen::VectorXd s = (a.transpose() * W).transpose().array() - b;
      if (s.maxCoeff() <= kSupportTol || s.minCoeff() >= -kSupportTol) best = std::min(best, std::abs(b));
    }
    // next 6-subset in lexicographic order
    int i = 5;
    while (i >= 0 && idx[i] == n - 6 + i) --i;
    if (i < 0) break;
    ++idx[i];
    for (int j = i + 1; j < 6; ++j) idx[j] = idx[j - 1] + 1;
  }
  return best;
}

// Support function h(u) = max_i u . w_i; for an interior origin the distance to
// the boundary is min over unit u of h(u), attained at the nearest facet normal.
double support(const Wrench6Set& W, const Wrench6& u) { return (u.transpose() * W).maxCoeff(); }

Eigen::Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}

void expectNotForceClosure(const GwsResult& q) {
  EXPECT_FALSE(q.force_closure);
  EXPECT_EQ(q.epsilon, 0.0);
}

TEST(GraspWrenchSpace, CrossPolytopeHasKnownVolumeAndInradius) {
  // conv(+-e_i) in 6-D: volume 2^6 / 6!, inradius 1 / sqrt(6), every facet at that distance.
  Wrench6Set W(6, 12);
  W << Eigen::Matrix<double, 6, 6>::Identity(), -Eigen::Matrix<double, 6, 6>::Identity();
  const GraspWrenchSpace gws = computeGwsFromWrenches(W);
  EXPECT_TRUE(gws.quality.force_closure);
  EXPECT_NEAR(gws.quality.epsilon, 1.0 / std::sqrt(6.0), kRoundOffTol);
  EXPECT_NEAR(gws.quality.volume, 64.0 / 720.0, kRoundOffTol);
  EXPECT_NEAR(bruteForceEpsilon(W), 1.0 / std::sqrt(6.0), kRoundOffTol);
}

TEST(GraspWrenchSpace, HypercubeHasKnownVolumeAndInradius) {
  // [-1, 1]^6 (64 vertices): volume 64, inradius 1.
  Wrench6Set W(6, 64);
  for (int v = 0; v < 64; ++v) {
    for (int k = 0; k < 6; ++k) W(k, v) = (v >> k & 1) ? 1.0 : -1.0;
  }
  const GraspWrenchSpace gws = computeGwsFromWrenches(W);
  EXPECT_TRUE(gws.quality.force_closure);
  EXPECT_NEAR(gws.quality.epsilon, 1.0, kRoundOffTol);
  EXPECT_NEAR(gws.quality.volume, 64.0, 1e-9);
  EXPECT_NEAR(std::abs(gws.quality.worst_direction.maxCoeff()) +
                  std::abs(gws.quality.worst_direction.minCoeff()),
              1.0, kRoundOffTol);  // a coordinate axis
}

TEST(GraspWrenchSpace, FrictionlessSphereGraspsAreNeverForceClosure) {
  // Every normal passes through the centre, so all torques vanish: rank <= 3.
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<std::vector<Eigen::Vector3d>> grasps = {equator120(), tetrahedron()};
  std::vector<Eigen::Vector3d> many;
  for (int i = 0; i < 20; ++i) many.emplace_back(g(rng), g(rng), g(rng));
  grasps.push_back(many);
  for (const auto& dirs : grasps) {
    const GwsResult q = evaluateGrasp(sphereGrasp(dirs, 0.0), Eigen::Vector3d::Zero(),
                                      kSphereRadius_m);
    expectNotForceClosure(q);
    EXPECT_EQ(q.volume, 0.0);
    EXPECT_LE(q.affine_rank, 3);
    EXPECT_FALSE(q.degenerate_reason.empty());
  }
}

TEST(GraspWrenchSpace, AntipodalPairIsNotForceClosureIn6D) {
  // Both contacts lie on the x axis through the centre: (p - c) x f has no x
  // component for any f, so no torque about the axis can be resisted.
  const std::vector<GraspContact> g =
      sphereGrasp({Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0)}, 0.8);
  const GraspWrenchSpace gws = computeL1Gws(g, Eigen::Vector3d::Zero(), kSphereRadius_m);
  EXPECT_NEAR(gws.wrenches.row(3).cwiseAbs().maxCoeff(), 0.0, kRoundOffTol);
  expectNotForceClosure(gws.quality);
  EXPECT_EQ(gws.quality.volume, 0.0);
  EXPECT_EQ(gws.quality.affine_rank, 5);
}

// Three frictional contacts at 120 deg on the equator ARE force closure (theory):
// the normals n_i = -d_i sum to zero, so a common squeeze lambda n_i lies strictly
// inside every friction cone and balances; and the grasp map has rank 6:
// in-plane normal forces give (f_x, f_y), in-plane tangential forces give tau_z,
// and the three vertical tangential forces z_i give (f_z, tau_x, tau_y) =
// (sum z_i, R sum z_i sin a_i, -R sum z_i cos a_i), invertible for a_i = 0, 120,
// 240 deg. Full rank plus a strictly interior internal force = force closure
// for any mu > 0. The pyramid's edges contain the normal in their interior, so
// the linearised cone is force closure too.
TEST(GraspWrenchSpace, ThreeContactsAt120DegreesWithFrictionAreForceClosure) {
  const std::vector<GraspContact> g = sphereGrasp(equator120(), 0.5);
  const GraspWrenchSpace gws = computeL1Gws(g, Eigen::Vector3d::Zero(), kSphereRadius_m);
  const GwsResult& q = gws.quality;
  ASSERT_TRUE(q.force_closure) << q.degenerate_reason;
  EXPECT_EQ(q.num_wrenches, 24);
  EXPECT_GT(q.volume, 0.0);
  EXPECT_NEAR(q.epsilon, bruteForceEpsilon(gws.wrenches), kOracleTol);
  // support function: h(worst) = eps, and h(u) >= eps for every direction u
  EXPECT_NEAR(q.worst_direction.norm(), 1.0, kRoundOffTol);
  EXPECT_NEAR(support(gws.wrenches, q.worst_direction), q.epsilon, kRoundOffTol);
  std::mt19937 rng(11);
  std::normal_distribution<double> n01(0.0, 1.0);
  double h_min = std::numeric_limits<double>::infinity();
  for (int s = 0; s < 20000; ++s) {
    Wrench6 u;
    for (int k = 0; k < 6; ++k) u(k) = n01(rng);
    h_min = std::min(h_min, support(gws.wrenches, u.normalized()));
  }
  EXPECT_GE(h_min, q.epsilon - kRoundOffTol);
}

TEST(GraspWrenchSpace, TetrahedralContactsWithFrictionAreForceClosure) {
  const std::vector<GraspContact> g = sphereGrasp(tetrahedron(), 0.3);
  const GwsResult q8 = evaluateGrasp(g, Eigen::Vector3d::Zero(), kSphereRadius_m, 8);
  EXPECT_TRUE(q8.force_closure);
  const GraspWrenchSpace gws5 = computeL1Gws(g, Eigen::Vector3d::Zero(), kSphereRadius_m, 5);
  ASSERT_TRUE(gws5.quality.force_closure);
  EXPECT_NEAR(gws5.quality.epsilon, bruteForceEpsilon(gws5.wrenches), kOracleTol);
}

TEST(GraspWrenchSpace, FullRankGraspFromOneSideIsNotForceClosure) {
  // Three contacts below the equator all push upward (n_z > 0) with small
  // friction: no downward force is possible, origin outside a 6-D hull.
  std::vector<Eigen::Vector3d> dirs;
  for (int i = 0; i < 3; ++i) {
    const double a = 2.0 * M_PI * i / 3.0;
    dirs.emplace_back(0.6 * std::cos(a), 0.6 * std::sin(a), -0.8);
  }
  const GwsResult q = evaluateGrasp(sphereGrasp(dirs, 0.2), Eigen::Vector3d::Zero(), kSphereRadius_m);
  EXPECT_EQ(q.affine_rank, 6);
  EXPECT_TRUE(q.degenerate_reason.empty()) << q.degenerate_reason;
  expectNotForceClosure(q);
  EXPECT_LT(q.min_facet_margin, 0.0);
  EXPECT_GT(q.volume, 0.0);
}

TEST(GraspWrenchSpace, RigidMotionOfTheWholeGraspLeavesMeasuresUnchanged) {
  const Eigen::Vector3d c(0.01, -0.02, 0.03);
  std::vector<GraspContact> g;
  std::mt19937 rng(3);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (const Eigen::Vector3d& d : tetrahedron()) {
    // a perturbed tetrahedral grasp: force closure, no symmetry to hide errors
    const Eigen::Vector3d d_perturbed = d + 0.2 * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    GraspContact k = sphereContact(c, d_perturbed, 0.4);
    k.t1_O = frictionTangentBasis(k.n_O, Eigen::Vector3d::Zero()).col(0);
    g.push_back(k);
  }
  const GwsResult q0 = evaluateGrasp(g, c, kSphereRadius_m);
  ASSERT_TRUE(q0.force_closure);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::Matrix3d R = randomRotation(rng);
    const Eigen::Vector3d t(n01(rng), n01(rng), n01(rng));
    std::vector<GraspContact> moved = g;
    for (GraspContact& k : moved) {
      k.p_O = R * k.p_O + t;
      k.n_O = R * k.n_O;
      k.t1_O = R * k.t1_O;  // the pyramid turns with the grasp
    }
    const GwsResult q = evaluateGrasp(moved, R * c + t, kSphereRadius_m);
    EXPECT_TRUE(q.force_closure);
    EXPECT_NEAR(q.epsilon, q0.epsilon, kInvarianceTol * q0.epsilon);
    EXPECT_NEAR(q.volume, q0.volume, kInvarianceTol * q0.volume);
  }
}

TEST(GraspWrenchSpace, DuplicatingAContactLeavesMeasuresUnchanged) {
  std::vector<GraspContact> g = sphereGrasp(equator120(), 0.5);
  const GwsResult q0 = evaluateGrasp(g, Eigen::Vector3d::Zero(), kSphereRadius_m);
  g.push_back(g[1]);
  const GwsResult q = evaluateGrasp(g, Eigen::Vector3d::Zero(), kSphereRadius_m);
  EXPECT_EQ(q.num_wrenches, 32);
  EXPECT_NEAR(q.epsilon, q0.epsilon, kInvarianceTol * q0.epsilon);
  EXPECT_NEAR(q.volume, q0.volume, kInvarianceTol * q0.volume);
}

TEST(GraspWrenchSpace, IncreasingMuNeverLowersEpsilon) {
  // n lies in the hull of the edges, so the mu1 edges lie in the hull of the
  // mu2 > mu1 edges: the hulls are nested and eps cannot drop.
  for (const auto& dirs : {equator120(), tetrahedron()}) {
    double previous = 0.0;
    for (double mu : {0.05, 0.1, 0.2, 0.4, 0.8, 1.6}) {
      const GwsResult q = evaluateGrasp(sphereGrasp(dirs, mu), Eigen::Vector3d::Zero(),
                                        kSphereRadius_m);
      EXPECT_TRUE(q.force_closure) << "mu = " << mu;
      EXPECT_GE(q.epsilon, previous - kRoundOffTol) << "mu = " << mu;
      previous = q.epsilon;
    }
  }
}

TEST(GraspWrenchSpace, DegenerateInputsAreNotForceClosureWithoutThrowing) {
  const Eigen::Vector3d c = Eigen::Vector3d::Zero();
  // no contacts, one contact, 6 wrenches
  std::vector<Wrench6Set> inputs = {graspEdgeWrenches({}, c, kSphereRadius_m),
                                    graspEdgeWrenches(sphereGrasp(equator120(), 0.5), c,
                                                      kSphereRadius_m).leftCols(8),
                                    Wrench6Set::Identity(6, 6)};
  // 20 copies of one wrench; points in a 5-D subspace; coplanar (2-D) points
  inputs.push_back(Wrench6Set::Ones(6, 20));
  Wrench6Set flat = Wrench6Set::Random(6, 30);
  flat.row(2).setZero();
  inputs.push_back(flat);
  Wrench6Set planar = Wrench6Set::Zero(6, 30);
  planar.topRows(2) = Eigen::MatrixXd::Random(2, 30);
  inputs.push_back(planar);
  for (const Wrench6Set& W : inputs) {
    GraspWrenchSpace gws;
    ASSERT_NO_THROW(gws = computeGwsFromWrenches(W));
    expectNotForceClosure(gws.quality);
    EXPECT_EQ(gws.quality.volume, 0.0);
    EXPECT_FALSE(gws.quality.degenerate_reason.empty());
    EXPECT_TRUE(forceSpaceSlice(gws).empty());
  }
}

TEST(GraspWrenchSpace, NonFiniteWrenchAndBadContactsThrow) {
  Wrench6Set W = Wrench6Set::Random(6, 10);
  W(3, 4) = NAN;
  EXPECT_THROW(computeGwsFromWrenches(W), std::invalid_argument);
  std::vector<GraspContact> g = sphereGrasp(equator120(), 0.5);
  g[2].mu = -0.5;
  try {
    evaluateGrasp(g, Eigen::Vector3d::Zero(), kSphereRadius_m);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mu"), std::string::npos) << e.what();
  }
}

// Each vertex must satisfy every sliced half-space and lie on at least 3 of them;
// triangles must face away from the interior point 0.
void expectValidSlice(const GraspWrenchSpace& gws, const Polytope3& P, int free_start,
                      const Eigen::Vector3d& fixed) {
  ASSERT_FALSE(P.empty()) << P.empty_reason;
  ASSERT_GE(P.vertices.size(), 4u);
  ASSERT_GE(P.triangles.size(), 4u);
  const int fixed_start = 3 - free_start;
  for (const Eigen::Vector3d& v : P.vertices) {
    int active = 0;
    for (Eigen::Index k = 0; k < gws.facet_offsets.size(); ++k) {
      const double g = gws.facet_normals.col(k).segment<3>(free_start).dot(v) +
                       gws.facet_normals.col(k).segment<3>(fixed_start).dot(fixed) +
                       gws.facet_offsets(k);
      EXPECT_LE(g, 1e-9);
      active += std::abs(g) < 1e-8 ? 1 : 0;
    }
    EXPECT_GE(active, 3);
  }
  for (const auto& t : P.triangles) {
    const Eigen::Vector3d& a = P.vertices[t[0]];
    const Eigen::Vector3d n = (P.vertices[t[1]] - a).cross(P.vertices[t[2]] - a);
    EXPECT_GT(n.dot(a), 0.0);  // outward: 0 is inside
  }
}

TEST(GraspWrenchSpace, ForceSliceOfCrossPolytopeIsTheOctahedron) {
  Wrench6Set W(6, 12);
  W << Eigen::Matrix<double, 6, 6>::Identity(), -Eigen::Matrix<double, 6, 6>::Identity();
  const GraspWrenchSpace gws = computeGwsFromWrenches(W);
  const Polytope3 P = forceSpaceSlice(gws);
  ASSERT_EQ(P.vertices.size(), 6u) << P.empty_reason;
  for (const Eigen::Vector3d& v : P.vertices) {
    EXPECT_NEAR(v.cwiseAbs().sum(), 1.0, kRoundOffTol);
    EXPECT_NEAR(v.cwiseAbs().maxCoeff(), 1.0, kRoundOffTol);
  }
  EXPECT_EQ(P.triangles.size(), 8u);
  expectValidSlice(gws, P, 0, Eigen::Vector3d::Zero());
}

TEST(GraspWrenchSpace, ForceAndTorqueSlicesOfASphereGrasp) {
  const GraspWrenchSpace gws =
      computeL1Gws(sphereGrasp(equator120(), 0.5), Eigen::Vector3d::Zero(), kSphereRadius_m);
  ASSERT_TRUE(gws.quality.force_closure);
  expectValidSlice(gws, forceSpaceSlice(gws), 0, Eigen::Vector3d::Zero());
  expectValidSlice(gws, torqueSpaceSlice(gws), 3, Eigen::Vector3d::Zero());
  // slice through the nearest facet point eps * u: that point's force part is in it
  const Wrench6 w_star = gws.quality.epsilon * gws.quality.worst_direction;
  const Eigen::Vector3d tau_star = w_star.tail<3>();
  if (w_star.head<3>().norm() > 1e-6) {
    const Polytope3 P = forceSpaceSlice(gws, tau_star);
    expectValidSlice(gws, P, 0, tau_star);
  }
}

TEST(GraspWrenchSpace, LinfSpaceBracketsL1Epsilon) {
  // W_L1 subset W_Linf subset k W_L1 (k contacts), so eps_L1 <= eps_Linf <= k eps_L1.
  const std::vector<GraspContact> g = sphereGrasp(equator120(), 0.5);
  const GwsResult l1 = evaluateGrasp(g, Eigen::Vector3d::Zero(), kSphereRadius_m, 4);
  const GwsResult linf = computeLinfGws(g, Eigen::Vector3d::Zero(), kSphereRadius_m, 4).quality;
  ASSERT_TRUE(linf.force_closure);
  EXPECT_EQ(linf.num_wrenches, 5 * 5 * 5);
  EXPECT_GE(linf.epsilon, l1.epsilon - kRoundOffTol);
  EXPECT_LE(linf.epsilon, 3.0 * l1.epsilon + kRoundOffTol);
  EXPECT_THROW(linfGraspWrenches(sphereGrasp(tetrahedron(), 0.5), Eigen::Vector3d::Zero(),
                                 kSphereRadius_m, 8, 1000),
               std::invalid_argument);
}

// ---- epsilon without volume: the expanding-polytope fast path ----

double wrenchScale(const Wrench6Set& W) { return std::max(1.0, W.colwise().norm().maxCoeff()); }

// The epsilon-only result must equal the full hull's: same force closure, eps to
// kEpsilonMatchTol, and a worst direction along which the support function is
// eps (the full hull's nearest facet, or one equally near). Without force
// closure (full-hull fallback) every field but the volume is identical.
// Returns true if the partial hull was smaller than the full one (fast path taken).
bool expectFastMatchesFull(const Wrench6Set& W, const std::string& what) {
  const GwsResult full = computeGwsFromWrenches(W).quality;
  const GwsResult fast = computeGwsQuality(W, GwsMeasures{false});
  const double tol = kEpsilonMatchTol * wrenchScale(W);
  EXPECT_TRUE(std::isnan(fast.volume)) << what;
  EXPECT_EQ(fast.force_closure, full.force_closure) << what;
  EXPECT_EQ(fast.affine_rank, full.affine_rank) << what;
  EXPECT_EQ(fast.num_wrenches, full.num_wrenches) << what;
  EXPECT_EQ(fast.degenerate_reason, full.degenerate_reason) << what;
  EXPECT_NEAR(fast.epsilon, full.epsilon, tol) << what;
  EXPECT_NEAR(fast.min_facet_margin, full.min_facet_margin, tol) << what;
  if (full.force_closure) {
    EXPECT_NEAR(fast.worst_direction.norm(), 1.0, kRoundOffTol) << what;
    EXPECT_NEAR(support(W, fast.worst_direction), full.epsilon, tol) << what;
  } else {
    EXPECT_EQ(fast.min_facet_margin, full.min_facet_margin) << what;
    EXPECT_EQ(fast.worst_direction, full.worst_direction) << what;
  }
  // deterministic: the same bits on a second run
  const GwsResult again = computeGwsQuality(W, GwsMeasures{false});
  EXPECT_EQ(again.epsilon, fast.epsilon) << what;
  EXPECT_EQ(again.worst_direction, fast.worst_direction) << what;
  return full.force_closure && fast.num_facets < full.num_facets;
}

// A random grasp: 3..12 contacts with mu in [0.2, 1] on a sphere (radius 4 cm,
// optionally only on one cap, which is rarely force closure) or on the faces
// of a box, inward normals, the COG at the centre.
struct RandomGrasp {
  std::vector<GraspContact> contacts;
  Eigen::Vector3d p_OCog;
  double max_radius_m;
  int num_edges;
};

RandomGrasp randomGrasp(std::mt19937& rng) {
  std::uniform_int_distribution<int> count(3, 12), face(0, 5), edges(0, 2);
  std::uniform_real_distribution<double> mu(0.2, 1.0), u11(-1.0, 1.0), u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  RandomGrasp g;
  g.p_OCog = Eigen::Vector3d(0.01 * u11(rng), 0.01 * u11(rng), 0.01 * u11(rng));
  g.num_edges = 4 + 2 * edges(rng);
  const int n = count(rng);
  const bool on_box = u01(rng) < 0.5;
  const bool one_cap = u01(rng) < 0.25;
  const Eigen::Vector3d half_m(0.03, 0.02, 0.05);
  g.max_radius_m = on_box ? half_m.norm() : kSphereRadius_m;
  for (int i = 0; i < n; ++i) {
    GraspContact k;
    if (on_box) {
      // point on face f (axis f % 3, side +-), normal pointing into the box
      const int f = face(rng);
      Eigen::Vector3d x(u11(rng), u11(rng), u11(rng));
      x(f % 3) = f < 3 ? 1.0 : -1.0;
      k.p_O = g.p_OCog + half_m.cwiseProduct(x);
      k.n_O = -Eigen::Vector3d::Unit(f % 3) * x(f % 3);
    } else {
      Eigen::Vector3d d(n01(rng), n01(rng), n01(rng));
      if (one_cap) d.z() = -std::abs(d.z()) - 0.5;
      k = sphereContact(g.p_OCog, d, 0.0);
    }
    k.mu = mu(rng);
    g.contacts.push_back(k);
  }
  return g;
}

TEST(GraspWrenchSpace, EpsilonOnlyMatchesTheFullHullOnRandomGrasps) {
  std::mt19937 rng(16);
  int force_closure = 0, not_force_closure = 0, fast_path = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const RandomGrasp g = randomGrasp(rng);
    const Wrench6Set W = graspEdgeWrenches(g.contacts, g.p_OCog, g.max_radius_m, g.num_edges);
    const bool fast = expectFastMatchesFull(W, "trial " + std::to_string(trial));
    const bool fc = computeGwsQuality(W, GwsMeasures{false}).force_closure;
    force_closure += fc ? 1 : 0;
    not_force_closure += fc ? 0 : 1;
    fast_path += fast ? 1 : 0;
    // evaluateGrasp passes the option through unchanged
    EXPECT_EQ(evaluateGrasp(g.contacts, g.p_OCog, g.max_radius_m, g.num_edges, {false}).epsilon,
              computeGwsQuality(W, GwsMeasures{false}).epsilon);
  }
  // both kinds are exercised, and force-closure grasps do take the partial hull
  EXPECT_GE(force_closure, 60);
  EXPECT_GE(not_force_closure, 20);
  EXPECT_GE(fast_path, force_closure * 9 / 10);
}

TEST(GraspWrenchSpace, EpsilonOnlyMatchesTheFullHullOnSymmetricGrasps) {
  // coplanar, tied facets: the degenerate-prone inputs of the suites above
  std::vector<std::pair<std::string, Wrench6Set>> inputs;
  Wrench6Set cross(6, 12);
  cross << Eigen::Matrix<double, 6, 6>::Identity(), -Eigen::Matrix<double, 6, 6>::Identity();
  inputs.emplace_back("cross polytope", cross);
  Wrench6Set cube(6, 64);
  for (int v = 0; v < 64; ++v) {
    for (int k = 0; k < 6; ++k) cube(k, v) = (v >> k & 1) ? 1.0 : -1.0;
  }
  inputs.emplace_back("hypercube", cube);
  const Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int m : {4, 5, 8}) {
    for (double mu : {0.05, 0.3, 0.5, 1.6}) {
      const std::string tag = " m=" + std::to_string(m) + " mu=" + std::to_string(mu);
      inputs.emplace_back("equator120" + tag,
                          graspEdgeWrenches(sphereGrasp(equator120(), mu), c, kSphereRadius_m, m));
      inputs.emplace_back("tetrahedron" + tag,
                          graspEdgeWrenches(sphereGrasp(tetrahedron(), mu), c, kSphereRadius_m, m));
    }
  }
  std::vector<GraspContact> duplicated = sphereGrasp(equator120(), 0.5);
  duplicated.push_back(duplicated[1]);
  inputs.emplace_back("duplicated contact", graspEdgeWrenches(duplicated, c, kSphereRadius_m));
  inputs.emplace_back("antipodal pair",
                      graspEdgeWrenches(sphereGrasp({Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0)}, 0.8),
                                        c, kSphereRadius_m));
  inputs.emplace_back("frictionless", graspEdgeWrenches(sphereGrasp(tetrahedron(), 0.0), c, kSphereRadius_m));
  for (const auto& [what, W] : inputs) expectFastMatchesFull(W, what);
  EXPECT_NEAR(computeGwsQuality(cross, GwsMeasures{false}).epsilon, 1.0 / std::sqrt(6.0), kRoundOffTol);
  EXPECT_NEAR(computeGwsQuality(cube, GwsMeasures{false}).epsilon, 1.0, kRoundOffTol);
}

TEST(GraspWrenchSpace, VolumeIsNaNOnlyWhenNotRequested) {
  const std::vector<GraspContact> g = sphereGrasp(tetrahedron(), 0.3);
  const Eigen::Vector3d c = Eigen::Vector3d::Zero();
  const GraspWrenchSpace gws = computeL1Gws(g, c, kSphereRadius_m);
  const GwsResult with_volume = evaluateGrasp(g, c, kSphereRadius_m, kDefaultConeEdges, GwsMeasures{true});
  const GwsResult by_default = evaluateGrasp(g, c, kSphereRadius_m);
  const GwsResult without = evaluateGrasp(g, c, kSphereRadius_m, kDefaultConeEdges, GwsMeasures{false});
  ASSERT_TRUE(gws.quality.force_closure);
  ASSERT_GT(gws.quality.volume, 0.0);
  // the volume path is the full hull, bit for bit
  for (const GwsResult& q : {with_volume, by_default}) {
    EXPECT_EQ(q.volume, gws.quality.volume);
    EXPECT_EQ(q.epsilon, gws.quality.epsilon);
    EXPECT_EQ(q.num_facets, gws.quality.num_facets);
    EXPECT_EQ(q.worst_direction, gws.quality.worst_direction);
  }
  EXPECT_TRUE(std::isnan(without.volume));
  EXPECT_TRUE(without.force_closure);
  EXPECT_NEAR(without.epsilon, gws.quality.epsilon, kEpsilonMatchTol);
  // degenerate and not-force-closure grasps: NaN too (volume was not asked for)
  EXPECT_TRUE(std::isnan(evaluateGrasp(sphereGrasp(equator120(), 0.0), c, kSphereRadius_m,
                                       kDefaultConeEdges, {false}).volume));
  EXPECT_THROW(computeGwsQuality(Wrench6Set::Constant(6, 10, NAN), GwsMeasures{false}),
               std::invalid_argument);
}

// ---- the hull-free not-force-closure proof (provesNotForceClosure) ----

Eigen::Matrix<double, 6, 6> randomOrthogonal6(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Matrix<double, 6, 6> A;
  for (int i = 0; i < 36; ++i) A(i) = g(rng);
  return Eigen::HouseholderQR<Eigen::Matrix<double, 6, 6>>(A).householderQ();
}

// Whenever the proof fires, the hull (full, and the epsilon-only path) says not force
// closure with epsilon exactly 0 (the energy -eps = -0.0, the same bits), and the
// returned direction c is a unit vector with max_i c . w_i <= the proof tolerance.
// Returns whether it fired.
bool expectProofAgreesWithHull(const Wrench6Set& W, const std::string& what) {
  Wrench6 c = Wrench6::Zero();
  const bool proven = provesNotForceClosure(W, &c);
  const GwsResult full = computeGwsFromWrenches(W).quality;
  const GwsResult fast = computeGwsQuality(W, GwsMeasures{false});
  EXPECT_EQ(fast.force_closure, full.force_closure) << what;
  EXPECT_EQ(provesNotForceClosure(W), proven) << what;  // deterministic, direction optional
  if (!proven) return false;
  EXPECT_FALSE(full.force_closure) << what << " margin " << full.min_facet_margin;
  EXPECT_FALSE(fast.force_closure) << what;
  EXPECT_EQ(full.epsilon, 0.0) << what;
  EXPECT_EQ(fast.epsilon, 0.0) << what;
  EXPECT_TRUE(std::signbit(-full.epsilon)) << what;  // the planner's energy: -0.0
  EXPECT_NEAR(c.norm(), 1.0, 1e-15) << what;
  if (W.cols() > 0) EXPECT_LE(support(W, c), kNotForceClosureProofTolerance) << what;
  // every hull facet margin is at most the proven depth (+ Qhull round-off)
  if (full.degenerate_reason.empty()) {
    EXPECT_LE(full.min_facet_margin, kNotForceClosureProofTolerance + kRoundOffTol) << what;
  }
  return true;
}

// Random grasps (sphere, one cap, box faces): the proof never contradicts the hull,
// and it proves every non-force-closure grasp whose origin is clearly outside.
TEST(GraspWrenchSpace, NotForceClosureProofAgreesWithTheHullOnRandomGrasps) {
  std::mt19937 rng(31);
  int proven = 0, force_closure = 0, outside = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const RandomGrasp g = randomGrasp(rng);
    const Wrench6Set W = graspEdgeWrenches(g.contacts, g.p_OCog, g.max_radius_m, g.num_edges);
    const std::string what = "grasp " + std::to_string(trial);
    const bool p = expectProofAgreesWithHull(W, what);
    const GwsResult full = computeGwsFromWrenches(W).quality;
    proven += p;
    force_closure += full.force_closure;
    if (full.degenerate_reason.empty() && full.min_facet_margin < -1e-6) {
      ++outside;
      EXPECT_TRUE(p) << what << ": origin outside (margin " << full.min_facet_margin << ")";
    }
  }
  EXPECT_GT(force_closure, 50);
  EXPECT_GT(outside, 50);
  EXPECT_GE(proven, outside);
}

// Point clouds: Gaussian, shifted so the origin is inside, near the boundary or outside;
// too few points (0, 1, 6); rank-deficient (a 5-D subspace through the origin, an affine
// hyperplane off it); duplicates. The proof never contradicts the hull; it is complete
// where the origin is clearly off the set (outside a full hull, off an affine
// hyperplane, fewer than 7 points). A 5-D subspace through the origin holds the origin
// on W's boundary: the nearest point is the origin itself, so the nearest-point search
// has no direction and (correctly) leaves it to the hull.
TEST(GraspWrenchSpace, NotForceClosureProofAgreesWithTheHullOnDegenerateAndShiftedClouds) {
  std::mt19937 rng(32);
  std::normal_distribution<double> g(0.0, 1.0);
  auto cloud = [&](int n) {
    Wrench6Set W(6, n);
    for (int i = 0; i < 6 * n; ++i) W(i) = g(rng);
    return W;
  };
  int proven = 0, cases = 0;
  for (int n : {0, 1, 3, 6, 7, 8, 12, 30, 200}) {
    for (double shift : {0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 6.0}) {
      for (int rep = 0; rep < 4; ++rep, ++cases) {
        Wrench6Set W = cloud(n);
        Wrench6 u;
        for (int i = 0; i < 6; ++i) u(i) = g(rng);
        W.colwise() += shift * u.normalized();
        const std::string what = "n " + std::to_string(n) + " shift " + std::to_string(shift);
        const bool p = expectProofAgreesWithHull(W, what);
        proven += p;
        if (n < 7) {  // no 6-D hull: epsilon 0; every such set lies in a half-space
          EXPECT_TRUE(p) << what;
        }
        const GwsResult full = computeGwsFromWrenches(W).quality;
        if (full.degenerate_reason.empty() && full.min_facet_margin < -1e-6) EXPECT_TRUE(p) << what;
        // rank-deficient versions: the last coordinate projected out (a 5-D subspace
        // through the origin), or set to 1 (an affine hyperplane not through it)
        if (n >= 7) {
          const Eigen::Matrix<double, 6, 6> Q = randomOrthogonal6(rng);
          Wrench6Set flat = Q.transpose() * W;
          flat.row(5).setZero();
          expectProofAgreesWithHull(Q * flat, what + " in a 5-D subspace");
          flat.row(5).setOnes();
          EXPECT_TRUE(expectProofAgreesWithHull(Q * flat, what + " on an affine hyperplane")) << what;
          Wrench6Set twice(6, 2 * n);
          twice << W, W;
          EXPECT_EQ(expectProofAgreesWithHull(twice, what + " duplicated"), p) << what;
        }
      }
    }
  }
  EXPECT_GT(proven, cases / 4);
  EXPECT_LT(proven, cases);
}

// The boundary band: the hypercube [-1, 1]^6 shifted so the origin is at depth delta
// below its facet x_0 = delta, then rotated (so the depth holds only up to round-off).
// delta <= 0: outside or on the boundary (hull: not force closure, energy -0.0); delta in
// (0, 1e-9]: inside but not force closure (margin <= 1e-9); delta > 1e-9: force closure.
// Whatever fires must agree with the hull (the 1e-10 tolerance is below the hull's 1e-9).
// Never proven for delta > 2e-10 (no c has max c . w <= 1e-10, up to round-off). Proven
// for delta <= -1e-6. Within ~1e-7 of the boundary (delta = -1e-9 .. 1e-10, and the
// origin exactly on it) the nearest point is too close to the origin for its direction
// to be known in double precision (|x| ~ |delta|, x's round-off ~1e-16): the proof may
// fail there, and then the hull decides (slower, the same result).
// Also the half-cube {x_0 <= 0} (points on the boundary plane and behind it) and a
// frictionless sphere grasp (rank 3): on the boundary, agreement only.
TEST(GraspWrenchSpace, NotForceClosureProofOnTheBoundaryBand) {
  std::mt19937 rng(33);
  Wrench6Set cube(6, 64);
  for (int v = 0; v < 64; ++v)
    for (int i = 0; i < 6; ++i) cube(i, v) = (v >> i) & 1 ? 1.0 : -1.0;
  for (double delta : {-1e-3, -1e-6, -1e-9, -1e-12, 0.0, 1e-12, 5e-11, 3e-10, 9e-10, 2e-9, 1e-6, 0.5}) {
    for (int rep = 0; rep < 5; ++rep) {
      Wrench6Set W = cube;
      W.row(0).array() -= 1.0 - delta;
      if (rep > 0) W = randomOrthogonal6(rng) * W;
      const std::string what = "delta " + std::to_string(delta) + " rep " + std::to_string(rep);
      const bool p = expectProofAgreesWithHull(W, what);
      if (delta <= -1e-6) EXPECT_TRUE(p) << what;
      if (delta > 2 * kNotForceClosureProofTolerance) EXPECT_FALSE(p) << what;
      const GwsResult full = computeGwsFromWrenches(W).quality;
      EXPECT_EQ(full.force_closure, delta > 1.5e-9) << what << " margin " << full.min_facet_margin;
    }
  }
  // half-cube: x_0 in {-1, 0}: 32 points on the plane through the origin
  for (int rep = 0; rep < 5; ++rep) {
    Wrench6Set W = cube;
    W.row(0) = (W.row(0).array() - 1.0) / 2.0;
    if (rep > 0) W = randomOrthogonal6(rng) * W;
    expectProofAgreesWithHull(W, "half-cube " + std::to_string(rep));
  }
  // six frictionless contacts on a sphere: no torque at all (rank 3), the origin on W's boundary
  std::vector<Eigen::Vector3d> dirs = equator120();
  for (int i = 0; i < 3; ++i) dirs.push_back(Eigen::Vector3d(dirs[i].x(), dirs[i].y(), 0.5).normalized());
  const Wrench6Set W = graspEdgeWrenches(sphereGrasp(dirs, 0.0), Eigen::Vector3d::Zero(), kSphereRadius_m, 4);
  expectProofAgreesWithHull(W, "frictionless sphere grasp");
  EXPECT_THROW(provesNotForceClosure(Wrench6Set::Constant(6, 10, NAN)), std::invalid_argument);
}

}  // namespace
}  // namespace handsim
