// Human -> BarrettHand mapping ([Telemanip]): circle approximation of the coupled path,
// nearest-point projection vs brute force, mapping then FK, out-of-range poses, spread, force.
#include "model/telemanipulation.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "tests/test_util.h"
#include "model/units.h"

using namespace handsim;

namespace {

constexpr double kFkTol_m = 1e-9;              // mapping then Barrett FK lands on the target
constexpr double kCircleBound_m = 1.0 * kMm;   // [Telemanip] sec. III-C: "error less than one millimeter"
// "Ends" of the path: the first and last 10° of proximal travel (θF2 in [0, 10°) and (130°, 140°]),
// i.e. 1/14 of the joint range at each extreme. A least-squares circle spreads its error evenly
// over the interior and leaves the largest residuals at the two extremes, where the path's
// curvature departs most from the fit ([Telemanip]: "except for the two extreme positions"). Measured
// for BH8-262: the error first exceeds 1 mm below θF2 = 6.6° and above 132.3° (2.06 mm at 140°).
constexpr double kEnd_rad = 10 * kDeg;
constexpr double kDenseStep_rad = 0.005 * kDeg;  // brute-force nearest-point oracle
constexpr double kNearestTol_m = 1e-12;
const BarrettFinger kFingers[] = {BarrettFinger::F1, BarrettFinger::F2, BarrettFinger::F3};

// Brute force: the nearest of a dense sampling of the coupled path.
double bruteNearestDistance(const BarrettGeometry& g, const Eigen::Vector2d& p, double* th_out = nullptr) {
  double best = INFINITY;
  for (double th = 0; th <= g.proximal_max_rad + 1e-15; th += kDenseStep_rad) {
    const double d = (barrettPathPoint(g, th) - p).norm();
    if (d < best) {
      best = d;
      if (th_out) *th_out = th;
    }
  }
  return best;
}

HumanHandFrame randomFrame(test::Rng& rng, const HumanHandParams& h) {
  HumanHandFrame f;
  for (int k = 0; k < kHumanFingerCount; ++k) {
    const HumanFingerParams& p = h.fingers[k];
    f.fingers[k] = {rng.uniform(p.metacarpal_range.min_rad, p.metacarpal_range.max_rad),
                    rng.uniform(p.proximal_range.min_rad, p.proximal_range.max_rad),
                    rng.uniform(p.distal_range.min_rad, p.distal_range.max_rad),
                    rng.uniform(p.abduction_range.min_rad, p.abduction_range.max_rad)};
  }
  // keep the spread positive: index abducted toward +x, ring toward -x
  f.finger(HumanFinger::Index).abduction_rad = rng.uniform(0, 0.5);
  f.finger(HumanFinger::Ring).abduction_rad = rng.uniform(-0.5, 0);
  return f;
}

}  // namespace

TEST(Telemanipulation, CircleIsTheLeastSquaresFit) {
  const BarrettGeometry g;
  const BarrettPathCircle c = fitBarrettPathCircle(g);
  // oracle: the geometric sum of squares is stationary (perturbations do not decrease it)
  const auto ssq = [&](const BarrettPathCircle& cc) {
    double s = 0;
    for (int i = 0; i < 1401; ++i) s += std::pow(circleRadialError(cc, barrettPathPoint(g, g.proximal_max_rad * i / 1400)), 2);
    return s;
  };
  const double s0 = ssq(c);
  for (int j = 0; j < 3; ++j)
    for (double h : {-1e-5, 1e-5}) {
      BarrettPathCircle p = c;
      if (j < 2) p.center_K_m[j] += h;
      else p.radius_m += h;
      EXPECT_GE(ssq(p), s0) << "parameter " << j << " step " << h;
    }
  EXPECT_GT(c.phi_end_rad, c.phi_start_rad);  // the path runs counter-clockwise in (y_K, z_K)
}

