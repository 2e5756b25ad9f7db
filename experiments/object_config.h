// The object section of every config (`handsim run` objects.N, `grasp` object,
// `teleop` object): one struct, one parser, one conversion to a
// ContactObjectSpec. Millimetres and degrees in the file, SI here.
//
// Keys: name, shape (half_space | box | sphere | cylinder | mesh | union), fixed,
// position_mm, rpy_deg, normal (half_space), size_mm (box full edges),
// radius_mm, length_mm (cylinder along z_O), mesh_file (shape: mesh; an OBJ or
// STL file relative to the config's folder), mesh_scale_to_m (file units to m,
// default 0.001: a file in mm), mass_kg, stiffness_N_per_m, damping_N_s_per_m,
// mu, material, parts (shape union: a list of convex parts, each with shape
// box | sphere | cylinder | mesh, position_mm and rpy_deg (its pose in the
// object frame O), size_mm, radius_mm, length_mm, mesh_file, mesh_scale_to_m).
// A shape-mesh OBJ file with several `o` / `g` groups is a union too: one
// convex part (the hull of the group's face vertices) per group.
#pragma once
#include <yaml-cpp/yaml.h>

#include "model/simbody.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace handsim {

using Vec3d = std::array<double, 3>;

struct ContactObjectSpec;
struct ConvexMesh;

/// One part of a union object (`objects.N.parts.K`): pose in O, mm/deg in the file.
struct ObjectPartConfig {
  std::string shape;                ///< box | sphere | cylinder | mesh (required)
  Vec3d position_m{0, 0, 0};        ///< config: position_mm (in the object frame O)
  Vec3d rpy_rad{0, 0, 0};           ///< config: rpy_deg (in O)
  Vec3d size_m{0, 0, 0};            ///< box full edge lengths (config: size_mm)
  double radius_m = 0, length_m = 0;
  std::string mesh_file;            ///< shape mesh: absolute path of the OBJ/STL file
  double mesh_scale_to_m = 1e-3;    ///< shape mesh: file units to metres
  /// shape mesh: the hulls, loaded by the parser: one per `o`/`g` group of an
  /// OBJ file (one for a file with one group, an STL file)
  std::vector<std::shared_ptr<const ConvexMesh>> meshes;
};

struct ObjectConfig {
  std::string name;
  std::string shape = "half_space";  ///< half_space | box | sphere | cylinder | mesh | union
  bool fixed = true;
  Vec3d position_m{0, 0, 0};        ///< config: position_mm (World)
  Vec3d rpy_rad{0, 0, 0};           ///< config: rpy_deg
  Vec3d normal{1, 0, 0};            ///< half_space outward normal (into free space), World
  Vec3d size_m{0, 0, 0};            ///< box full edge lengths (config: size_mm)
  double radius_m = 0, length_m = 0;
  std::string mesh_file;            ///< shape mesh: absolute path of the OBJ/STL file
  double mesh_scale_to_m = 1e-3;    ///< shape mesh: file units to metres (0.001: file in mm)
  std::shared_ptr<const ConvexMesh> mesh;  ///< shape mesh, one group: the hull, loaded by the parser
  /// shape union: the parts (config: parts); shape mesh with several OBJ
  /// groups: one mesh part at O holding a hull per group (then `mesh` is null)
  std::vector<ObjectPartConfig> parts;
  double mass_kg = 0;               ///< free objects
  double stiffness_N_per_m = 1e5;   ///< Ke ([Barrett2013] eq. 11)
  double damping_N_s_per_m = 0;     ///< Be
  double mu = 0;                    ///< Coulomb friction coefficient (static = dynamic)
  std::string material = "metal";
};

template <class T>
class Section;

/// The `objects.N` section, declared once (experiments/config_schema.h): every
/// key above with its default (half_space, Ke = 1e5 N/m, Be = 0, mu = 0,
/// material "metal"); `name` is required. Its checks throw ConfigError
/// "file:line: objects.N.key: what": a missing required size (box size_mm,
/// sphere/cylinder radius_mm, cylinder length_mm, mesh mesh_file), mesh_file on
/// another shape, a free half_space, a free object without mass, a zero normal,
/// and any mesh error (missing file, unknown extension, empty, degenerate, bad
/// line: the message of loadConvexMesh under objects.N.mesh_file). For shape
/// mesh it loads the convex hull (contact/convex_mesh.h), or one hull per
/// group of an OBJ file with several `o`/`g` groups (readObjGroups).
/// Union: `parts` required (>= 1), refused on another shape; each part is
/// checked as an object of its shape (objects.N.parts.K.key: a missing size,
/// mesh_file on a non-mesh part, a mesh error, a part of shape union: no
/// nested unions, an unknown shape or key). `parts` is recorded only for a union.
const Section<ObjectConfig>& objectSection();

/// The contact object of a parsed config: X_WO from position and rpy (a
/// half_space: z_O = normal through position), half extents = size / 2,
/// cylinder half length = length / 2, mu_static = mu_dynamic = mu, free = !fixed,
/// mass (0 keeps ContactObjectSpec's default), the shared mesh. Shape union
/// (or a mesh with several groups): ObjectShape::Union, one ContactObjectPart
/// per part (a mesh part: one per hull) with X_OP from its position and rpy.
ContactObjectSpec toContactObjectSpec(const ObjectConfig& o);

/// The pose of config keys position (m) and rpy (rad): URDF roll-pitch-yaw, R = Rz(y) Ry(p) Rx(r).
SimTK::Transform poseOf(const Vec3d& position_m, const Vec3d& rpy_rad);

/// The roll-pitch-yaw (rad) of R, the inverse of poseOf's rotation.
Vec3d rpyOf(const SimTK::Rotation& R);

}  // namespace handsim
