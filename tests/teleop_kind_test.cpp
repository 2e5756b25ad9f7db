// `handsim teleop` (experiments/teleop_driver.h): the shipped example replays
// (shortened), its columns are present, the reached fingertips track the mapped
// targets, out-of-range human frames are flagged (never NaN), and bad config
// keys or recordings give file:line:key errors.
#include "experiments/teleop_driver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "contact/convex_mesh.h"
#include "experiments_test_util.h"

namespace fs = std::filesystem;

namespace handsim {
namespace {

const std::string kConfig = std::string(HANDSIM_SOURCE_DIR) + "/experiments/configs/teleop_example.yaml";

// Tracking bound, derived from the error dynamics. The controller's model is the
// plant and nothing saturates, so each actuated DOF obeys ë + Kd ė + Kp e = 0
// (control/computed_torque.h) with e(0) = ė(0) = 0 (the run starts on the
// reference): e ≡ 0 in exact arithmetic, and what remains is CVODE's global
// error. With rtol = 1e-7 (atol 1e-10) over ~10^3 steps we allow 100 × rtol on
// the joints. The fingertip moves at most (l1 + l2 + l3 + finger offset)
// = 0.2 m per radian of any actuated joint (Barrett geometry), so the tip bound
// is 0.2 m/rad × kJointTrackTol.
constexpr double kJointTrackTol_rad = 1e-5;
constexpr double kTipLever_m_per_rad = 0.2;
constexpr double kTipTrackTol_m = kTipLever_m_per_rad * kJointTrackTol_rad;

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int col(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  }
};

Csv readCsv(const std::string& path) {
  Csv c;
  std::ifstream in(path);
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string x;
    std::vector<std::string> f;
    while (std::getline(ss, x, ',')) f.push_back(x);
    if (first) {
      c.header = f;
      first = false;
      continue;
    }
    std::vector<double> r;
    for (const auto& v : f) r.push_back(std::stod(v));
    c.rows.push_back(r);
  }
  return c;
}

std::string tempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("handsim_teleop_test_" + name);
  fs::remove_all(p);
  return p.string();
}

YAML::Node shortened(double duration_s) {
  YAML::Node root = YAML::LoadFile(kConfig);
  root["duration_s"] = duration_s;
  return root;
}