TEST(Telemanipulation, CircleErrorUnderOneMillimetreExceptAtTheEnds) {
  const BarrettGeometry g;  // [GraspItModels] BH8-262: 50/70/55 mm, +5°, +40°
  const BarrettPathCircle c = fitBarrettPathCircle(g);
  double interior_max = 0, end_max = 0;
  for (double th = 0; th <= g.proximal_max_rad + 1e-15; th += 0.05 * kDeg) {
    const double e = std::abs(circleRadialError(c, barrettPathPoint(g, th)));
    if (th >= kEnd_rad && th <= g.proximal_max_rad - kEnd_rad) interior_max = std::max(interior_max, e);
    else end_max = std::max(end_max, e);
  }
  RecordProperty("circle_radius_mm", std::to_string(c.radius_m / kMm));
  RecordProperty("interior_max_error_mm", std::to_string(interior_max / kMm));
  RecordProperty("end_max_error_mm", std::to_string(end_max / kMm));
  std::printf("circle centre (%.3f, %.3f) mm, R = %.3f mm; max error interior %.4f mm, ends %.4f mm\n",
              c.center_K_m.x() / kMm, c.center_K_m.y() / kMm, c.radius_m / kMm, interior_max / kMm, end_max / kMm);
  EXPECT_LT(interior_max, kCircleBound_m);
}

TEST(Telemanipulation, ExactProjectionIsTheNearestPathPoint) {
  const BarrettGeometry g;
  test::Rng rng(21);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d p(rng.uniform(-0.08, 0.2), rng.uniform(-0.08, 0.16));
    const PathProjection pp = projectOntoBarrettPath(g, p);
    ASSERT_TRUE(pp.p_K_m.allFinite());
    EXPECT_LE(pp.distance_m, bruteNearestDistance(g, p) + kNearestTol_m) << p.transpose();
    EXPECT_NEAR((pp.p_K_m - barrettPathPoint(g, pp.proximal_rad)).norm(), 0, 1e-15);
  }
  // a point on the path projects onto itself
  const PathProjection on = projectOntoBarrettPath(g, barrettPathPoint(g, 77 * kDeg));
  EXPECT_NEAR(on.proximal_rad, 77 * kDeg, 1e-7);
  EXPECT_LT(on.distance_m, 1e-12);
  EXPECT_FALSE(on.at_end);
}

TEST(Telemanipulation, VerticalCircleProjectionKeepsY) {
  const BarrettGeometry g;
  const BarrettPathCircle c = fitBarrettPathCircle(g);
  for (double y = 0.0; y <= 0.15; y += 0.01) {
    const CircleProjection cp = projectVerticallyOntoCircle(c, y);
    EXPECT_FALSE(cp.clamped) << y;
    EXPECT_NEAR(cp.p_K_m.x(), y, 1e-15);
    EXPECT_NEAR(circleRadialError(c, cp.p_K_m), 0, 1e-15);
  }
  EXPECT_TRUE(projectVerticallyOntoCircle(c, 0.5).clamped);
  EXPECT_TRUE(projectVerticallyOntoCircle(c, -0.5).clamped);
}

TEST(Telemanipulation, MappingThenFkLandsOnTheTarget) {
  const BarrettGeometry g;
  const HumanHandParams h;
  test::Rng rng(31);
  for (PathProjectionMethod m : {PathProjectionMethod::kExactNearest, PathProjectionMethod::kCircleVertical}) {
    TelemanipulationOptions opt;
    opt.projection = m;
    const Telemanipulation t = makeTelemanipulation(g, h, opt);
    for (int i = 0; i < 200; ++i) {
      const HumanHandFrame frame = randomFrame(rng, h);
      const TeleopMapping map = mapHumanFrame(t, frame);
      EXPECT_NEAR(map.spread_rad,
                  0.5 * (frame.finger(HumanFinger::Index).abduction_rad - frame.finger(HumanFinger::Ring).abduction_rad),
                  1e-15);
      for (BarrettFinger f : kFingers) {
        const BarrettFingerCommand& c = map.finger(f);
        EXPECT_FALSE(c.human_out_of_range);
        EXPECT_FALSE(c.ik_mismatch) << (c.messages.empty() ? "" : c.messages.back());
        EXPECT_EQ(c.source, humanFingerFor(f));
        const Eigen::Vector3d p_fk = barrettTipInHand(g, f, c.spread_rad, c.proximal_rad, c.distal_rad);
        EXPECT_LT((p_fk - c.p_HTarget_m).norm(), kFkTol_m) << barrettFingerName(f);
        EXPECT_NEAR(c.distal_rad, c.proximal_rad * g.coupling, 1e-12);
        EXPECT_NEAR(c.motor_rad, 125 * c.proximal_rad, 1e-9);
        EXPECT_GE(c.proximal_rad, 0);
        EXPECT_LE(c.proximal_rad, g.proximal_max_rad);
        if (m == PathProjectionMethod::kExactNearest) {
          // the target is the nearest reachable point to the scaled human tip
          EXPECT_LE(c.projection_distance_m, bruteNearestDistance(g, c.p_KScaled_m) + kNearestTol_m);
        } else if (!c.circle_clamped) {
          EXPECT_NEAR(c.p_KCircle_m.x(), c.p_KScaled_m.x(), 1e-15);  // vertical: y kept
          // the circle point is within the circle error of the path (3 mm covers the ends, see above)
          EXPECT_LT((c.p_KCircle_m - c.p_KTarget_m).norm(), 3 * kMm);
        }
      }
      EXPECT_NEAR(map.spread_motor_rad, g.spread_ratio * map.spread_rad, 1e-12);
    }
  }
}

