// Envelope grasp of the tendon-driven JAMIA hand (issue 7; seed 003; reference
// README §4): the index, middle and ring fingers (model/hands/jamia_hand.urdf)
// close on a fixed cylinder under an increasing tendon tension
// (control/tendon_actuation.h: τj = T bj − Kj θj), with frictionless
// sphere contacts along the inner (+z) face of every phalanx
// (contact/contact_force.h), gravity off (the seed's statics have none), and
// the URDF joint damping to let the hand settle. Output per phalanx: the
// contact force (normal and tangential components in the phalanx frame) and its
// point of application (distance r from the phalanx's joint, and in World);
// the grasp's force closure (contact/grasp_wrench_space.h).
#pragma once
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "contact/grasp_wrench_space.h"
#include "control/tendon_actuation.h"
#include "experiments/config.h"

namespace handsim {

struct TendonGraspSetup {
  std::string urdf;                              ///< jamia_hand.urdf (absolute path)
  std::vector<std::string> fingers{"index", "middle", "ring"};  ///< tendon-driven fingers touching the cylinder
  /// K, b, lengths of each driven finger. Default jamiaFinger(): the seed's uniform
  /// 8 mm arm, with which the middle phalanx loses contact (f2 < 0); the shipped
  /// config and the tests use b = 25 / 10 / 4 mm so all three phalanges press.
  TendonFinger finger = jamiaFinger();
  TensionProfile tension = TensionProfile::ramp(0, 20, 0, 0.5);
  double cylinder_radius_m = 0.020;
  double cylinder_length_m = 0.090;              ///< along x_W (the joint axes), centred at x = 0
  double cylinder_along_m = 0.030;               ///< cylinder axis above this distance from joint O along the open finger
  double gap_m = 0.001;                          ///< clearance between the open finger's face and the cylinder
  double face_offset_m = 0.006;                  ///< inner face at z_L = +6 mm (phalanx thickness 12 mm, URDF)
  double point_spacing_m = 0.002;                ///< contact spheres along each phalanx's centreline
  double sphere_radius_m = 0.001;
  double stiffness_N_per_m = 2e4, damping_N_s_per_m = 2;
  double grasp_mu = 0.5;                         ///< friction assumed for the force-closure evaluation only
  double duration_s = 1.5, sample_interval_s = 0.01, accuracy = 1e-8;
};

/// Contact on one phalanx at one instant, in the phalanx frame L (y_L along the
/// phalanx from its joint, z_L the inner normal, x_L the joint axis).
struct PhalanxContact {
  std::string finger;
  int phalanx = 0;                    ///< 1..3
  int active_points = 0;
  double normal_force_N = 0;          ///< f = −Σ F·z_L (> 0: the object pushes the phalanx back)
  double tangential_force_N = 0;      ///< Σ F·y_L
  double r_m = 0;                     ///< point of application along y_L: Σ y_k (−F_k·z_L) / f
  Eigen::Vector3d p_W{0, 0, 0};       ///< point of application on the inner face, World (m)
};

struct TendonGraspResult {
  bool ok = false;
  std::string reason;
  double t_end_s = 0, tension_N = 0;
  std::vector<std::string> fingers;
  std::vector<Eigen::VectorXd> theta_rad, thetadot_rad_per_s;   ///< per driven finger, at the end
  std::vector<Eigen::VectorXd> tendon_torque_Nm;                 ///< T b − K θ at the end
  /// Generalised contact torque at each joint from the simulated contact forces,
  /// Σ_{k on phalanges >= j} ((p_k − o_j) × F_k) · x_j (N m), at the end.
  std::vector<Eigen::VectorXd> contact_torque_Nm;
  /// Part of contact_torque_Nm due to the tangential components only (the seed's model has none).
  std::vector<Eigen::VectorXd> tangential_torque_Nm;
  std::vector<std::vector<PhalanxContact>> phalanges;            ///< per finger, 1..n, at the end
  GwsResult quality_frictionless, quality_with_friction;         ///< evaluateGrasp of the final contacts
  int contact_points = 0, samples = 0;
};

/// Reads a tendon-grasp config (`handsim tendon CONFIG`; schema and defaults:
/// experiments/configs/jamia_envelope_grasp.yaml, mm and N in the file). Throws
/// ConfigError "file:line: key: what" on unknown keys, bad values, a missing file.
TendonGraspSetup loadTendonGraspConfig(const std::string& path);
TendonGraspSetup parseTendonGraspConfig(const YAML::Node& root, const std::string& source);

/// Builds the hand, tendons, cylinder and contacts, simulates with CVODE (contact
/// events), and when out_dir is not empty writes tendon_grasp.csv (per sample:
/// time, tension, θ per joint, per phalanx f, tangential, r and p_W) and
/// tendon_grasp.json (final state, torques, closure). Throws std::invalid_argument
/// naming the finger on an unknown finger or a bad tendon.
TendonGraspResult runTendonGrasp(const TendonGraspSetup& setup, const std::string& out_dir = "");

}  // namespace handsim