std::string errorOf(const std::string& yaml_text, const std::string& name) {
  const std::string path = (fs::path(HANDSIM_SOURCE_DIR) / "experiments/configs" / (name + ".yaml")).string();
  // parse from text as if the file lived next to the shipped example (relative paths resolve the same)
  try {
    const TeleopConfig c = parseTeleopConfig(YAML::Load(yaml_text), path);
    runTeleop(c, tempDir(name));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(TeleopDriver, ExampleTracksTheMappedTargets) {
  const std::string out = tempDir("example");
  const TeleopConfig cfg = parseTeleopConfig(shortened(2.0), kConfig);
  const TeleopOutcome oc = runTeleop(cfg, out);
  ASSERT_TRUE(oc.ok) << oc.reason;
  EXPECT_NEAR(oc.t_end_s, 2.0, 1e-9);
  EXPECT_LE(oc.max_joint_error_rad, kJointTrackTol_rad);
  EXPECT_LE(oc.max_tip_error_at_frames_m, kTipTrackTol_m);
  ASSERT_TRUE(fs::exists(fs::path(out) / "meta.json"));
  const Csv csv = readCsv((fs::path(out) / "teleop.csv").string());
  for (const char* c : {"time_s", "spread_cmd_rad", "spread_rad", "spread_motor_cmd_rad", "spread_motor_rad"})
    EXPECT_GE(csv.col(c), 0) << c;
  for (const std::string f : {"f1", "f2", "f3"})
    for (const std::string c : {"_proximal_cmd_rad", "_proximal_rad", "_distal_cmd_rad", "_distal_rad", "_motor_cmd_rad",
                                "_motor_rad", "_human_x_H_m", "_target_z_H_m", "_cmd_y_H_m", "_tip_x_H_m",
                                "_feedback_force_N", "_human_out_of_range", "_flagged"})
      EXPECT_GE(csv.col(f + c), 0) << f + c;
  ASSERT_EQ(static_cast<int>(csv.rows.size()), oc.samples);
  // every sample: reached tip vs the reference's FK (the commanded tip), and the coupling θF3 = θF2/3
  double worst_tip = 0, worst_coupling = 0;
  for (const auto& r : csv.rows)
    for (const std::string f : {"f1", "f2", "f3"}) {
      for (const char* x : {"x", "y", "z"})
        worst_tip = std::max(worst_tip, std::abs(r[csv.col(f + "_tip_" + x + "_H_m")] - r[csv.col(f + "_cmd_" + x + "_H_m")]));
      worst_coupling = std::max(worst_coupling, std::abs(r[csv.col(f + "_distal_rad")] - r[csv.col(f + "_proximal_rad")] / 3));
      EXPECT_TRUE(std::isfinite(r[csv.col(f + "_feedback_force_N")]));
    }
  EXPECT_LE(worst_tip, kTipTrackTol_m);
  EXPECT_LE(worst_coupling, 1e-8);
  // the hand closes: F1's proximal joint moves by more than 30° over the first 2 s
  double qmax = 0;
  for (const auto& r : csv.rows) qmax = std::max(qmax, r[csv.col("f1_proximal_rad")]);
  EXPECT_GT(qmax, 30 * M_PI / 180);
  // the figures script reads this folder
  const std::string cmd = "/usr/bin/python3 " + std::string(HANDSIM_SOURCE_DIR) + "/plots/teleop_figures.py " + out + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  EXPECT_TRUE(fs::exists(fs::path(out) / "teleop_paths.png"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "teleop_joints.png"));
}

TEST(TeleopDriver, ObjectStopsTheFingersAndFeedsBackForce) {
  // a fixed sphere (r = 30 mm) above the palm, in the way of the closing fingertips
  YAML::Node root = shortened(2.0);
  root["object"]["shape"] = "sphere";
  root["object"]["position_mm"] = std::vector<double>{0, 0, 110};
  root["object"]["radius_mm"] = 30;
  root["object"]["contact_links"] = std::vector<std::string>{"f1_link3", "f2_link3", "f3_link3"};
  const std::string out = tempDir("object");
  const TeleopOutcome oc = runTeleop(parseTeleopConfig(root, kConfig), out);
  ASSERT_TRUE(oc.ok) << oc.reason;
  const Csv csv = readCsv((fs::path(out) / "teleop.csv").string());
  double lag = 0;
  for (const auto& r : csv.rows) {
    lag = std::max(lag, r[csv.col("f1_proximal_cmd_rad")] - r[csv.col("f1_proximal_rad")]);
    for (double v : r) ASSERT_TRUE(std::isfinite(v));
  }
  // the sphere holds F1 back by more than 10°, and in the hold phase (t = 2 s, the
  // reference at rest) its distal joint pushes on the sphere: F > 0.3 N, where the
  // free hand's transmission torque only carries the distal link's weight (F < 0 here)
  EXPECT_GT(lag, 10 * M_PI / 180);
  EXPECT_GT(csv.rows.back()[csv.col("f1_feedback_force_N")], 0.3);
}

TEST(TeleopDriver, OutOfRangeFramesAreFlaggedNeverNaN) {
  const std::string dir = tempDir("range_rec");
  fs::create_directories(dir);
  const std::string rec = dir + "/rec.csv";
  {
    std::ofstream o(rec);
    o << "# test recording: frame 1 has the index proximal joint at 130 deg (range 0-115)\ntime_s";
    for (const auto& c : humanFrameColumns()) o << "," << c;
    o << "\n";
    const double index_prox[3] = {10, 130, 20};
    for (int i = 0; i < 3; ++i) {
      o << 0.1 * i;
      for (const auto& c : humanFrameColumns()) o << "," << (c == "index_proximal_deg" ? index_prox[i] : 10.0);
      o << "\n";
    }
  }
  YAML::Node root = YAML::LoadFile(kConfig);
  root["recording"] = rec;
  root["sample_interval_s"] = 0.1;
  root["reference"]["frame_stride"] = 1;
  const std::string out = tempDir("range");
  const TeleopOutcome oc = runTeleop(parseTeleopConfig(root, kConfig), out);
  ASSERT_TRUE(oc.ok) << oc.reason;
  EXPECT_GE(oc.flagged_frames, 1);
  const Csv csv = readCsv((fs::path(out) / "teleop.csv").string());
  ASSERT_EQ(csv.rows.size(), 3u);
  EXPECT_EQ(csv.rows[0][csv.col("f1_human_out_of_range")], 0);
  EXPECT_EQ(csv.rows[1][csv.col("f1_human_out_of_range")], 1);
  EXPECT_EQ(csv.rows[1][csv.col("f1_flagged")], 1);
  EXPECT_EQ(csv.rows[2][csv.col("f1_human_out_of_range")], 0);
  for (const auto& r : csv.rows)
    for (double v : r) EXPECT_TRUE(std::isfinite(v));
  const auto meta = nlohmann::json::parse(test::slurp((fs::path(out) / "meta.json").string()));
  ASSERT_FALSE(meta["flag_messages"].empty());
  EXPECT_NE(meta["flag_messages"][0].get<std::string>().find("index.proximal"), std::string::npos)
      << meta["flag_messages"][0];
}

TEST(TeleopDriver, BadConfigNamesFileLineAndKey) {
  const std::string base =
      "hand:\n  urdf: ../../model/hands/barrett_bh8.urdf\nrecording: ../data/human_grasp_example.csv\n";
  std::string e = errorOf(base + "mapping:\n  projektion: exact\n", "bad_key");
  EXPECT_NE(e.find("bad_key.yaml:5: mapping.projektion: unknown key; did you mean 'projection'"), std::string::npos) << e;
  e = errorOf(base + "mapping:\n  projection: ellipse\n", "bad_projection");
  EXPECT_NE(e.find("bad_projection.yaml:5: mapping.projection"), std::string::npos) << e;
  e = errorOf(base + "controller:\n  omega_n_rad_per_s: -3\n", "bad_gain");
  EXPECT_NE(e.find("bad_gain.yaml:5: controller.omega_n_rad_per_s: must be > 0"), std::string::npos) << e;
  e = errorOf("hand:\n  urdf: ../../model/hands/barrett_bh8.urdf\n", "no_rec");
  EXPECT_NE(e.find("no_rec.yaml:1: recording: required"), std::string::npos) << e;
  e = errorOf("hand:\n  urdf: ../../model/hands/planar_finger.urdf\nrecording: ../data/human_grasp_example.csv\n",
              "planar");
  EXPECT_NE(e.find("hand.urdf: expected the coupled BarrettHand"), std::string::npos) << e;
  e = errorOf("hand:\n  urdf: ../../model/hands/barrett_bh8.urdf\n  coupled: false\nrecording: ../data/human_grasp_example.csv\n",
              "uncoupled");
  EXPECT_NE(e.find("uncoupled.yaml:3: hand.coupled: teleop drives the coupled BarrettHand"), std::string::npos) << e;
}

TEST(TeleopDriver, BadRecordingNamesLineAndColumn) {
  const std::string dir = tempDir("bad_rec");
  fs::create_directories(dir);
  std::ostringstream hdr;
  hdr << "time_s";
  for (const auto& c : humanFrameColumns()) hdr << "," << c;
  std::ostringstream row;
  row << "0";
  for (size_t i = 0; i < humanFrameColumns().size(); ++i) row << "," << (i == 5 ? "abc" : "1");
  test::writeText(dir + "/a.csv", hdr.str() + "\n" + row.str() + "\n");
  try {
    loadHumanRecording(dir + "/a.csv");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("a.csv:2: " + humanFrameColumns()[5] + ": expected a finite number"),
              std::string::npos)
        << e.what();
  }
  test::writeText(dir + "/b.csv", "time_s,thumb_metacarpal_deg\n0,1\n");
  try {
    loadHumanRecording(dir + "/b.csv");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("b.csv:1: thumb_proximal_deg: missing column"), std::string::npos) << e.what();
  }
}

