// The object section of every config (`handsim run` objects.N, `grasp` object,
// `teleop` object): one struct, one parser, one conversion to a
// ContactObjectSpec. Millimetres and degrees in the file, SI here. Each caller
// states which optional keys it accepts and its defaults (ObjectSchema).
//
// Keys: name, shape (half_space | box | sphere | cylinder | mesh), fixed,
// position_mm, rpy_deg, normal (half_space), size_mm (box full edges),
// radius_mm, length_mm (cylinder along z_O), mesh_file (shape: mesh; an OBJ or
// STL file relative to the config's folder), mesh_scale_to_m (file units to m,
// default 0.001: a file in mm), mass_kg, stiffness_N_per_m, damping_N_s_per_m,
// mu, material.
#pragma once
#include <yaml-cpp/yaml.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace handsim {

using Vec3d = std::array<double, 3>;

class ConfigReader;
struct ContactObjectSpec;
struct ConvexMesh;

struct ObjectConfig {
  std::string name;
  std::string shape = "half_space";  ///< half_space | box | sphere | cylinder | mesh
  bool fixed = true;
  Vec3d position_m{0, 0, 0};        ///< config: position_mm (World)
  Vec3d rpy_rad{0, 0, 0};           ///< config: rpy_deg
  Vec3d normal{1, 0, 0};            ///< half_space outward normal (into free space), World
  Vec3d size_m{0, 0, 0};            ///< box full edge lengths (config: size_mm)
  double radius_m = 0, length_m = 0;
  std::string mesh_file;            ///< shape mesh: absolute path of the OBJ/STL file
  double mesh_scale_to_m = 1e-3;    ///< shape mesh: file units to metres (0.001: file in mm)
  std::shared_ptr<const ConvexMesh> mesh;  ///< shape mesh: the hull, loaded by the parser
  double mass_kg = 0;               ///< free objects
  double stiffness_N_per_m = 1e5;   ///< Ke (seed 002 eq. 11)
  double damping_N_s_per_m = 0;     ///< Be
  double mu = 0;                    ///< Coulomb friction coefficient (static = dynamic)
  std::string material = "metal";
};

/// What one config section accepts: the keys beyond the common ones and the defaults.
struct ObjectSchema {
  ObjectConfig defaults;                   ///< values of absent keys (an empty name: `name` is required)
  std::vector<std::string> shapes;         ///< accepted values of `shape`
  std::vector<std::string> optional_keys;  ///< any of: name, fixed, normal, mass_kg, mu, material
  std::vector<std::string> caller_keys;    ///< accepted, left for the caller to parse (teleop's contact_links, ...)
};

/// The schema shared by the single-object sections (grasp, teleop): a solid
/// named "object" (box | sphere | cylinder | mesh, default cylinder), Ke = 2e4 N/m,
/// Be = 20 N s/m; callers add their keys and defaults.
ObjectSchema solidObjectSchema();

/// Parses the object mapping `n` at dotted path `path` (e.g. "objects.0",
/// "object") and, for shape mesh, loads the convex hull of mesh_file
/// (contact/convex_mesh.h). Throws ConfigError "file:line: path.key: what" on an
/// unknown key (with the nearest valid key), a wrong type, a missing required
/// size (box size_mm, sphere/cylinder radius_mm, cylinder length_mm, mesh
/// mesh_file), a free half_space, a free object without mass, and any mesh
/// error (missing file, unknown extension, empty, degenerate, bad line: the
/// message from readMeshVertices/convexHullOf under path.mesh_file).
ObjectConfig parseObjectConfig(const ConfigReader& reader, const YAML::Node& n, const std::string& path,
                               const ObjectSchema& schema);

/// The contact object of a parsed config: X_WO from position and rpy (a
/// half_space: z_O = normal through position), half extents = size / 2,
/// cylinder half length = length / 2, mu_static = mu_dynamic = mu, free = !fixed,
/// mass (0 keeps ContactObjectSpec's default), the shared mesh.
ContactObjectSpec toContactObjectSpec(const ObjectConfig& o);

}  // namespace handsim
