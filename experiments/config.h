// Experiment configuration: one YAML schema for every kind of experiment
// (`kind: trajectory | grasp | teleop | tendon | plan | pipeline | arm`; the registry
// is experiments/kinds.cpp). The shared sections (hand,
// initial, controller, objects, contacts, contact_points, contact_model,
// integrator, duration_s, sample_interval_s, output, sweep) are parsed here,
// once, with the same keys and defaults for every kind; a kind's own section
// (`grasp:`, `teleop:`, `tendon:`, `plan:`, `pipeline:`, `arm:`) is parsed by the kind
// (experiments/experiment.h). A section a kind does not use is an error naming
// the kind. Degrees and millimetres in the file, SI here. Every error names the
// file, the line and the key; unknown keys suggest the nearest valid one.
// Schema reference: docs/config-reference.md and
// experiments/configs/example_commented.yaml.
#pragma once
#include <yaml-cpp/yaml.h>

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiments/object_config.h"

namespace handsim {

/// Bad config input: the message names file:line and the key.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct HandConfig {
  std::string urdf;                 ///< absolute path (resolved against the config's folder)
  bool coupled = true;              ///< enforce <mimic> couplings
  std::string inertia = "repair";   ///< repair | strict: unphysical URDF inertias (model/urdf_loader.h)
  Vec3d base_xyz_m{0, 0, 0};        ///< palm/base pose in World (config: base_xyz_mm)
  Vec3d base_rpy_rad{0, 0, 0};      ///< (config: base_rpy_deg), URDF roll-pitch-yaw
  Vec3d gravity_m_per_s2{0, 0, -9.80665};
  bool joint_limits = true;         ///< stops at URDF limits
  double limit_stiffness_Nm_per_rad = 1e3;
};

/// A per-joint value: one number for all, or a map joint -> number.
struct PerJoint {
  std::optional<double> all;
  std::map<std::string, double> by_joint;
  bool empty() const { return !all && by_joint.empty(); }
};

struct InitialConfig {
  std::map<std::string, double> q_rad;         ///< config: q_deg, per actuated joint
  std::map<std::string, double> u_rad_per_s;   ///< config: qdot_deg_per_s
  std::map<std::string, double> q_m;           ///< config: q_mm, per actuated prismatic joint
  std::map<std::string, double> u_m_per_s;     ///< config: qdot_mm_per_s
};

struct TargetConfig {
  std::string link;                 ///< the fingertip link
  Vec3d xyz_m{0, 0, 0};             ///< config: xyz (mm), World
};

struct MismatchConfig {
  double mass_scale = 1.0;          ///< controller's masses × this
  double length_scale = 1.0;        ///< controller's joint offsets × this
};

/// impedance: how the controller senses the tip force (config: controller.force_sensor).
struct ForceSensorConfig {
  std::string source = "contact";   ///< contact (the contact model's force) | joint_torque (J⁻ᵀ τ_ext)
  double noise_N = 0;               ///< Gaussian noise std per World component (N)
  double period_s = 1e-3;           ///< a new noise sample every period
  double lag_s = 0;                 ///< first-order lag time constant (0: none)
  long seed = 1;                    ///< noise seed
};

struct ControllerConfig {
  std::string kind = "joint_ct";    ///< joint_ct | ik_cartesian | task_space | jacobian_transpose | impedance | none
  std::optional<double> omega_n_rad_per_s;  ///< with zeta: Kp = ωn², Kd = 2ζωn (joint or task axes)
  double zeta = 1.0;
  PerJoint kp, kd;                  ///< joint gains 1/s², 1/s (joint_ct, ik_cartesian)
  std::vector<double> task_kp_per_s2, task_kd_per_s;  ///< task_space: per task axis (one value: all axes)
  std::vector<double> stiffness_N_per_m, damping_N_s_per_m;  ///< jacobian_transpose, impedance: per task axis
  std::vector<double> inertia_kg;   ///< impedance: M_d per task axis (empty: no inertia shaping)
  std::vector<double> force_gain;   ///< impedance: force-error gain kf per task axis (empty: 0)
  Vec3d tip_force_W_N{0, 0, 0};     ///< impedance: desired force of the tip on the environment (World, N)
  double joint_damping_Nms = 0;     ///< jacobian_transpose: joint damping c
  std::string reference = "exponential";  ///< exponential | step | quintic
  double time_constant_s = 0.1;     ///< exponential T ([Barrett2013] eq. 17)
  double move_time_s = 1.0;         ///< quintic duration
  std::map<std::string, double> targets_rad;  ///< config: targets_deg, per joint
  std::optional<TargetConfig> target;         ///< config: target_mm {link, xyz}
  std::string effort_limit = "none";        ///< none | urdf | values
  PerJoint effort_limit_Nm;
  double null_space_damping_Nms = 0;        ///< task_space, impedance: null-space damping c
  MismatchConfig mismatch;
  ForceSensorConfig force_sensor;           ///< impedance: the tip-force sensor
  std::string force_tracking = "none";      ///< impedance: none | integral | known_stiffness | adaptive
  std::optional<double> environment_stiffness_N_per_m;  ///< known_stiffness: K_e; adaptive: K̂e(0)
  std::optional<double> environment_position_m;         ///< config: environment_position_mm, x_e on the force axis
  double adaptation_rate_per_s = 20;        ///< adaptive: γ
  double adaptation_deadband_m = 1e-6;      ///< adaptive: δ0 (config: adaptation_deadband_mm)
};

/// A link pair that hand-hand contact never tests (`contact_model.hand_hand.exclude`).
struct LinkPairConfig {
  std::string link1, link2;
};

