// `handsim teleop CONFIG`: replays a recording of human joint angles on the
// simulated, coupled BarrettHand (issue 7; seed 004; reference README §5).
// Each frame is mapped with mapHumanFrame (model/telemanipulation.h) to Barrett
// joint targets (spread, proximal per finger); every `frame_stride`-th frame
// becomes a via point of a minimum-jerk joint reference (makeJointViaPoints:
// rest-to-rest segments, exact at each via point's time) tracked by the joint
// computed-torque controller (control/computed_torque.h) on the actuated DOFs
// f1_spread, f1_j2, f2_j2, f3_j2, optionally against one fixed object.
// Outputs in DIR: teleop.csv (one row per sample), meta.json last;
// plots/teleop_figures.py draws human vs robot fingertip paths.
// Config schema: experiments/configs/teleop_example.yaml (commented).
#pragma once
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "experiments/config.h"
#include "model/telemanipulation.h"

namespace handsim {

/// The optional object: a fixed solid (experiments/object_config.h: box | sphere |
/// cylinder | mesh; defaults cylinder, Ke 2e4, Be 20, mu 0.5; no name, fixed,
/// mass or material keys) and the contact points that touch it.
struct TeleopObjectConfig {
  ObjectConfig object;
  std::vector<std::string> contact_links;  ///< links whose collision shapes touch it (empty: all)
  double spacing_m = 0.015, sphere_radius_m = 0.001;
};

struct TeleopConfig {
  std::string source;
  HandConfig hand;                          ///< urdf (must be the coupled BarrettHand), base pose, gravity
  std::string human_hand;                   ///< optional human hand YAML (model/human_hand.h schema)
  std::string recording;                    ///< CSV of human joint angles (absolute path)
  PathProjectionMethod projection = PathProjectionMethod::kExactNearest;  ///< mapping.projection: exact | circle
  double force_display_scale = 1.0;         ///< mapping.force_display_scale
  double force_moment_arm_m = 0.055;        ///< mapping.force_moment_arm_mm: distal joint to fingertip (l3)
  int frame_stride = 1;                     ///< reference.frame_stride: every n-th frame is a via point
  double omega_n_rad_per_s = 40, zeta = 1;  ///< controller: Kp = ωn², Kd = 2ζωn on every actuated DOF
  bool torque_limits = false;               ///< controller.torque_limits: saturate at the URDF effort
  std::optional<TeleopObjectConfig> object;
  std::string integrator = "cvode";
  double accuracy = 1e-7;
  double sample_interval_s = 0.02;
  double duration_s = -1;                   ///< < 0: the recording's last frame time
};

/// Reads and validates a teleop config. Throws ConfigError (file:line: key: what).
TeleopConfig loadTeleopConfig(const std::string& path);
TeleopConfig parseTeleopConfig(const YAML::Node& root, const std::string& source);

/// One frame of a recording.
struct HumanRecordingFrame {
  double time_s = 0;
  HumanHandFrame frame;
};

/// Reads a recording CSV: '#' comment lines, a header "time_s," + humanFrameColumns(),
/// then rows in degrees with strictly increasing time. Throws ConfigError naming
/// path:line and the column on a missing column, a non-number or a time that
/// does not increase.
std::vector<HumanRecordingFrame> loadHumanRecording(const std::string& path);

struct TeleopOutcome {
  bool ok = false;
  std::string reason;
  double t_end_s = 0;
  int samples = 0, frames = 0, flagged_frames = 0;
  double max_tip_error_at_frames_m = 0;  ///< max over via-point times of |reached - mapped target| (m)
  double max_joint_error_rad = 0;        ///< max over samples of |q_des - q| on the actuated DOFs
  double wall_time_s = 0;
};

/// Maps the recording, builds hand (+ object) + controller, simulates with
/// contact/integrators.h and writes teleop.csv and meta.json into out_dir.
/// Throws ConfigError naming the key on a bad hand (not the coupled Barrett
/// BH8), an unreadable recording or a bad object.
TeleopOutcome runTeleop(const TeleopConfig& cfg, const std::string& out_dir);

}  // namespace handsim
