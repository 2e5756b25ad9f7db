// `handsim grasp` (experiments/grasp_driver.h): the seed's mug example (a
// BarrettHand wrap grasp of a cylinder), breakaway only on fingers whose
// proximal link is obstructed, re-engagement on reversal, output files, and
// bad input naming the key.
#include "experiments/grasp_driver.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <map>
#include <set>
#include <sstream>

#include "contact/link_contact_points.h"
#include "experiments/atomic_file.h"
#include "model/urdf_loader.h"

namespace fs = std::filesystem;

namespace handsim {
namespace {

// ε recomputed from quality.json's contacts must match the driver's (same hull code, same input).
constexpr double kEpsilonRecomputeTol = 1e-9;

const std::string kConfig = std::string(HANDSIM_SOURCE_DIR) + "/experiments/configs/barrett_grasp_cylinder.yaml";

YAML::Node shipped() { return YAML::LoadFile(kConfig); }

std::string tempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("handsim_grasp_test_" + name);
  fs::remove_all(p);
  return p.string();
}

std::string errorOf(const YAML::Node& root) {
  try {
    runGrasp(parseGraspConfig(root, kConfig), tempDir("bad"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

std::set<std::string> contactLinks(const GraspOutcome& g) {
  std::set<std::string> s;
  for (const auto& c : g.final_contacts) s.insert(c.link);
  return s;
}

// Closed-form onset of a proximal contact (planar, in the finger's flexion
// plane, World y-z): link2's contact sphere centres (y, z) in its joint frame
// rotate about the proximal joint J = (50 mm, 0) (URDF: knuckle l1 = 50 mm,
// spread 0) by theta = q2 + 5° (the URDF's phi2 row); a sphere of radius r
// touches the cylinder (axis along x through C, radius R) when
// |J + Rot(theta) p - C| = R + r, i.e. cos(theta + alpha - beta) =
// (rho² + |w|² - (R + r)²) / (2 rho |w|), w = C - J, p = rho (cos alpha, sin alpha),
// beta = arg w. Returns the smallest q2 >= 0 over the spheres (rad).
double proximalContactOnsetQ2(const std::vector<ContactPointSpec>& link2_points, double c_y, double c_z, double R) {
  const double kKnuckle_m = 0.05, kPhi2_rad = 5 * M_PI / 180;
  const double wy = c_y - kKnuckle_m, wz = c_z, W = std::hypot(wy, wz), beta = std::atan2(wz, wy);
  double best = INFINITY;
  for (const ContactPointSpec& p : link2_points) {
    const double y = p.p_L[1], z = p.p_L[2], rho = std::hypot(y, z), alpha = std::atan2(z, y);
    const double c = (rho * rho + W * W - std::pow(R + p.radius_m, 2)) / (2 * rho * W);
    if (std::abs(c) > 1) continue;
    for (double sgn : {-1.0, 1.0}) {
      const double q = std::remainder(beta - alpha + sgn * std::acos(c) - kPhi2_rad, 2 * M_PI);
      if (q >= 0) best = std::min(best, q);
    }
  }
  return best;
}

// Columns of a CSV file by header name.
std::map<std::string, std::vector<std::string>> readCsv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string f; std::getline(hs, f, ',');) names.push_back(f);
  std::map<std::string, std::vector<std::string>> cols;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    size_t k = 0;
    for (std::string f; std::getline(ls, f, ',') && k < names.size(); ++k) cols[names[k]].push_back(f);
  }
  return cols;
}

TEST(GraspDriver, BarrettWrapsMugInForceClosureAndBreaksAwayWhereProximalLinksAreStopped) {
  // The shipped mug config (seed 000 §4.2): the mug sits toward F1/F2, whose
  // proximal links touch it first; their clutches slip and the distal links
  // close around it. F3 reaches over and touches with its distal link only,
  // so its clutch never slips.
  const std::string out = tempDir("mug");
  const GraspConfig cfg = loadGraspConfig(kConfig);
  const GraspOutcome g = runGrasp(cfg, out);
  ASSERT_TRUE(g.ok) << g.reason;
  const std::set<std::string> links = contactLinks(g);
  for (const char* f : {"f1", "f2"}) {
    EXPECT_TRUE(links.count(std::string(f) + "_link2")) << f << " proximal";
    EXPECT_TRUE(links.count(std::string(f) + "_link3")) << f << " distal";
  }
  EXPECT_TRUE(links.count("f3_link3")) << "f3 distal";
  EXPECT_FALSE(links.count("f3_link2")) << "f3 proximal";
  EXPECT_TRUE(g.final_quality.force_closure) << g.final_quality.degenerate_reason;
  EXPECT_GT(g.final_quality.epsilon, 0);
  EXPECT_GT(g.final_quality.volume, 0);

  // breakaway exactly on the fingers whose proximal link was touched before the motor stopped
  const auto contacts = readCsv((fs::path(out) / "contacts.csv").string());
  const auto& c_t = contacts.at("time_s");
  const auto& c_link = contacts.at("link");
  auto firstContact = [&](const std::string& link) {
    for (size_t i = 0; i < c_t.size(); ++i)
      if (c_link[i] == link) return std::stod(c_t[i]);
    return static_cast<double>(INFINITY);
  };
  for (const auto& c : g.final_status.clutches) {
    const std::string f = c.follower.substr(0, 2);
    const size_t a = std::find(g.motor_names.begin(), g.motor_names.end(), f + "_j2") - g.motor_names.begin();
    ASSERT_LT(a, g.motor_names.size());
    const MotorStatus& m = g.final_status.motors[a];
    ASSERT_EQ(m.mode, MotorMode::Stopped) << f;
    EXPECT_EQ(g.link_names[m.stopped_by_link], f + "_link3") << f;
    const bool proximal_stopped = firstContact(f + "_link2") < m.stop_time_s;
    EXPECT_EQ(c.breakaways, proximal_stopped ? 1 : 0) << c.follower;
    EXPECT_EQ(c.engaged, !proximal_stopped) << c.follower;
    if (proximal_stopped) {
      EXPECT_GT(c.first_breakaway_s, firstContact(f + "_link2") - cfg.sample_interval_s) << f;
      EXPECT_LT(c.first_breakaway_s, m.stop_time_s) << f;
    }
  }
  EXPECT_EQ(g.final_status.clutches.size(), 3u);

  // F1's proximal contact starts where the closed form says: the sample before
  // the first contact sample is below the onset angle, the first one at or above
  LinkContactSampling sampling;
  sampling.spacing_m = cfg.spacing_m;
  sampling.box_sphere_radius_m = cfg.sphere_radius_m;
  sampling.box_faces = cfg.faces;
  const HandDescription desc = loadUrdfFile(cfg.hand.urdf);
  const double q2_onset = proximalContactOnsetQ2(linkContactPoints(desc, "f1_link2", sampling),
                                                 cfg.object.position_m[1], cfg.object.position_m[2], cfg.object.radius_m);
  ASSERT_TRUE(std::isfinite(q2_onset));
  const auto traj = readCsv((fs::path(out) / "trajectory.csv").string());
  const auto& t = traj.at("time_s");
  const auto& q2 = traj.at("f1_j2_q_rad");
  const double t_contact = firstContact("f1_link2");
  size_t k = 0;
  while (k < t.size() && std::stod(t[k]) < t_contact) ++k;
  ASSERT_GT(k, 0u);
  ASSERT_LT(k, t.size());
  EXPECT_LT(std::stod(q2[k - 1]), q2_onset);
  EXPECT_GE(std::stod(q2[k]), q2_onset);

  for (const char* f : {"trajectory.csv", "grasp.csv", "contacts.csv", "quality.json", "gws_force.json", "gws_torque.json",
                        "meta.json"})
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  // quality.json's contacts reproduce its ε
  const nlohmann::json q = nlohmann::json::parse(readFile((fs::path(out) / "quality.json").string()));
  std::vector<GraspContact> cs;
  for (const auto& c : q["contacts"]) {
    GraspContact kc;
    for (int i = 0; i < 3; ++i) kc.p_O[i] = c["p_O_m"][i], kc.n_O[i] = c["n_O"][i];
    kc.mu = c["mu"];
    cs.push_back(kc);
  }
  const GwsResult re = evaluateGrasp(cs, Eigen::Vector3d::Zero(), q["max_radius_m"], q["cone_edges"]);
  EXPECT_NEAR(re.epsilon, q["epsilon"].get<double>(), kEpsilonRecomputeTol);
  const nlohmann::json fsl = nlohmann::json::parse(readFile((fs::path(out) / "gws_force.json").string()));
  EXPECT_GT(fsl["vertices"].size(), 3u) << fsl["empty_reason"];
  // rubber on glass: the table's 1.0 on every contact
  for (const auto& c : g.final_contacts) EXPECT_DOUBLE_EQ(c.mu, 1.0);
}

TEST(GraspDriver, CylinderCentredBetweenTheFingersIsTouchedByTheFingertipsFirst) {
  // The distal links lead (40° distal offset): every motor stops at a distal
  // contact, no proximal link is obstructed, no clutch slips.
  YAML::Node root = shipped();
  YAML::Node p;
  for (double x : {0.0, 0.0, 58.0}) p.push_back(x);
  root["object"]["position_mm"] = p;
  const GraspOutcome g = runGrasp(parseGraspConfig(root, kConfig), tempDir("centred"));
  ASSERT_TRUE(g.ok) << g.reason;
  const std::set<std::string> links = contactLinks(g);
  for (const char* f : {"f1", "f2", "f3"}) EXPECT_TRUE(links.count(std::string(f) + "_link3")) << f << " distal";
  for (const auto& c : g.final_status.clutches) EXPECT_EQ(c.breakaways, 0) << c.follower;
  for (size_t a = 0; a < g.motor_names.size(); ++a) {
    if (g.motor_names[a] == "f1_spread") continue;
    const MotorStatus& m = g.final_status.motors[a];
    EXPECT_EQ(m.mode, MotorMode::Stopped) << g.motor_names[a];
    ASSERT_GE(m.stopped_by_link, 0) << g.motor_names[a];
    EXPECT_EQ(g.link_names[m.stopped_by_link], g.motor_names[a].substr(0, 2) + "_link3");
  }
}

TEST(GraspDriver, ClutchesReengageWhenTheMotionReverses) {
  // the mug: F1 and F2 break away at ≈ 0.56 s; opening at 0.8 s re-engages them
  YAML::Node root = shipped();
  root["auto_grasp"]["reverse_at_s"] = 0.8;
  root["duration_s"] = 1.6;
  const GraspOutcome g = runGrasp(parseGraspConfig(root, kConfig), tempDir("reverse"));
  ASSERT_TRUE(g.ok) << g.reason;
  for (const auto& c : g.final_status.clutches) {
    if (c.follower == "f3_j3") continue;
    EXPECT_EQ(c.breakaways, 1) << c.follower;
    EXPECT_EQ(c.reengagements, 1) << c.follower;
    EXPECT_TRUE(c.engaged) << c.follower;
  }
}

TEST(GraspDriver, BadInputNamesTheKey) {
  {
    YAML::Node r = shipped();
    r["materials"]["links_default"] = "unobtainium";
    const std::string e = errorOf(r);
    EXPECT_NE(e.find("materials.links_default"), std::string::npos) << e;
    EXPECT_NE(e.find("unobtainium"), std::string::npos) << e;
  }
  {
    YAML::Node r = shipped();
    r["object"]["material"] = "cheese";
    const std::string e = errorOf(r);
    EXPECT_NE(e.find("object.material"), std::string::npos) << e;
  }
  {
    // a user table with mu < 0
    const std::string dir = tempDir("table");
    fs::create_directories(dir);
    const std::string table = dir + "/neg.yaml";
    std::ofstream(table) << "static_friction:\n  - {a: rubber, b: glass, mu: -0.5}\n";
    YAML::Node r = shipped();
    r["materials"]["table"] = table;
    const std::string e = errorOf(r);
    EXPECT_NE(e.find("materials.table"), std::string::npos) << e;
    EXPECT_NE(e.find("mu"), std::string::npos) << e;
  }
  {
    // the mug sunk into the palm
    YAML::Node r = shipped();
    YAML::Node p;
    for (double x : {0.0, 0.0, -20.0}) p.push_back(x);
    r["object"]["position_mm"] = p;
    const std::string e = errorOf(r);
    EXPECT_NE(e.find("object.position_mm"), std::string::npos) << e;
    EXPECT_NE(e.find("overlaps"), std::string::npos) << e;
    EXPECT_NE(e.find("palm"), std::string::npos) << e;
  }
  {
    // through F1's proximal link at start
    YAML::Node r = shipped();
    YAML::Node p;
    for (double x : {25.0, 85.0, 0.0}) p.push_back(x);
    r["object"]["position_mm"] = p;
    const std::string e = errorOf(r);
    EXPECT_NE(e.find("object.position_mm"), std::string::npos) << e;
    EXPECT_NE(e.find("overlaps"), std::string::npos) << e;
  }
  {
    YAML::Node r = shipped();
    r["object"]["shape"] = "mesh";
    const std::string e = errorOf(r);
    EXPECT_NE(e.find("object.shape"), std::string::npos) << e;
  }
  {
    YAML::Node r = shipped();
    r["auto_grasp"]["breakaway_torqe_Nm"] = 1;
    const std::string e = errorOf(r);
    EXPECT_NE(e.find("breakaway_torque_Nm"), std::string::npos) << e;
  }
  {
    YAML::Node r = shipped();
    r["auto_grasp"]["velocity_deg_per_s"]["f1_j3"] = 10;
    const std::string e = errorOf(r);
    EXPECT_NE(e.find("auto_grasp.velocity_deg_per_s.f1_j3"), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace handsim

namespace handsim {
namespace {

// The same 70 x 50 x 120 mm box as `shape: box` and as `shape: mesh` from a file
// whose origin is a corner (centre of mass at (35, 25, 60) mm in O): placed so
// both occupy the same space, the grasps must agree, which holds only if the
// driver takes torques about the true COG (not about O). The fingers close on
// the 50 mm sides: a force-closure grasp (ε ≈ 0.24).
constexpr double kSameGraspEpsilonTol = 1e-6;
constexpr double kGraspWallTimeLimit_s = 30;

YAML::Node boxObjectConfig(bool as_mesh) {
  YAML::Node root = YAML::LoadFile(kConfig);
  YAML::Node o;
  o["name"] = "block";
  o["rpy_deg"] = std::vector<double>{0, 90, 0};  // z_O along World x
  if (as_mesh) {
    o["shape"] = "mesh";
    o["mesh_file"] = "../data/meshes/box_70x50x120_corner.obj";  // relative to the config
    // centre (0, 0, 58) mm minus R_WO (35, 25, 60) mm, R_WO = Ry(90°): (x, y, z) -> (z, y, -x)
    o["position_mm"] = std::vector<double>{-60, -25, 93};
  } else {
    o["shape"] = "box";
    o["size_mm"] = std::vector<double>{70, 50, 120};
    o["position_mm"] = std::vector<double>{0, 0, 58};
  }
  o["material"] = "glass";
  o["stiffness_N_per_m"] = 20000;
  o["damping_N_s_per_m"] = 20;
  o["fixed"] = true;
  root["object"] = o;
  root["duration_s"] = 1.5;  // contact at ~0.7 s; the whole run takes ~0.2 s of wall time
  return root;
}

TEST(GraspDriver, BoxAndTheSameBoxAsAnOffsetMeshGiveTheSameGrasp) {
  const std::string box_dir = tempDir("box"), mesh_dir = tempDir("box_mesh");
  const GraspOutcome box = runGrasp(parseGraspConfig(boxObjectConfig(false), kConfig), box_dir);
  const GraspOutcome mesh = runGrasp(parseGraspConfig(boxObjectConfig(true), kConfig), mesh_dir);
  ASSERT_TRUE(box.ok) << box.reason;
  ASSERT_TRUE(mesh.ok) << mesh.reason;
  EXPECT_LT(box.wall_time_s, kGraspWallTimeLimit_s);
  EXPECT_LT(mesh.wall_time_s, kGraspWallTimeLimit_s);
  ASSERT_GT(box.final_contacts.size(), 0u);
  EXPECT_EQ(mesh.final_contacts.size(), box.final_contacts.size());
  EXPECT_TRUE(box.final_quality.force_closure) << box.final_quality.degenerate_reason;
  EXPECT_EQ(mesh.final_quality.force_closure, box.final_quality.force_closure);
  EXPECT_NEAR(mesh.final_quality.epsilon, box.final_quality.epsilon, kSameGraspEpsilonTol);
  EXPECT_NEAR(mesh.final_quality.volume, box.final_quality.volume, kSameGraspEpsilonTol);
  // quality.json reports the mesh's COG in O (m) and the same torque scale rho
  const nlohmann::json qb = nlohmann::json::parse(readFile((fs::path(box_dir) / "quality.json").string()));
  const nlohmann::json qm = nlohmann::json::parse(readFile((fs::path(mesh_dir) / "quality.json").string()));
  const double cog_mm[3] = {35, 25, 60};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(qm["cog_O_m"][i].get<double>(), cog_mm[i] * 1e-3, 1e-12);
  EXPECT_NEAR(qm["max_radius_m"].get<double>(), qb["max_radius_m"].get<double>(), 1e-12);
}

}  // namespace
}  // namespace handsim
