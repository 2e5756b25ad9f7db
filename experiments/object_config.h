// The object section of every config (`handsim run` objects.N, `grasp` object,
// `teleop` object): one struct, one parser, one conversion to a
// ContactObjectSpec. Millimetres and degrees in the file, SI here.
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
/// mesh it loads the convex hull (contact/convex_mesh.h).
const Section<ObjectConfig>& objectSection();

/// The contact object of a parsed config: X_WO from position and rpy (a
/// half_space: z_O = normal through position), half extents = size / 2,
/// cylinder half length = length / 2, mu_static = mu_dynamic = mu, free = !fixed,
/// mass (0 keeps ContactObjectSpec's default), the shared mesh.
ContactObjectSpec toContactObjectSpec(const ObjectConfig& o);

}  // namespace handsim