/// Contact between the hand's own links (`contact_model.hand_hand`; absent: off), for
/// links min_joints_apart or more mobilizers apart (contact/hand_hand_contact.h).
struct HandHandConfig {
  bool enabled = true;
  double stiffness_N_per_m = 1e5;   ///< Ke of a hand-on-hand pair
  double damping_N_s_per_m = 0;     ///< Be
  double mu = 0.5;                  ///< Coulomb, static = sliding
  int min_joints_apart = 2;
  std::vector<LinkPairConfig> exclude;
};

/// The contact law shared by all objects and kinds.
struct ContactModelConfig {
  std::string law = "linear_clamped";  ///< linear (eq. 11, may pull) | linear_clamped | hunt_crossley
  double hc_exponent = 1.5;         ///< Hunt-Crossley n
  double hc_c_s_per_m = 0;          ///< Hunt-Crossley c
  bool friction = true;
  double transition_velocity_m_per_s = 1e-3;  ///< regularised Coulomb
  bool broad_phase = true;          ///< cull pairs proved apart (false: brute force, for comparison)
  std::optional<HandHandConfig> hand_hand;
};

/// An explicit contact point (or sphere) on a link (`contacts:` list).
struct ContactPointConfig {
  std::string name;
  std::string link;
  Vec3d point_m{0, 0, 0};           ///< config: point_mm, in the link frame
  double radius_m = 0;              ///< config: radius_mm (0 = point)
};

/// Contact spheres sampled on the links' URDF collision primitives (`contact_points:`).
struct ContactSamplingConfig {
  std::vector<std::string> links;   ///< empty: every link with collision geometry
  double spacing_m = 0.015;         ///< config: spacing_mm
  double sphere_radius_m = 0.001;   ///< config: sphere_radius_mm
  std::vector<std::string> faces{"+z"};  ///< faces (box) or facets by normal axis (mesh hull) that carry spheres; "all"
};

struct IntegratorConfig {
  std::string name = "cvode";       ///< cvode | cpodes | rk-merson
  double accuracy = 1e-6;
  long max_steps = 20000000;        ///< internal steps before the run fails ("more than max_steps")
  double min_step_s = 1e-14;        ///< a step below this is a step-size collapse: the run fails
  double abs_tolerance_scale = 1e-3;  ///< CVODE: atol = accuracy * this, on every state (rad, m, rad/s, m/s, J)
  bool check_accuracy = false;      ///< run again at accuracy / 10 and report the difference (meta.json)
};

/// Most samples one run may write (duration_s / sample_interval_s + 1); above it
/// the config is refused with the estimated trajectory size.
constexpr double kMaxSamplesPerRun = 1e7;

struct OutputConfig {
  bool plots = true;
};

/// One swept parameter: an explicit list, or a (log) range expanded on demand
/// (a million-value range costs nothing until it is run).
struct SweepParameter {
  std::string path;                 ///< dotted path into the config, e.g. objects.0.stiffness_N_per_m
  std::vector<std::string> values;  ///< explicit list (scalars as written)
  bool is_range = false, log = false;
  double from = 0, to = 0;
  size_t num = 0;
  size_t size() const { return is_range ? num : values.size(); }
  /// Value i as text: the list entry, or the range point (17 significant digits: it
  /// round-trips, though not always in the shortest form).
  std::string value(size_t i) const;
};

struct SweepConfig {
  bool present = false;
  std::string mode = "product";     ///< product | zip
  std::vector<SweepParameter> parameters;
};

/// A kind's own section, parsed by the kind (experiments/experiment.h).
struct KindConfig {
  virtual ~KindConfig() = default;
};

class ExperimentKind;

struct Config {
  std::string source;               ///< config file path
  std::string kind = "trajectory";  ///< the experiment kind
  const ExperimentKind* experiment = nullptr;  ///< that kind (experiments/kinds.h registry)
  HandConfig hand;
  InitialConfig initial;
  ControllerConfig controller;
  std::vector<ObjectConfig> objects;
  std::vector<ContactPointConfig> contacts;
  ContactSamplingConfig contact_points;
  ContactModelConfig contact_model;
  IntegratorConfig integrator;
  double duration_s = 1.0;
  double sample_interval_s = 1e-3;
  OutputConfig output;
  SweepConfig sweep;
  std::shared_ptr<const KindConfig> own;  ///< the kind's own section
  YAML::Node record;                ///< the resolved config: every default, absolute paths (valid input)
  YAML::Node input;                 ///< the tree as read (for the file:line of later errors)

  /// The kind's own section as its type (the kind's files only).
  template <class C>
  const C& ownAs() const { return dynamic_cast<const C&>(*own); }
};

/// "source:line: key: what", the line of the deepest element of the dotted
/// `key` found in the input (for errors found after parsing, e.g. against the model).
std::string locatedMessage(const Config& cfg, const std::string& key, const std::string& what);

/// Reads and validates a config file (or a run's meta.json: its "config").
/// Throws ConfigError (file:line: key: ...).
Config loadConfig(const std::string& path);

/// Parses a YAML tree as if read from `source` (relative paths against its folder).
Config parseConfig(const YAML::Node& root, const std::string& source);

/// Reads the YAML tree of a config file. Throws ConfigError.
YAML::Node readConfigYaml(const std::string& path);

/// Sets a dotted path (a.b.0.c) in a YAML tree to a scalar value. Throws ConfigError
/// naming the path when an intermediate element is missing.
void setConfigPath(YAML::Node& root, const std::string& path, const YAML::Node& value);

/// The resolved config (Config::record) as JSON text, for meta.json.
std::string configToJson(const Config& c);

/// The resolved config as YAML text (DIR/config.yaml): `handsim run` on it reproduces the run.
std::string configToYaml(const Config& c);

/// Levenshtein distance, for "did you mean" suggestions.
int editDistance(const std::string& a, const std::string& b);

}  // namespace handsim
