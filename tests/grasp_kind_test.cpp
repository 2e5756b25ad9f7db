// Kind `grasp` (experiments/kinds/grasp.h) through the experiment engine
// (runExperiment, `handsim run`): the [GraspIt] §4.2 mug example (a BarrettHand wrap
// grasp of a cylinder), breakaway only on fingers whose proximal link is
// obstructed, re-engagement on reversal, the output files and metrics, the
// resolved config reproducing the run, and bad input naming the key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "contact/grasp_wrench_space.h"
#include "contact/link_contact_points.h"
#include "experiments/config.h"
#include "experiments/runner.h"
#include "model/urdf_loader.h"
#include "tests/experiments_test_util.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace handsim {
namespace {

// ε recomputed from quality.json's contacts must match the run's (same hull code, same input).
constexpr double kEpsilonRecomputeTol = 1e-9;

const std::string kConfig = test::shippedConfig("barrett_grasp_cylinder.yaml");

YAML::Node shipped() { return readConfigYaml(kConfig); }

std::string tempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("handsim_grasp_kind_test_" + name);
  fs::remove_all(p);
  return p.string();
}

RunOutcome run(const YAML::Node& root, const std::string& out_dir) { return runExperiment(parseConfig(root, kConfig), out_dir); }

std::string errorOf(const YAML::Node& root) {
  try {
    runExperiment(parseConfig(root, kConfig), tempDir("bad"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

// The error of a config given as text, parsed as if it were the shipped file
// (relative paths resolve the same; messages carry its name and line numbers).
std::string errorOfText(const std::string& text) {
  try {
    runExperiment(parseConfig(YAML::Load(text), kConfig), tempDir("bad_text"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

// The shipped config's text with the first `from` replaced by `to`; *line is its 1-based line.
std::string shippedTextWith(const std::string& from, const std::string& to, int* line = nullptr) {
  std::string text = test::slurp(kConfig);
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (line) *line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  return text.replace(at, from.size(), to);
}

json readJson(const std::string& path) { return json::parse(test::slurp(path)); }

std::set<std::string> contactLinks(const json& quality) {
  std::set<std::string> s;
  for (const auto& c : quality["contacts"]) s.insert(c["link"].get<std::string>());
  return s;
}

const json& motorOf(const json& quality, const std::string& joint) {
  for (const auto& m : quality["motors"])
    if (m["joint"] == joint) return m;
  static const json none;
  ADD_FAILURE() << "no motor " << joint << " in quality.json";
  return none;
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

const char* const kGraspFiles[] = {"trajectory.csv", "grasp.csv",  "contacts.csv", "quality.json", "gws_force.json",
                                   "gws_torque.json", "config.yaml", "meta.json"};

TEST(GraspKind, PalmContactsCarryAFreeObjectsWeight) {
  // A free 0.2 kg box (30 x 30 x 20 mm) dropped 0.5 mm onto the palm beside the
  // knuckles, the hand held open: at rest the palm's contacts carry its weight
  // (Σ Fn = m g) with their centre of pressure under its centre of mass.
  YAML::Node root = shipped();
  YAML::Node box;
  box["name"] = "block";
  box["shape"] = "box";
  box["size_mm"] = std::vector<double>{30, 30, 20};
  // centred over four palm contact spheres (the 90 mm face less the 1 mm sphere
  // radius each side, in 7 cells of 88/7 mm): equal loads, so the box sits level;
  // off centre it tilts (by ~2 mrad here) and Σ Fn = m g cos θ
  const double cell_mm = 88.0 / 7;
  box["position_mm"] = std::vector<double>{2 * cell_mm, -2 * cell_mm, 10.5};
  box["fixed"] = false;
  box["mass_kg"] = 0.2;
  box["material"] = "glass";
  box["stiffness_N_per_m"] = 20000;
  box["damping_N_s_per_m"] = 20;
  root["objects"] = YAML::Node(YAML::NodeType::Sequence);
  root["objects"].push_back(box);
  root["contact_points"]["links"] = std::vector<std::string>{"palm", "f1_link2", "f3_link2"};
  for (const char* m : {"f1_j2", "f2_j2", "f3_j2"}) root["grasp"]["auto_grasp"]["velocity_deg_per_s"][m] = 0;
  root["duration_s"] = 0.5;
  root["integrator"]["accuracy"] = 1e-8;
  const std::string out = tempDir("palm_load");
  const RunOutcome oc = run(root, out);
  ASSERT_TRUE(oc.ok) << oc.reason;
  const auto c = readCsv(out + "/contacts.csv");
  const std::string t_end = c.at("time_s").back();
  double sum_fn = 0, moment_x = 0, moment_y = 0;
  int n = 0;
  for (size_t i = 0; i < c.at("time_s").size(); ++i) {
    if (c.at("time_s")[i] != t_end) continue;
    EXPECT_EQ(c.at("link")[i], "palm");
    const double fn = std::stod(c.at("fn_N")[i]);
    sum_fn += fn;
    moment_x += fn * std::stod(c.at("px_O_m")[i]);  // object frame: origin at the box's centre of mass
    moment_y += fn * std::stod(c.at("py_O_m")[i]);
    ++n;
  }
  const double weight_N = 0.2 * 9.80665;
  constexpr double kStaticRelTol = 1e-6;  // settled: ζ ≈ 0.5 at ωn ≈ 1e3 rad/s, 0.5 s
  EXPECT_GE(n, 4);
  EXPECT_NEAR(sum_fn, weight_N, kStaticRelTol * weight_N);
  // centre of pressure Σ Fn p / Σ Fn at the centre of mass, within the tolerance times the box size
  EXPECT_NEAR(moment_x / sum_fn, 0.0, kStaticRelTol * 0.03);
  EXPECT_NEAR(moment_y / sum_fn, 0.0, kStaticRelTol * 0.03);
  std::printf("palm: %d contacts carry %.9f N (m g = %.9f N), centre of pressure (%.2e, %.2e) m from the COM\n", n,
              sum_fn, weight_N, moment_x / sum_fn, moment_y / sum_fn);
}

TEST(GraspKind, BarrettWrapsMugInForceClosureAndBreaksAwayWhereProximalLinksAreStopped) {
  // The shipped mug config ([GraspIt] §4.2): the mug sits toward F1/F2, whose
  // proximal links touch it first; their clutches slip and the distal links
  // close around it. F3 reaches over and touches with its distal link only,
  // so its clutch never slips.
  const std::string out = tempDir("mug");
  const Config cfg = loadConfig(kConfig);
  const RunOutcome g = runExperiment(cfg, out);
  ASSERT_TRUE(g.ok) << g.reason;
  for (const char* f : kGraspFiles) EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  const json q = readJson(out + "/quality.json");
  const std::set<std::string> links = contactLinks(q);
  for (const char* f : {"f1", "f2"}) {
    EXPECT_TRUE(links.count(std::string(f) + "_link2")) << f << " proximal";
    EXPECT_TRUE(links.count(std::string(f) + "_link3")) << f << " distal";
  }
  EXPECT_TRUE(links.count("f3_link3")) << "f3 distal";
  EXPECT_FALSE(links.count("f3_link2")) << "f3 proximal";
  EXPECT_TRUE(q["force_closure"].get<bool>()) << q["degenerate_reason"];
  EXPECT_GT(q["epsilon"].get<double>(), 0);
  EXPECT_GT(q["volume"].get<double>(), 0);

  // the metrics (summary.csv columns) are the final grasp of quality.json
  EXPECT_EQ(g.metric("force_closure"), 1);
  EXPECT_EQ(g.metric("epsilon"), q["epsilon"].get<double>());
  EXPECT_EQ(g.metric("volume"), q["volume"].get<double>());
  EXPECT_EQ(g.metric("min_facet_margin"), q["min_facet_margin"].get<double>());
  EXPECT_EQ(g.metric("num_contacts"), static_cast<double>(q["contacts"].size()));
  EXPECT_EQ(g.metric("links_in_contact"), static_cast<double>(links.size()));

  // breakaway exactly on the fingers whose proximal link was touched before the motor stopped
  const auto contacts = readCsv(out + "/contacts.csv");
  const auto& c_t = contacts.at("time_s");
  const auto& c_link = contacts.at("link");
  EXPECT_EQ(contacts.at("fn_N").size(), c_t.size());
  auto firstContact = [&](const std::string& link) {
    for (size_t i = 0; i < c_t.size(); ++i)
      if (c_link[i] == link) return std::stod(c_t[i]);
    return static_cast<double>(INFINITY);
  };
  int breakaways = 0;
  double first_breakaway = INFINITY;
  for (const auto& c : q["breakaway"]) {
    const std::string follower = c["follower"];
    const std::string f = follower.substr(0, 2);
    const json& m = motorOf(q, f + "_j2");
    ASSERT_TRUE(m["stopped"].get<bool>()) << f;
    EXPECT_EQ(m["stopped_by_link"], f + "_link3") << f;
    const double stop_time_s = m["stop_time_s"].get<double>();
    const bool proximal_stopped = firstContact(f + "_link2") < stop_time_s;
    EXPECT_EQ(c["breakaways"].get<int>(), proximal_stopped ? 1 : 0) << follower;
    EXPECT_EQ(c["engaged"].get<bool>(), !proximal_stopped) << follower;
    if (proximal_stopped) {
      const double t_b = c["first_breakaway_s"].get<double>();
      EXPECT_GT(t_b, firstContact(f + "_link2") - cfg.sample_interval_s) << f;
      EXPECT_LT(t_b, stop_time_s) << f;
      first_breakaway = std::min(first_breakaway, t_b);
    } else {
      EXPECT_TRUE(c["first_breakaway_s"].is_null())  // never slipped: no time (as metric first_breakaway_s)
          << follower << ": first_breakaway_s = " << c["first_breakaway_s"];
    }
    breakaways += c["breakaways"].get<int>();
  }
  EXPECT_EQ(q["breakaway"].size(), 3u);
  EXPECT_EQ(g.metric("breakaways"), breakaways);
  EXPECT_EQ(breakaways, 2);  // F1 and F2
  EXPECT_EQ(g.metric("first_breakaway_s"), first_breakaway);

  // F1's proximal contact starts where the closed form says: the sample before
  // the first contact sample is below the onset angle, the first one at or above
  LinkContactSampling sampling;
  sampling.spacing_m = cfg.contact_points.spacing_m;
  sampling.box_sphere_radius_m = cfg.contact_points.sphere_radius_m;
  sampling.box_faces = cfg.contact_points.faces;
  const HandDescription desc = loadUrdfFile(cfg.hand.urdf);
  const ObjectConfig& mug = cfg.objects.at(0);
  const double q2_onset =
      proximalContactOnsetQ2(linkContactPoints(desc, "f1_link2", sampling), mug.position_m[1], mug.position_m[2], mug.radius_m);
  ASSERT_TRUE(std::isfinite(q2_onset));
  const auto traj = readCsv(out + "/trajectory.csv");
  const auto& t = traj.at("time_s");
  const auto& q2 = traj.at("f1_j2_q_rad");
  const double t_contact = firstContact("f1_link2");
  size_t k = 0;
  while (k < t.size() && std::stod(t[k]) < t_contact) ++k;
  ASSERT_GT(k, 0u);
  ASSERT_LT(k, t.size());
  EXPECT_LT(std::stod(q2[k - 1]), q2_onset);
  EXPECT_GE(std::stod(q2[k]), q2_onset);
  // the kind's columns follow the common ones
  for (const char* c : {"f1_j2_qref_rad", "f1_j2_tau_Nm", "f1_j2_stopped", "f1_j3_engaged"}) EXPECT_TRUE(traj.count(c)) << c;

  // quality.json's contacts reproduce its ε
  std::vector<GraspContact> cs;
  for (const auto& c : q["contacts"]) {
    GraspContact kc;
    for (int i = 0; i < 3; ++i) kc.p_O[i] = c["p_O_m"][i], kc.n_O[i] = c["n_O"][i];
    kc.mu = c["mu"];
    EXPECT_GE(c["fn_N"].get<double>(), 0);
    cs.push_back(kc);
  }
  const GwsResult re = evaluateGrasp(cs, Eigen::Vector3d::Zero(), q["max_radius_m"], q["cone_edges"]);
  EXPECT_NEAR(re.epsilon, q["epsilon"].get<double>(), kEpsilonRecomputeTol);
  const json fsl = readJson(out + "/gws_force.json");
  EXPECT_GT(fsl["vertices"].size(), 3u) << fsl["empty_reason"];
  // rubber on glass: the table's 1.0 on every contact
  for (const auto& c : q["contacts"]) EXPECT_DOUBLE_EQ(c["mu"].get<double>(), 1.0);
  const json meta = readJson(out + "/meta.json");
  EXPECT_EQ(meta["kind"], "grasp");
  EXPECT_EQ(meta["status"], "ok");
}

TEST(GraspKind, CylinderCentredBetweenTheFingersIsTouchedByTheFingertipsFirst) {
  // The distal links lead (40° distal offset): every motor stops at a distal
  // contact, no proximal link is obstructed, no clutch slips.
  YAML::Node root = shipped();
  root["objects"][0]["position_mm"] = std::vector<double>{0.0, 0.0, 58.0};
  const std::string out = tempDir("centred");
  const RunOutcome g = run(root, out);
  ASSERT_TRUE(g.ok) << g.reason;
  const json q = readJson(out + "/quality.json");
  const std::set<std::string> links = contactLinks(q);
  for (const char* f : {"f1", "f2", "f3"}) EXPECT_TRUE(links.count(std::string(f) + "_link3")) << f << " distal";
  for (const auto& c : q["breakaway"]) EXPECT_EQ(c["breakaways"].get<int>(), 0) << c["follower"];
  EXPECT_EQ(g.metric("breakaways"), 0);
  EXPECT_TRUE(std::isnan(g.metric("first_breakaway_s")));  // null: no clutch slipped
  for (const auto& m : q["motors"]) {
    const std::string joint = m["joint"];
    if (joint == "f1_spread") continue;
    EXPECT_TRUE(m["stopped"].get<bool>()) << joint;
    ASSERT_NE(m["stopped_by_link"], "") << joint;
    EXPECT_EQ(m["stopped_by_link"], joint.substr(0, 2) + "_link3");
  }
}

TEST(GraspKind, ClutchesReengageWhenTheMotionReverses) {
  // the mug: F1 and F2 break away at ≈ 0.56 s; opening at 0.8 s re-engages them
  YAML::Node root = shipped();
  root["grasp"]["auto_grasp"]["reverse_at_s"] = 0.8;
  root["duration_s"] = 1.6;
  const std::string out = tempDir("reverse");
  const RunOutcome g = run(root, out);
  ASSERT_TRUE(g.ok) << g.reason;
  const json q = readJson(out + "/quality.json");
  ASSERT_EQ(q["breakaway"].size(), 3u);
  for (const auto& c : q["breakaway"]) {
    if (c["follower"] == "f3_j3") continue;
    EXPECT_EQ(c["breakaways"].get<int>(), 1) << c["follower"];
    EXPECT_EQ(c["reengagements"].get<int>(), 1) << c["follower"];
    EXPECT_TRUE(c["engaged"].get<bool>()) << c["follower"];
  }
}

TEST(GraspKind, BadInputNamesTheKey) {
  {
    YAML::Node r = shipped();
    r["grasp"]["materials"]["links_default"] = "unobtainium";
    const std::string e = errorOf(r);
    EXPECT_NE(e.find("grasp.materials.links_default"), std::string::npos) << e;
    EXPECT_NE(e.find("unobtainium"), std::string::npos) << e;
  }
  {
    YAML::Node r = shipped();
    r["grasp"]["materials"]["links"]["f1_link3"] = "unobtainium";
    const std::string e = errorOf(r);
    EXPECT_NE(e.find("grasp.materials.links.f1_link3: unknown material 'unobtainium'"), std::string::npos) << e;
  }
  {
    YAML::Node r = shipped();
    r["grasp"]["materials"]["links"]["f9_link3"] = "rubber";
    const std::string e = errorOf(r);
    EXPECT_NE(e.find("grasp.materials.links.f9_link3: no link 'f9_link3'"), std::string::npos) << e;
  }
  {
    YAML::Node r = shipped();
    r["objects"][0]["material"] = "cheese";
    const std::string e = errorOf(r);
    EXPECT_NE(e.find("objects.0.material"), std::string::npos) << e;
  }
  {
    // a user table with mu < 0
    const std::string dir = tempDir("table");
    fs::create_directories(dir);
    const std::string table = dir + "/neg.yaml";
    std::ofstream(table) << "static_friction:\n  - {a: rubber, b: glass, mu: -0.5}\n";
    YAML::Node r = shipped();
    r["grasp"]["materials"]["table"] = table;
    const std::string e = errorOf(r);
    EXPECT_NE(e.find("grasp.materials.table"), std::string::npos) << e;
    EXPECT_NE(e.find("mu"), std::string::npos) << e;
  }
  {
    // the mug sunk into the palm
    YAML::Node r = shipped();
    r["objects"][0]["position_mm"] = std::vector<double>{0.0, 0.0, -20.0};
    const std::string e = errorOf(r);
    EXPECT_NE(e.find("objects.0.position_mm"), std::string::npos) << e;
    EXPECT_NE(e.find("overlaps"), std::string::npos) << e;
    EXPECT_NE(e.find("palm"), std::string::npos) << e;
  }
  {
    // through F1's proximal link at start
    YAML::Node r = shipped();
    r["objects"][0]["position_mm"] = std::vector<double>{25.0, 85.0, 0.0};
    const std::string e = errorOf(r);
    EXPECT_NE(e.find("objects.0.position_mm"), std::string::npos) << e;
    EXPECT_NE(e.find("overlaps"), std::string::npos) << e;
  }
  {
    YAML::Node r = shipped();
    r["objects"][0]["shape"] = "mesh";
    const std::string e = errorOf(r);
    EXPECT_NE(e.find("objects.0.shape"), std::string::npos) << e;
  }
  {
    YAML::Node r = shipped();
    r["contact_points"]["links"].push_back("f9_link2");
    const std::string e = errorOf(r);
    EXPECT_NE(e.find("contact_points.links: no link 'f9_link2'"), std::string::npos) << e;
  }
  {
    YAML::Node r = shipped();
    r["grasp"]["auto_grasp"]["breakaway_torqe_Nm"] = 1;
    const std::string e = errorOf(r);
    EXPECT_NE(e.find("grasp.auto_grasp.breakaway_torqe_Nm"), std::string::npos) << e;
    EXPECT_NE(e.find("breakaway_torque_Nm"), std::string::npos) << e;
  }
  {
    YAML::Node r = shipped();
    r["grasp"]["auto_grasp"]["velocity_deg_per_s"]["f1_j3"] = 10;
    const std::string e = errorOf(r);
    EXPECT_NE(e.find("grasp.auto_grasp.velocity_deg_per_s.f1_j3"), std::string::npos) << e;
  }
  {
    // file:line: key, on the shipped file's text
    int line = 0;
    const std::string e =
        errorOfText(shippedTextWith("    breakaway_torque_Nm: 0.4", "    breakaway_torqe_Nm: 0.4", &line));
    EXPECT_NE(e.find("barrett_grasp_cylinder.yaml:" + std::to_string(line) +
                     ": grasp.auto_grasp.breakaway_torqe_Nm: unknown key; did you mean 'breakaway_torque_Nm'"),
              std::string::npos)
        << e;
  }
}

TEST(GraspKind, SharedSectionsTheKindDoesNotUseAreRefusedNamingTheKind) {
  {
    int line = 0;
    const std::string e = errorOfText(shippedTextWith("integrator:\n", "controller:\n  kind: none\nintegrator:\n", &line));
    EXPECT_NE(e.find("barrett_grasp_cylinder.yaml:" + std::to_string(line) + ": controller: not used by kind 'grasp'"),
              std::string::npos)
        << e;
  }
  {
    YAML::Node r = shipped();
    YAML::Node c;
    c["name"] = "tip";
    c["link"] = "f1_link3";
    c["point_mm"] = std::vector<double>{0, 0, 0};
    r["contacts"].push_back(c);
    const std::string e = errorOf(r);
    EXPECT_NE(e.find("contacts: not used by kind 'grasp'"), std::string::npos) << e;
  }
  {
    YAML::Node r = shipped();
    r.remove("grasp");
    const std::string e = errorOf(r);
    EXPECT_NE(e.find("grasp: required section for kind 'grasp'"), std::string::npos) << e;
  }
}

// Regression: the grasp program dropped hand.limit_stiffness and refused
// hand.coupled. The shared hand section now reaches the grasp's model: uncoupled,
// the distal joints are motors of their own (their qref columns appear) and the
// stop stiffness is the configured one.
TEST(GraspKind, TheSharedHandSectionIsHonoured) {
  YAML::Node root = shipped();
  root["hand"]["coupled"] = false;
  root["hand"]["limit_stiffness_Nm_per_rad"] = 5;
  root["grasp"]["auto_grasp"]["breakaway"] = YAML::Node(YAML::NodeType::Sequence);  // no clutch without a coupling
  root["duration_s"] = 0.05;
  const std::string out = tempDir("hand_section");
  const RunOutcome oc = runExperiment(parseConfig(root, kConfig), out);
  ASSERT_TRUE(oc.ok) << oc.reason;
  const std::string header = test::slurp(out + "/trajectory.csv").substr(0, test::slurp(out + "/trajectory.csv").find('\n'));
  for (const char* col : {"f1_j3_qref_rad", "f2_j3_qref_rad", "f3_j3_qref_rad", "f2_spread_qref_rad"})
    EXPECT_NE(header.find(col), std::string::npos) << col;
  const json meta = readJson(out + "/meta.json");
  EXPECT_EQ(meta["config"]["hand"]["coupled"], false);
  EXPECT_EQ(meta["config"]["hand"]["limit_stiffness_Nm_per_rad"], 5);
  // coupled (the shipped config): the followers are not motors
  const std::string out_c = tempDir("hand_coupled");
  YAML::Node coupled = shipped();
  coupled["duration_s"] = 0.05;
  ASSERT_TRUE(runExperiment(parseConfig(coupled, kConfig), out_c).ok);
  const std::string hc = test::slurp(out_c + "/trajectory.csv");
  EXPECT_EQ(hc.substr(0, hc.find('\n')).find("f1_j3_qref_rad"), std::string::npos);
}

TEST(GraspKind, RunsThroughHandsimRun) {
  const std::string out = tempDir("cli");
  const test::CliResult r = test::runCli("run " + kConfig + " --out " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* f : kGraspFiles) EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  const json meta = readJson(out + "/meta.json");
  EXPECT_EQ(meta["kind"], "grasp");
  EXPECT_EQ(meta["status"], "ok");
  EXPECT_EQ(meta["metrics"]["force_closure"], 1);
}

TEST(GraspKind, ConfigYamlAndMetaJsonOfARunReproduceIt) {
  // the resolved config (DIR/config.yaml, meta.json's "config") is valid input
  // with absolute paths: run again from elsewhere, the files are byte for byte the same
  const std::string a = tempDir("rt_a"), b = tempDir("rt_b"), c = tempDir("rt_c");
  const RunOutcome ref_run = runExperiment(loadConfig(kConfig), a);
  ASSERT_TRUE(ref_run.ok) << ref_run.reason;
  test::expectRunReproducedByItsRecord(ref_run, a, b, c, {"trajectory.csv", "grasp.csv", "contacts.csv", "quality.json"});
}

}  // namespace
}  // namespace handsim

namespace handsim {
namespace {

// The same 70 x 50 x 120 mm box as `shape: box` and as `shape: mesh` from a file
// whose origin is a corner (centre of mass at (35, 25, 60) mm in O): placed so
// both occupy the same space, the grasps must agree, which holds only if the
// kind takes torques about the true COG (not about O). The fingers close on
// the 50 mm sides: a force-closure grasp (ε ≈ 0.24).
constexpr double kSameGraspEpsilonTol = 1e-6;
constexpr double kGraspWallTimeLimit_s = 30;

YAML::Node boxObjectConfig(bool as_mesh) {
  YAML::Node root = shipped();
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
  YAML::Node objects(YAML::NodeType::Sequence);
  objects.push_back(o);
  root["objects"] = objects;
  root["duration_s"] = 1.5;  // contact at ~0.7 s; the whole run takes ~0.2 s of wall time
  return root;
}

TEST(GraspKind, BoxAndTheSameBoxAsAnOffsetMeshGiveTheSameGrasp) {
  const std::string box_dir = tempDir("box"), mesh_dir = tempDir("box_mesh");
  const RunOutcome box = run(boxObjectConfig(false), box_dir);
  const RunOutcome mesh = run(boxObjectConfig(true), mesh_dir);
  ASSERT_TRUE(box.ok) << box.reason;
  ASSERT_TRUE(mesh.ok) << mesh.reason;
  EXPECT_LT(box.wall_time_s, kGraspWallTimeLimit_s);
  EXPECT_LT(mesh.wall_time_s, kGraspWallTimeLimit_s);
  const json qb = readJson(box_dir + "/quality.json");
  const json qm = readJson(mesh_dir + "/quality.json");
  ASSERT_GT(qb["contacts"].size(), 0u);
  EXPECT_EQ(qm["contacts"].size(), qb["contacts"].size());
  EXPECT_EQ(mesh.metric("num_contacts"), box.metric("num_contacts"));
  EXPECT_TRUE(qb["force_closure"].get<bool>()) << qb["degenerate_reason"];
  EXPECT_EQ(box.metric("force_closure"), 1);
  EXPECT_EQ(mesh.metric("force_closure"), box.metric("force_closure"));
  EXPECT_NEAR(mesh.metric("epsilon"), box.metric("epsilon"), kSameGraspEpsilonTol);
  EXPECT_NEAR(mesh.metric("volume"), box.metric("volume"), kSameGraspEpsilonTol);
  // quality.json reports the mesh's COG in O (m) and the same torque scale rho
  const double cog_mm[3] = {35, 25, 60};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(qm["cog_O_m"][i].get<double>(), cog_mm[i] * 1e-3, 1e-12);
  EXPECT_NEAR(qm["max_radius_m"].get<double>(), qb["max_radius_m"].get<double>(), 1e-12);
}

// Each sample's contacts (contacts.csv) and their full-hull quality.
struct SampleGws {
  Wrench6Set wrenches;
  GwsResult full;            // Qhull ("Qt")
  double plane_error = 0;    // max over points of a_k . w + b_k: Qhull's merged facets are this far off
};
std::map<std::string, SampleGws> exactSampleQuality(const std::string& out) {
  const json q = readJson(out + "/quality.json");
  const Eigen::Vector3d cog(q["cog_O_m"][0], q["cog_O_m"][1], q["cog_O_m"][2]);
  const auto c = readCsv(out + "/contacts.csv");
  std::map<std::string, std::vector<GraspContact>> by_time;
  for (size_t i = 0; i < c.at("time_s").size(); ++i) {
    GraspContact k;
    k.p_O = Eigen::Vector3d(std::stod(c.at("px_O_m")[i]), std::stod(c.at("py_O_m")[i]), std::stod(c.at("pz_O_m")[i]));
    k.n_O = Eigen::Vector3d(std::stod(c.at("nx_O")[i]), std::stod(c.at("ny_O")[i]), std::stod(c.at("nz_O")[i]));
    k.mu = std::stod(c.at("mu")[i]);
    by_time[c.at("time_s")[i]].push_back(k);
  }
  std::map<std::string, SampleGws> exact;
  for (const auto& [t, cs] : by_time) {
    SampleGws g;
    g.wrenches = graspEdgeWrenches(cs, cog, q["max_radius_m"], q["cone_edges"]);
    const GraspWrenchSpace gws = computeGwsFromWrenches(g.wrenches);
    g.full = gws.quality;
    if (gws.facet_offsets.size() > 0)
      g.plane_error = std::max(0.0, ((gws.facet_normals.transpose() * g.wrenches).colwise() + gws.facet_offsets).maxCoeff());
    exact[t] = g;
  }
  return exact;
}

TEST(GraspKind, SampleQualityIsTheFullHullsAndReusedOnlyWithinTolerance) {
  // tolerance 0 (default): every sample's eps is its contacts' full-hull eps; volume NaN (not sampled)
  const std::string a = tempDir("quality_exact");
  ASSERT_TRUE(run(shipped(), a).ok);
  const std::map<std::string, SampleGws> exact = exactSampleQuality(a);
  const auto ga = readCsv(a + "/grasp.csv");
  constexpr double kSupportTol = 1e-13;  // O(1) wrenches, a plane through 6 of them
  int compared = 0;
  for (size_t i = 0; i < ga.at("time_s").size(); ++i) {
    const auto it = exact.find(ga.at("time_s")[i]);
    if (it == exact.end()) continue;
    const SampleGws& g = it->second;
    const double eps = std::stod(ga.at("epsilon")[i]);
    EXPECT_EQ(std::stod(ga.at("force_closure")[i]) != 0, g.full.force_closure);
    EXPECT_EQ(ga.at("volume")[i], "nan");
    ++compared;
    if (!g.full.force_closure) continue;
    // the worst direction's plane supports every wrench at distance eps (so eps >= the true
    // value), and Qhull's value agrees within its own planes' error
    Wrench6 w;
    for (int k = 0; k < 6; ++k) w[k] = std::stod(ga.at(std::string("worst_") + "fffttt"[k] + "xyzxyz"[k])[i]);
    EXPECT_NEAR((w.transpose() * g.wrenches).maxCoeff(), eps, kSupportTol) << ga.at("time_s")[i];
    EXPECT_NEAR(eps, g.full.epsilon, g.plane_error + kSupportTol) << ga.at("time_s")[i];
  }
  EXPECT_GT(compared, 50);
  // tolerance 1e-3 with the volume sampled: |eps - exact| <= 1e-3, fewer hulls, exact volume where recomputed
  YAML::Node root = shipped();
  root["grasp"]["quality_tolerance"] = 1e-3;
  root["grasp"]["sample_volume"] = true;
  const std::string b = tempDir("quality_tolerance");
  ASSERT_TRUE(run(root, b).ok);
  const auto gb = readCsv(b + "/grasp.csv");
  for (size_t i = 0; i < gb.at("time_s").size(); ++i) {
    const auto it = exact.find(gb.at("time_s")[i]);
    if (it == exact.end()) continue;
    EXPECT_LE(std::abs(std::stod(gb.at("epsilon")[i]) - it->second.full.epsilon), 1e-3) << gb.at("time_s")[i];
    if (gb.at("quality_recomputed")[i] != "1") continue;
    EXPECT_NEAR(std::stod(gb.at("volume")[i]), it->second.full.volume, 1e-12 * it->second.full.volume);
  }
  const long evals_a = readJson(a + "/meta.json")["quality_evaluations"], evals_b = readJson(b + "/meta.json")["quality_evaluations"];
  EXPECT_LT(evals_b, evals_a / 3);
  std::printf("GWS evaluations: %ld at tolerance 0, %ld at 1e-3\n", evals_a, evals_b);
}

}  // namespace
}  // namespace handsim

namespace handsim {
namespace {

// grasp.validate on the BarrettHand mug grasp: six continuations from the closed grasp,
// one row each in validation.csv; the metrics are those rows' summary (all six strict
// passes <=> success), the run is deterministic, and a fixed object without a mass is a
// config error naming objects.0.mass_kg. (The physics of the test: grasp_validation_test.)
TEST(GraspKind, ValidateReleasesTheObjectAndPushesItSixWays) {
  YAML::Node root = shipped();
  root["objects"][0]["mass_kg"] = 0.3;
  root["grasp"]["validate"]["hold_s"] = 0.3;
  const std::string a = tempDir("validate_a"), b = tempDir("validate_b");
  const RunOutcome ra = run(root, a);
  ASSERT_TRUE(ra.ok) << ra.reason;
  const auto rows = test::csvRows(a + "/validation.csv");
  ASSERT_EQ(rows.size(), 6u);
  int strict = 0, bench = 0;
  double max_mm = 0;
  for (const auto& r : rows) {
    strict += std::stoi(r.at("pass_strict"));
    bench += std::stoi(r.at("pass_bench"));
    max_mm = std::max(max_mm, std::stod(r.at("max_displacement_mm")));
    EXPECT_GT(std::stoi(r.at("contacts_at_end")), 0) << r.at("direction");  // the mug stays in the hand
  }
  const json meta = readJson(a + "/meta.json");
  EXPECT_EQ(meta["metrics"]["directions_passed"].get<int>(), strict);
  EXPECT_EQ(meta["metrics"]["directions_passed_bench"].get<int>(), bench);
  EXPECT_EQ(meta["metrics"]["success"].get<int>(), strict == 6 ? 1 : 0);
  EXPECT_DOUBLE_EQ(meta["metrics"]["max_displacement_mm"].get<double>(), max_mm);
  EXPECT_GT(meta["metrics"]["initial_penetration_mm"].get<double>(), 0);
  EXPECT_LT(meta["metrics"]["initial_penetration_mm"].get<double>(), 1.0);  // the field's 1 mm
  const RunOutcome rb = run(root, b);
  ASSERT_TRUE(rb.ok);
  EXPECT_EQ(test::slurp(a + "/validation.csv"), test::slurp(b + "/validation.csv"));
  YAML::Node massless = shipped();
  massless["grasp"]["validate"] = YAML::Node(YAML::NodeType::Map);
  EXPECT_NE(errorOf(massless).find("objects.0.mass_kg"), std::string::npos) << errorOf(massless);
}

}  // namespace
}  // namespace handsim

namespace handsim {
namespace {

// grasp.tactile on the BarrettHand mug grasp: a pad on every link's +z face (where the
// contact spheres are). At every sample the pads' total normal force equals the sum of
// the contacts' normal forces in contacts.csv (written independently, from the contact
// reports), each pad's equals its taxels' sum in tactile.csv, and the grasp is unchanged.
TEST(GraspKind, TactilePadsReadTheContactForces) {
  YAML::Node root = shipped();
  root["grasp"]["tactile"]["pitch_mm"] = 4;
  const std::string dir = tempDir("tactile"), plain = tempDir("tactile_plain");
  ASSERT_TRUE(run(root, dir).ok);
  ASSERT_TRUE(run(shipped(), plain).ok);
  EXPECT_EQ(test::slurp(dir + "/grasp.csv"), test::slurp(plain + "/grasp.csv"));
  std::map<std::string, double> contacts_fn, taxels_fn;  // by time
  std::map<std::pair<std::string, std::string>, double> pad_taxels;  // (time, pad)
  for (const auto& r : test::csvRows(dir + "/contacts.csv")) contacts_fn[r.at("time_s")] += std::stod(r.at("fn_N"));
  for (const auto& r : test::csvRows(dir + "/tactile.csv")) {
    taxels_fn[r.at("time_s")] += std::stod(r.at("fn_N"));
    pad_taxels[{r.at("time_s"), r.at("pad")}] += std::stod(r.at("fn_N"));
  }
  int touching = 0;
  for (const auto& row : test::csvRows(dir + "/trajectory.csv")) {
    double pads = 0;
    for (const auto& [col, v] : row)
      if (col.size() > 5 && col.compare(col.size() - 5, 5, "_fn_N") == 0 && col.find("/") != std::string::npos) {
        const double f = std::stod(v);
        pads += f;
        const std::string pad = col.substr(0, col.size() - 5);
        auto it = pad_taxels.find({row.at("time_s"), pad});
        EXPECT_NEAR(f, it == pad_taxels.end() ? 0.0 : it->second, 1e-9 * (1 + f)) << pad << " at " << row.at("time_s");
      }
    const double expect = contacts_fn.count(row.at("time_s")) ? contacts_fn[row.at("time_s")] : 0.0;
    EXPECT_NEAR(pads, expect, 1e-9 * (1 + expect)) << "t = " << row.at("time_s");
    touching += expect > 0;
  }
  EXPECT_GT(touching, 50);
}

}  // namespace
}  // namespace handsim