TEST(TeleopDriver, MeshObjectIsParsedByTheSharedObjectParser) {
  // shape: mesh with a file relative to the config; the teleop defaults (Ke 2e4, mu 0.5) stay
  YAML::Node root = YAML::LoadFile(kConfig);
  root["object"]["shape"] = "mesh";
  root["object"]["mesh_file"] = "../data/meshes/box_70x50x120_corner.obj";
  root["object"]["contact_links"] = std::vector<std::string>{"f1_link3"};
  const TeleopConfig cfg = parseTeleopConfig(root, kConfig);
  ASSERT_TRUE(cfg.object);
  EXPECT_EQ(cfg.object->object.shape, "mesh");
  ASSERT_TRUE(cfg.object->object.mesh);
  EXPECT_EQ(cfg.object->object.mesh->vertices_O.size(), 8u);
  EXPECT_DOUBLE_EQ(cfg.object->object.mu, 0.5);
  EXPECT_DOUBLE_EQ(cfg.object->object.stiffness_N_per_m, 2e4);
  EXPECT_EQ(cfg.object->contact_links, std::vector<std::string>{"f1_link3"});
  root["object"]["mesh_file"] = std::string(HANDSIM_TEST_DATA_DIR) + "/meshes/coplanar.obj";
  try {
    parseTeleopConfig(root, kConfig);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("object.mesh_file: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("coplanar"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace handsim