TEST(Telemanipulation, WorkspaceScaleMapsOpenFingerToOpenBarrettLength) {
  const BarrettGeometry g;
  const HumanFingerParams p;
  const double s = workspaceScale(g, p);
  // [Telemanip] eq. 17: (l1 + l2 cos φ2 + l3 cos(φ2+φ3)) / (lkm + lkp + lkd)
  EXPECT_NEAR(s, (0.050 + 0.070 * std::cos(5 * kDeg) + 0.055 * std::cos(45 * kDeg)) / 0.100, 1e-15);
  const Telemanipulation t = makeTelemanipulation(g, HumanHandParams{});
  const TeleopMapping m = mapHumanFrame(t, HumanHandFrame{});
  for (BarrettFinger f : kFingers) EXPECT_NEAR(m.finger(f).p_KScaled_m.x(), barrettOpenLength(g), 1e-15);
}

TEST(Telemanipulation, OutOfRangePoseIsFlaggedFiniteAndNearest) {
  const BarrettGeometry g;
  const HumanHandParams h;
  const Telemanipulation t = makeTelemanipulation(g, h);
  // over-flexed (beyond Table I), hyper-extended, and absurdly out of range
  const HumanFingerAngles poses[] = {{130 * kDeg, 140 * kDeg, 90 * kDeg, 0},
                                     {-30 * kDeg, 0, 0, 0},
                                     {10.0, -7.0, 25.0, 0}};
  for (const HumanFingerAngles& q : poses) {
    HumanHandFrame frame;
    for (auto& f : frame.fingers) f = q;
    const TeleopMapping map = mapHumanFrame(t, frame);
    EXPECT_TRUE(map.flagged());
    for (BarrettFinger f : kFingers) {
      const BarrettFingerCommand& c = map.finger(f);
      EXPECT_TRUE(c.human_out_of_range) << barrettFingerName(f);
      EXPECT_TRUE(c.flagged());
      EXPECT_FALSE(c.messages.empty());
      EXPECT_TRUE(c.p_HTarget_m.allFinite());
      EXPECT_TRUE(std::isfinite(c.proximal_rad) && std::isfinite(c.distal_rad) && std::isfinite(c.motor_rad));
      EXPECT_LE(c.projection_distance_m, bruteNearestDistance(g, c.p_KScaled_m) + kNearestTol_m);
      const Eigen::Vector3d p_fk = barrettTipInHand(g, f, c.spread_rad, c.proximal_rad, c.distal_rad);
      EXPECT_LT((p_fk - c.p_HTarget_m).norm(), kFkTol_m);
    }
  }
  // metacarpal hyper-extension puts the scaled tip below the open end: the nearest reachable
  // point is the open end itself (brute force agrees), flagged
  HumanHandFrame ext;
  for (auto& f : ext.fingers) f = poses[1];
  const TeleopMapping me = mapHumanFrame(t, ext);
  const BarrettFingerCommand& c = me.finger(BarrettFinger::F1);
  double th_brute = -1;
  bruteNearestDistance(g, c.p_KScaled_m, &th_brute);
  EXPECT_EQ(th_brute, 0);
  EXPECT_TRUE(c.projection_at_end);
  EXPECT_EQ(c.proximal_rad, 0);
}

