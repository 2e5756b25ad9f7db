// `handsim grasp CONFIG`: auto-grasp of one object (issue 6). The hand closes
// under control/auto_grasp.h (with the BarrettHand breakaway), contacts come
// from the links' URDF collision primitives (contact/link_contact_points.h)
// with friction from the material table (contact/friction_table.h), and the
// grasp is evaluated as it evolves with contact/grasp_wrench_space.h.
// Outputs in DIR: trajectory.csv, grasp.csv, contacts.csv, quality.json,
// gws_force.json / gws_torque.json (slices of the final GWS; plots/gws_figures.py
// draws them as PNG), meta.json last.
// Config schema: experiments/configs/barrett_grasp_cylinder.yaml (commented).
#pragma once
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "contact/grasp_wrench_space.h"
#include "control/auto_grasp.h"
#include "experiments/config.h"

namespace handsim {

struct GraspConfig {
  std::string source;
  HandConfig hand;                                  ///< urdf, base pose, gravity, limits (as `run`)
  std::string friction_table;                       ///< materials.table (default contact/materials.yaml)
  std::string link_material = "rubber";             ///< materials.links_default
  std::map<std::string, std::string> link_materials;  ///< materials.links: per link
  ObjectConfig object;                              ///< object: box | sphere | cylinder | mesh (defaults: name
                                                    ///< "object", cylinder, glass, Ke 2e4, Be 20, 0.2 kg)
  std::vector<std::string> contact_links;           ///< contact_points.links (empty: every link with geometry)
  double spacing_m = 0.015, sphere_radius_m = 0.001;
  std::vector<std::string> faces{"+z"};
  std::map<std::string, double> pregrasp_q_rad;     ///< pregrasp.q_deg (actuated joints)
  std::map<std::string, double> velocity_rad_per_s; ///< auto_grasp.velocity_deg_per_s (actuated joints)
  double kp_Nm_per_rad = 2, kd_Nms_per_rad = 0.05, torque_limit_Nm = 1, grip_torque_Nm = 0.2;
  std::vector<std::string> breakaway_joints;        ///< auto_grasp.breakaway: follower joints
  double breakaway_torque_Nm = 0.3;
  double reverse_at_s = INFINITY;
  int cone_edges = kDefaultConeEdges;
  double friction_transition_velocity_m_per_s = 1e-3;
  double duration_s = 1.5, sample_interval_s = 0.005, accuracy = 1e-5;
};

/// Reads and validates a grasp config. Throws ConfigError (file:line: key: what).
GraspConfig loadGraspConfig(const std::string& path);
GraspConfig parseGraspConfig(const YAML::Node& root, const std::string& source);

/// One contact of the grasp at one instant, in the object frame O.
struct GraspContactReport {
  std::string point, link;
  Eigen::Vector3d p_O{0, 0, 0}, n_O{0, 0, 0};  ///< contact point (m), inward normal
  double normal_force_N = 0, mu = 0;
};

struct GraspOutcome {
  bool ok = false;
  std::string reason;
  double t_end_s = 0;
  GwsResult final_quality;
  std::vector<GraspContactReport> final_contacts;
  std::vector<std::string> motor_names;
  AutoGraspStatus final_status;
  std::vector<std::string> link_names;              ///< index space of stopped_by_link
  int samples = 0;
  double wall_time_s = 0;
};

/// Builds hand + object + contacts + auto-grasp, checks the start (throws
/// ConfigError naming the key: unknown material or link, mu < 0, an object
/// overlapping the hand at start, bad auto-grasp values), simulates with CVODE
/// (event functions: contact onset/release, breakaway, re-engagement) and
/// writes the files listed above into out_dir (meta.json last).
GraspOutcome runGrasp(const GraspConfig& cfg, const std::string& out_dir);

}  // namespace handsim
