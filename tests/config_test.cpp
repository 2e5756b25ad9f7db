// Config schema: defaults, units, and errors that name file, line and key.
#include "experiments/config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "contact/convex_mesh.h"

using namespace handsim;

namespace {

// Each test writes its own file (ctest runs test cases in parallel processes).
struct TempConfig {
  explicit TempConfig(const std::string& text)
      : path(testing::TempDir() + "/" + testing::UnitTest::GetInstance()->current_test_info()->name() +
             ".config_test_tmp.yaml") {
    std::ofstream(path) << text;
  }
  ~TempConfig() { std::remove(path.c_str()); }
  std::string path;
};

std::string errorOf(const std::string& text) {
  TempConfig c(text);
  try {
    loadConfig(c.path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const std::string kHand = "hand:\n  urdf: " + std::string(HANDSIM_SOURCE_DIR) + "/model/hands/planar_finger.urdf\n";

}  // namespace

TEST(Config, DefaultsAndUnits) {
  TempConfig c(kHand + "initial:\n  q_deg: {j1: 90}\ncontroller:\n  targets_deg: {j2: 45}\n");
  const Config cart =
      parseConfig(YAML::Load(kHand + "controller:\n  kind: ik_cartesian\n  target_mm: {link: tip, xyz: [10, 20, 30]}\n"), c.path);
  EXPECT_DOUBLE_EQ(cart.controller.target->xyz_m[2], 0.030);
  const Config cfg = loadConfig(c.path);
  EXPECT_NE(cfg.hand.urdf.find("model/hands/planar_finger.urdf"), std::string::npos);
  EXPECT_TRUE(cfg.hand.coupled);
  EXPECT_DOUBLE_EQ(cfg.initial.q_rad.at("j1"), M_PI / 2);
  EXPECT_DOUBLE_EQ(cfg.controller.targets_rad.at("j2"), M_PI / 4);
  EXPECT_EQ(cfg.integrator.name, "cvode");
  EXPECT_DOUBLE_EQ(cfg.hand.gravity_m_per_s2[2], -9.80665);
  EXPECT_FALSE(cfg.sweep.present);
  // the resolved config (with defaults) round-trips to JSON
  EXPECT_NE(configToJson(cfg).find("\"time_constant_s\": 0.1"), std::string::npos);
}

TEST(Config, UnknownKeyNamesLineAndNearestKey) {
  const std::string msg = errorOf(kHand + "controller:\n  kind: joint_ct\n  omega_n_rad_per_sec: 20\n");
  EXPECT_NE(msg.find(".config_test_tmp.yaml:5:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("controller.omega_n_rad_per_sec"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'omega_n_rad_per_s'"), std::string::npos) << msg;
  const std::string top = errorOf(kHand + "duraton_s: 2\n");
  EXPECT_NE(top.find("did you mean 'duration_s'"), std::string::npos) << top;
}

TEST(Config, WrongTypeAndUnitNameTheKey) {
  const std::string msg = errorOf(kHand + "duration_s: two\n");
  EXPECT_NE(msg.find("duration_s"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected a number"), std::string::npos) << msg;
  const std::string vec = errorOf(kHand + "hand2: 1\n");
  EXPECT_NE(vec.find("did you mean 'hand'"), std::string::npos) << vec;
  const std::string list = errorOf(kHand + "controller:\n  target_mm: {link: tip, xyz: [1, 2]}\n");
  EXPECT_NE(list.find("controller.target_mm.xyz"), std::string::npos) << list;
  // degrees where radians were meant is caught by the unit suffix: q_rad is not a key
  const std::string unit = errorOf(kHand + "initial:\n  q_rad: {j1: 1}\n");
  EXPECT_NE(unit.find("did you mean 'q_deg'"), std::string::npos) << unit;
  const std::string kind = errorOf(kHand + "controller:\n  kind: pid\n");
  EXPECT_NE(kind.find("controller.kind"), std::string::npos) << kind;
  EXPECT_NE(kind.find("joint_ct"), std::string::npos) << kind;
}

TEST(Config, MissingFilesAreResolvedAgainstTheConfigFolder) {
  const std::string msg = errorOf("hand:\n  urdf: no_such_hand.urdf\n");
  EXPECT_NE(msg.find("hand.urdf"), std::string::npos) << msg;
  EXPECT_NE(msg.find(testing::TempDir()), std::string::npos) << msg;  // resolved against the config's folder
  EXPECT_NE(msg.find("no_such_hand.urdf"), std::string::npos) << msg;
  try {
    loadConfig("/no/such/config.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/config.yaml"), std::string::npos);
  }
}

TEST(Config, BadContactInputIsRejected) {
  const std::string neg = errorOf(kHand +
                                  "objects:\n  - name: wall\n    shape: half_space\n    stiffness_N_per_m: -5\n"
                                  "contacts:\n  - link: tip\n");
  EXPECT_NE(neg.find("objects.0.stiffness_N_per_m"), std::string::npos) << neg;
  const std::string damp = errorOf(kHand +
                                   "objects:\n  - name: wall\n    damping_N_s_per_m: -1\ncontacts:\n  - link: tip\n");
  EXPECT_NE(damp.find("objects.0.damping_N_s_per_m"), std::string::npos) << damp;
  const std::string shape = errorOf(kHand + "objects:\n  - name: b\n    shape: torus\ncontacts:\n  - link: tip\n");
  EXPECT_NE(shape.find("objects.0.shape"), std::string::npos) << shape;
  EXPECT_NE(shape.find("'torus'"), std::string::npos) << shape;
  const std::string nopts = errorOf(kHand + "objects:\n  - name: wall\n");
  EXPECT_NE(nopts.find("contacts"), std::string::npos) << nopts;
}

TEST(Config, SweepExpandsValuesRangesAndLogRanges) {
  TempConfig c(kHand +
               "sweep:\n  parameters:\n    - path: objects.0.stiffness_N_per_m\n      log_range: {from: 1.0e3, to: 1.0e7, num: 5}\n"
               "    - path: controller.kp\n      values: [1, 2]\n    - path: duration_s\n      range: {from: 1, to: 2, num: 3}\n");
  const Config cfg = loadConfig(c.path);
  ASSERT_TRUE(cfg.sweep.present);
  ASSERT_EQ(cfg.sweep.parameters.size(), 3u);
  EXPECT_EQ(cfg.sweep.parameters[0].size(), 5u);
  EXPECT_EQ(cfg.sweep.parameters[0].value(2), "100000");  // exact at powers of ten
  EXPECT_EQ(cfg.sweep.parameters[0].value(4), "10000000");
  EXPECT_EQ(cfg.sweep.parameters[2].value(1), "1.5");
  EXPECT_EQ(cfg.sweep.parameters[1].value(1), "2");
  const std::string zip = errorOf(kHand +
                                  "sweep:\n  mode: zip\n  parameters:\n    - path: a\n      values: [1, 2]\n"
                                  "    - path: b\n      values: [1]\n");
  EXPECT_NE(zip.find("zip"), std::string::npos) << zip;
}

TEST(Config, SetPathOverridesNestedValues) {
  YAML::Node root = YAML::Load("a:\n  b: [ {c: 1}, {c: 2} ]\n");
  setConfigPath(root, "a.b.1.c", YAML::Node("7"));
  EXPECT_EQ(root["a"]["b"][1]["c"].as<int>(), 7);
  EXPECT_EQ(root["a"]["b"][0]["c"].as<int>(), 1);
  setConfigPath(root, "x.y", YAML::Node("3"));
  EXPECT_EQ(root["x"]["y"].as<int>(), 3);
  EXPECT_THROW(setConfigPath(root, "a.b.5.c", YAML::Node("1")), ConfigError);
}

TEST(Config, EditDistance) {
  EXPECT_EQ(editDistance("kitten", "sitting"), 3);
  EXPECT_EQ(editDistance("", "abc"), 3);
  EXPECT_EQ(editDistance("same", "same"), 0);
}

TEST(Config, AbsurdSampleCountIsRefusedWithTheEstimatedSize) {
  // 1e12 samples: refused at parse time, so nothing is written (see experiments_run_test)
  const std::string e = errorOf(kHand + "duration_s: 1000\nsample_interval_s: 1.0e-9\n");
  EXPECT_NE(e.find("sample_interval_s"), std::string::npos) << e;
  EXPECT_NE(e.find("1e+12 samples"), std::string::npos) << e;
  EXPECT_NE(e.find("GB"), std::string::npos) << e;
  // just under the limit is accepted
  EXPECT_EQ(errorOf(kHand + "duration_s: 1\nsample_interval_s: 1.0e-6\n"), "");
}

TEST(Config, MeshObjectLoadsItsHullRelativeToTheConfig) {
  // mesh_file relative to the config's folder; mesh_scale_to_m defaults to 0.001 (file in mm)
  const std::string mesh = std::string(HANDSIM_TEST_DATA_DIR) + "/meshes/box_20x30x40.obj";
  const std::string rel = std::filesystem::relative(mesh, testing::TempDir()).string();
  TempConfig c(kHand + "objects:\n  - name: block\n    shape: mesh\n    mesh_file: " + rel +
               "\n    position_mm: [80, 0, 0]\ncontacts:\n  - link: tip\n");
  const Config cfg = loadConfig(c.path);
  ASSERT_EQ(cfg.objects.size(), 1u);
  const ObjectConfig& o = cfg.objects[0];
  EXPECT_EQ(o.shape, "mesh");
  EXPECT_DOUBLE_EQ(o.mesh_scale_to_m, 1e-3);
  EXPECT_EQ(std::filesystem::path(o.mesh_file), std::filesystem::weakly_canonical(mesh));
  ASSERT_TRUE(o.mesh);
  EXPECT_EQ(o.mesh->normals_O.size(), 6u);
  EXPECT_NEAR(o.mesh->volume_m3, 0.02 * 0.03 * 0.04, 1e-18);  // 24 cm³
  EXPECT_NE(configToJson(cfg).find("\"mesh_file\""), std::string::npos);
}

TEST(Config, BadMeshObjectNamesTheKeyAndLine) {
  const std::string dir = std::string(HANDSIM_TEST_DATA_DIR) + "/meshes/";
  const std::string empty =
      errorOf(kHand + "objects:\n  - name: b\n    shape: mesh\n    mesh_file: " + dir + "empty.obj\ncontacts:\n  - link: tip\n");
  EXPECT_NE(empty.find(".config_test_tmp.yaml:6: objects.0.mesh_file: "), std::string::npos) << empty;
  EXPECT_NE(empty.find("empty.obj"), std::string::npos) << empty;
  EXPECT_NE(empty.find("no vertices"), std::string::npos) << empty;
  const std::string bad = errorOf(kHand + "objects:\n  - name: b\n    shape: mesh\n    mesh_file: " + dir +
                                  "bad_line.obj\ncontacts:\n  - link: tip\n");
  EXPECT_NE(bad.find("objects.0.mesh_file: "), std::string::npos) << bad;
  EXPECT_NE(bad.find("bad_line.obj:4:"), std::string::npos) << bad;
  const std::string none = errorOf(kHand + "objects:\n  - name: b\n    shape: mesh\ncontacts:\n  - link: tip\n");
  EXPECT_NE(none.find("objects.0.mesh_file: required"), std::string::npos) << none;
  const std::string missing =
      errorOf(kHand + "objects:\n  - name: b\n    shape: mesh\n    mesh_file: nope.stl\ncontacts:\n  - link: tip\n");
  EXPECT_NE(missing.find("objects.0.mesh_file: file not found"), std::string::npos) << missing;
  const std::string scale = errorOf(kHand + "objects:\n  - name: b\n    shape: mesh\n    mesh_file: " + dir +
                                    "box_20x30x40.obj\n    mesh_scale_to_m: 0\ncontacts:\n  - link: tip\n");
  EXPECT_NE(scale.find("objects.0.mesh_scale_to_m: must be > 0"), std::string::npos) << scale;
  const std::string typo = errorOf(kHand + "objects:\n  - name: b\n    shape: mesh\n    mesh_flie: x.obj\ncontacts:\n  - link: tip\n");
  EXPECT_NE(typo.find("did you mean 'mesh_file'"), std::string::npos) << typo;
}

// Regression: jacobian_transpose had no gains of its own (it took N/m from
// the joint kp in 1/s²), and task-space kinds silently used the first joint's gain.
TEST(Config, TaskSpaceKindsTakeTheirOwnPerAxisGainsAndRefuseJointGains) {
  const std::string tip = "  target_mm: {link: tip, xyz: [60, 0, 40]}\n";
  const std::string jt = errorOf(kHand + "controller:\n  kind: jacobian_transpose\n  kp: 400\n  kd: 40\n" + tip);
  EXPECT_NE(jt.find("controller.kp: joint gains"), std::string::npos) << jt;
  EXPECT_NE(jt.find("stiffness_N_per_m / damping_N_s_per_m"), std::string::npos) << jt;
  const std::string ts = errorOf(kHand + "controller:\n  kind: task_space\n  kp: {j1: 400, j2: 100}\n  kd: 40\n" + tip);
  EXPECT_NE(ts.find("task_kp_per_s2 / task_kd_per_s"), std::string::npos) << ts;
  const std::string wrong = errorOf(kHand + "controller:\n  kind: joint_ct\n  stiffness_N_per_m: 100\n");
  EXPECT_NE(wrong.find("controller.stiffness_N_per_m: only for kinds 'jacobian_transpose' and 'impedance'"), std::string::npos) << wrong;
  TempConfig c(kHand + "controller:\n  kind: jacobian_transpose\n  stiffness_N_per_m: [300, 500]\n  damping_N_s_per_m: 5\n" + tip);
  const Config cfg = loadConfig(c.path);
  EXPECT_EQ(cfg.controller.stiffness_N_per_m, (std::vector<double>{300, 500}));
  EXPECT_EQ(cfg.controller.damping_N_s_per_m, (std::vector<double>{5}));
}

// One default contact law for every kind: linear_clamped (a spring-damper that
// never pulls; the paper's configs say `law: linear` to reproduce eq. 11 as printed).
TEST(Config, DefaultContactLawIsClampedAndRecorded) {
  TempConfig c(kHand);
  const Config cfg = loadConfig(c.path);
  EXPECT_EQ(cfg.contact_model.law, "linear_clamped");
  EXPECT_NE(configToJson(cfg).find("\"law\": \"linear_clamped\""), std::string::npos);
}

// Declare once: the record is itself a valid config and parses to the same values, bit for bit.
TEST(Config, ResolvedRecordReparsesToTheSameConfig) {
  TempConfig c(kHand + "initial:\n  q_deg: {j1: 33.3}\ncontroller:\n  omega_n_rad_per_s: 17.1\n  targets_deg: {j1: 12.7}\n"
               "objects:\n  - {name: w, position_mm: [61.7, 0, 0], normal: [-1, 0, 0]}\ncontacts:\n  - {link: tip}\n");
  const Config a = loadConfig(c.path);
  const Config b = parseConfig(YAML::Load(configToYaml(a)), c.path);
  EXPECT_EQ(configToYaml(a), configToYaml(b));
  EXPECT_EQ(a.initial.q_rad.at("j1"), b.initial.q_rad.at("j1"));
  EXPECT_EQ(a.controller.targets_rad.at("j1"), b.controller.targets_rad.at("j1"));
  EXPECT_EQ(a.objects[0].position_m[0], b.objects[0].position_m[0]);
  EXPECT_EQ(b.contacts[0].name, "tip");
}

TEST(Config, UnknownKindListsTheKinds) {
  const std::string msg = errorOf("kind: grip\n" + kHand);
  EXPECT_NE(msg.find("kind: 'grip' is not one of: trajectory, grasp, teleop, tendon"), std::string::npos) << msg;
  const std::string own = errorOf(kHand + "grasp:\n  cone_edges: 8\n");
  EXPECT_NE(own.find("grasp: not used by kind 'trajectory'"), std::string::npos) << own;
}

// A controller key the controller kind does not use is refused, never ignored.
TEST(Config, ControllerKeysOfAnotherControllerKindAreRefused) {
  const std::string t = errorOf(kHand + "controller:\n  kind: task_space\n  targets_deg: {j1: 10}\n");
  EXPECT_NE(t.find("controller.targets_deg: joint targets are for kind 'joint_ct'"), std::string::npos) << t;
  const std::string m = errorOf(kHand + "controller:\n  kind: joint_ct\n  target_mm: {link: tip, xyz: [1, 2, 3]}\n");
  EXPECT_NE(m.find("controller.target_mm: a fingertip target is for the Cartesian kinds"), std::string::npos) << m;
  const std::string n = errorOf(kHand + "controller:\n  kind: none\n  omega_n_rad_per_s: 20\n");
  EXPECT_NE(n.find("controller.omega_n_rad_per_s: not used by controller kind 'none'"), std::string::npos) << n;
}

// Regression (fuzz_config): a YAML complex key (`? [a, b]`, a mapping or a list as
// a key) escaped yaml-cpp's bad-conversion exception through the config reader
// (std::terminate in a fuzzer, exit 1 without file:line in the CLI). Now a ConfigError.
TEST(Config, ComplexYamlKeysAreRefusedWithFileAndLine) {
  for (const std::string& text : {kHand + "? [a, b]\n: 1\n", kHand + "initial:\n  q_deg: {? [j1]: 1}\n",
                                  kHand + "controller:\n  ? {kind: none}\n  : 2\n"}) {
    const std::string msg = errorOf(text);
    EXPECT_NE(msg.find("a key must be a plain name"), std::string::npos) << text << " -> " << msg;
    EXPECT_NE(msg.find("config_test_tmp.yaml:"), std::string::npos) << msg;
  }
}

// contact_model.hand_hand: absent is off and records nothing (shipped outputs unchanged);
// present, its defaults are recorded; an incomplete exclude pair names its key.
TEST(Config, HandHandContactIsOptInAndChecked) {
  {
    TempConfig c(kHand);
    const Config cfg = loadConfig(c.path);
    EXPECT_FALSE(cfg.contact_model.hand_hand.has_value());
    EXPECT_EQ(configToJson(cfg).find("hand_hand"), std::string::npos);
  }
  {
    TempConfig c(kHand + "contact_model:\n  hand_hand: {exclude: [{link1: a, link2: b}]}\n");
    const Config cfg = loadConfig(c.path);
    ASSERT_TRUE(cfg.contact_model.hand_hand.has_value());
    EXPECT_TRUE(cfg.contact_model.hand_hand->enabled);
    EXPECT_EQ(cfg.contact_model.hand_hand->min_joints_apart, 2);
    ASSERT_EQ(cfg.contact_model.hand_hand->exclude.size(), 1u);
    EXPECT_EQ(cfg.contact_model.hand_hand->exclude[0].link2, "b");
    EXPECT_NE(configToJson(cfg).find("\"stiffness_N_per_m\": 100000"), std::string::npos) << configToJson(cfg);
  }
  const std::string half = errorOf(kHand + "contact_model:\n  hand_hand:\n    exclude:\n      - {link1: a}\n");
  EXPECT_NE(half.find("contact_model.hand_hand.exclude.0"), std::string::npos) << half;
  const std::string apart = errorOf(kHand + "contact_model:\n  hand_hand: {min_joints_apart: 0}\n");
  EXPECT_NE(apart.find("contact_model.hand_hand.min_joints_apart"), std::string::npos) << apart;
}

// Every shipped config parses, its kind's sections included (a regression: a section a
// kind does not take, added to leap_plan_mug.yaml, was caught only by running it).
TEST(Config, EveryShippedConfigLoads) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(HANDSIM_SOURCE_DIR) + "/experiments/configs")) {
    if (e.path().extension() != ".yaml") continue;
    ++n;
    try {
      loadConfig(e.path().string());
    } catch (const std::exception& ex) {
      ADD_FAILURE() << e.path().filename() << ": " << ex.what();
    }
  }
  EXPECT_GE(n, 20);
}
