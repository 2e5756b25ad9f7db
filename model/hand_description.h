// A parsed hand description (URDF), as plain data: no Simbody system yet.
// Parse once, share read-only between threads, build a HandModel per run.
#pragma once
#include <string>
#include <vector>

#include "model/simbody.h"

namespace handsim {

enum class JointType { Revolute, Continuous, Prismatic, Fixed };

/// Name as written in URDF ("revolute", ...).
const char* jointTypeName(JointType type);

/// A collision primitive attached to a link. Sizes in m.
struct CollisionShape {
  enum class Kind { Sphere, Box, Cylinder, Mesh };
  Kind kind = Kind::Sphere;
  SimTK::Transform X_LG;            ///< pose of the shape frame G in the link frame L
  SimTK::Vec3 box_size_m{0};        ///< full edge lengths (URDF <box size>)
  double radius_m = 0;              ///< sphere / cylinder radius
  double length_m = 0;              ///< cylinder length along z_G
  std::string mesh_filename;        ///< as written in the URDF (may be package://)
  std::string mesh_path;            ///< the mesh file it resolved to (see urdf_loader.h)
  SimTK::Vec3 mesh_scale{1, 1, 1};  ///< URDF <mesh scale>: p_G = diag(scale) p_file, file in m (ROS)
};

struct LinkSpec {
  std::string name;
  bool has_inertial = false;        ///< false: massless (see urdf_loader.h for when that is allowed)
  double mass_kg = 0;
  SimTK::Vec3 p_LCom{0};            ///< centre of mass in the link frame
  SimTK::Inertia I_Com_L{0};        ///< central inertia, expressed in the link frame (kg m^2)
  std::vector<CollisionShape> collisions;
};

struct MimicSpec {
  bool present = false;
  std::string leader;               ///< name of the joint followed
  double multiplier = 1;            ///< q_follower = multiplier * q_leader + offset
  double offset = 0;
};

struct JointSpec {
  std::string name;
  JointType type = JointType::Fixed;
  std::string parent, child;        ///< link names
  SimTK::Transform X_PJ;            ///< joint frame J in the parent link frame P (URDF <origin>)
  SimTK::UnitVec3 axis_J{0, 0, 1};  ///< joint axis in J (URDF <axis>, normalised)
  bool has_limits = false;          ///< revolute/prismatic with <limit>
  double lower = 0, upper = 0;      ///< rad or m
  double effort = 0;                ///< N m or N; 0 = not given
  double velocity = 0;              ///< rad/s or m/s; 0 = not given
  double damping = 0;               ///< N m s/rad or N s/m (URDF <dynamics damping>)
  double friction = 0;              ///< as written; not modelled (reported)
  MimicSpec mimic;
};

/// A URDF inertia tensor the loader made physical (urdf_loader.h, InertiaPolicy::Repair).
struct InertiaRepair {
  std::string link;
  SimTK::Vec3 old_moments_kg_m2{0};  ///< principal moments as written, ascending
  SimTK::Vec3 new_moments_kg_m2{0};  ///< after the repair, same principal axes and order
  double change_kg_m2 = 0;           ///< |new - old| (= Frobenius norm of the tensor change)
};

struct HandDescription {
  std::string name;                 ///< <robot name>
  std::string source;               ///< file path or "<string>"
  std::string root_link;
  std::vector<LinkSpec> links;
  std::vector<JointSpec> joints;    ///< parents before children (tree order)
  /// What the loader accepted but dropped (e.g. an unresolvable mesh), one line each,
  /// naming the link/joint and element.
  std::vector<std::string> warnings;
  /// Inertia tensors repaired at load (each also has a line in `warnings`).
  std::vector<InertiaRepair> inertia_repairs;

  /// Index of a link / joint by name, or -1.
  int findLink(const std::string& name) const;
  int findJoint(const std::string& name) const;
};

}  // namespace handsim