TEST(Telemanipulation, SpreadFromAbductionsAndClamp) {
  EXPECT_NEAR(barrettSpreadFromAbductions(10 * kDeg, 0, -20 * kDeg), 15 * kDeg, 1e-15);
  const Telemanipulation t = makeTelemanipulation(BarrettGeometry{}, HumanHandParams{});
  HumanHandFrame f;
  f.finger(HumanFinger::Index).abduction_rad = -10 * kDeg;  // fingers crossed: negative spread
  f.finger(HumanFinger::Ring).abduction_rad = 10 * kDeg;
  const TeleopMapping m = mapHumanFrame(t, f);
  EXPECT_TRUE(m.spread_clamped);
  EXPECT_EQ(m.spread_rad, 0);
  ASSERT_FALSE(m.messages.empty());
  EXPECT_NE(m.messages[0].find("spread"), std::string::npos);
}

TEST(Telemanipulation, NonFiniteFrameThrowsNamingTheJoint) {
  const Telemanipulation t = makeTelemanipulation(BarrettGeometry{}, HumanHandParams{});
  HumanHandFrame f;
  f.finger(HumanFinger::Index).proximal_rad = NAN;
  try {
    mapHumanFrame(t, f);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("index.proximal"), std::string::npos) << e.what();
  }
}

TEST(Telemanipulation, ForceMapping) {
  // F = g_f τ / l: 0.2 N·m on a 55 mm arm, display scale 0.5
  EXPECT_NEAR(mapFingertipForce(0.2, 0.055, 0.5), 0.5 * 0.2 / 0.055, 1e-15);
  EXPECT_NEAR(mapFingertipForce(-0.1, 0.05, 1.0), -2.0, 1e-15);
  try {
    mapFingertipForce(0.1, 0, 1);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("moment_arm_m"), std::string::npos) << e.what();
  }
  EXPECT_THROW(mapFingertipForce(NAN, 0.05, 1), std::invalid_argument);
}

TEST(Telemanipulation, FrameColumnsAndDegrees) {
  const std::vector<std::string> cols = humanFrameColumns();
  ASSERT_EQ(cols.size(), 16u);
  EXPECT_EQ(cols.front(), "thumb_metacarpal_deg");
  EXPECT_EQ(cols[5], "index_proximal_deg");
  EXPECT_EQ(cols.back(), "ring_abduction_deg");
  std::array<double, 16> v{};
  for (int i = 0; i < 16; ++i) v[i] = i;
  const HumanHandFrame f = humanFrameFromDegrees(v);
  EXPECT_NEAR(f.finger(HumanFinger::Index).proximal_rad, 5 * kDeg, 1e-15);
  EXPECT_NEAR(f.finger(HumanFinger::Ring).abduction_rad, 15 * kDeg, 1e-15);
}

TEST(Telemanipulation, ExampleRecordingMapsCleanly) {
  // experiments/data/human_grasp_example.csv (synthesised): header matches humanFrameColumns(),
  // every frame is within the human ranges and maps to finite targets on the path
  std::ifstream in(std::string(HANDSIM_SOURCE_DIR) + "/experiments/data/human_grasp_example.csv");
  ASSERT_TRUE(in.good());
  const Telemanipulation t = makeTelemanipulation(BarrettGeometry{}, HumanHandParams{});
  std::string line;
  bool header = false;
  int frames = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 17u) << line;
    if (!header) {
      std::vector<std::string> expect = {"time_s"};
      for (const auto& c : humanFrameColumns()) expect.push_back(c);
      EXPECT_EQ(cells, expect);
      header = true;
      continue;
    }
    std::array<double, 16> v{};
    for (int i = 0; i < 16; ++i) v[i] = std::stod(cells[i + 1]);
    const TeleopMapping m = mapHumanFrame(t, humanFrameFromDegrees(v));
    for (BarrettFinger f : kFingers) {
      EXPECT_FALSE(m.finger(f).human_out_of_range);
      EXPECT_FALSE(m.finger(f).ik_mismatch);
      EXPECT_TRUE(m.finger(f).p_HTarget_m.allFinite());
    }
    EXPECT_FALSE(m.spread_clamped);
    ++frames;
  }
  EXPECT_GT(frames, 100);
}
