#include "experiments/object_config.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "contact/contact_object.h"
#include "contact/convex_mesh.h"
#include "experiments/config_reader.h"

namespace handsim {

namespace {

constexpr double kDeg = M_PI / 180;
constexpr double kMm = 1e-3;

bool has(const std::vector<std::string>& list, const std::string& key) {
  return std::find(list.begin(), list.end(), key) != list.end();
}

SimTK::Vec3 vec(const Vec3d& v) { return {v[0], v[1], v[2]}; }

}  // namespace

ObjectConfig parseObjectConfig(const ConfigReader& r, const YAML::Node& n, const std::string& p,
                               const ObjectSchema& schema) {
  const auto optional = [&](const std::string& key) { return has(schema.optional_keys, key); };
  std::vector<std::string> allowed;
  for (const char* key : {"name", "shape", "fixed", "position_mm", "rpy_deg", "normal", "size_mm", "radius_mm",
                          "length_mm", "mesh_file", "mesh_scale_to_m", "mass_kg", "stiffness_N_per_m",
                          "damping_N_s_per_m", "mu", "material"}) {
    const bool common = !(has({"name", "fixed", "normal", "mass_kg", "mu", "material"}, key));
    if (common || optional(key)) allowed.push_back(key);
  }
  allowed.insert(allowed.end(), schema.caller_keys.begin(), schema.caller_keys.end());
  r.checkKeys(n, p, allowed);

  ObjectConfig o = schema.defaults;
  o.mesh.reset();
  if (optional("name")) o.name = r.string(n, p, "name", o.name);
  if (o.name.empty()) r.fail(n["name"] ? n["name"] : n, p + ".name", "required");
  o.shape = r.choice(n, p, "shape", o.shape, schema.shapes);
  if (optional("fixed")) o.fixed = r.boolean(n, p, "fixed", o.fixed);
  o.position_m = r.vec3(n, p, "position_mm", o.position_m, kMm);
  o.rpy_rad = r.vec3(n, p, "rpy_deg", o.rpy_rad, kDeg);
  if (optional("normal")) {
    o.normal = r.vec3(n, p, "normal", o.normal, 1.0);
    if (std::hypot(o.normal[0], o.normal[1], o.normal[2]) < 1e-12) r.fail(n["normal"], p + ".normal", "must be non-zero");
  }
  o.size_m = r.vec3(n, p, "size_mm", o.size_m, kMm);
  if (n["radius_mm"]) o.radius_m = r.nonNegative(n, p, "radius_mm", 0) * kMm;
  if (n["length_mm"]) o.length_m = r.nonNegative(n, p, "length_mm", 0) * kMm;
  if (o.shape == "box" && !(o.size_m[0] > 0 && o.size_m[1] > 0 && o.size_m[2] > 0))
    r.fail(n, p + ".size_mm", "required for a box: three edge lengths > 0");
  if ((o.shape == "sphere" || o.shape == "cylinder") && !(o.radius_m > 0))
    r.fail(n["radius_mm"] ? n["radius_mm"] : n, p + ".radius_mm", "required for a " + o.shape + ": > 0");
  if (o.shape == "cylinder" && !(o.length_m > 0))
    r.fail(n["length_mm"] ? n["length_mm"] : n, p + ".length_mm", "required for a cylinder: > 0");
  o.mesh_scale_to_m = r.positive(n, p, "mesh_scale_to_m", o.mesh_scale_to_m);
  if (o.shape == "mesh") {
    if (!n["mesh_file"]) r.fail(n, p + ".mesh_file", "required when " + p + ".shape is 'mesh': an OBJ or STL file");
    o.mesh_file = r.resolvePath(n, p, "mesh_file");
    try {
      o.mesh = loadConvexMesh(o.mesh_file, o.mesh_scale_to_m);
    } catch (const std::invalid_argument& e) {
      r.fail(n["mesh_file"], p + ".mesh_file", e.what());
    }
  } else if (n["mesh_file"]) {
    r.fail(n["mesh_file"], p + ".mesh_file", "only used with shape: mesh (shape is '" + o.shape + "')");
  }
  if (optional("mass_kg")) o.mass_kg = r.nonNegative(n, p, "mass_kg", o.mass_kg);
  if (!o.fixed && !(o.mass_kg > 0)) r.fail(n, p + ".mass_kg", "a free object needs a mass > 0");
  if (!o.fixed && o.shape == "half_space") r.fail(n, p + ".fixed", "a half_space cannot be free");
  o.stiffness_N_per_m = r.positive(n, p, "stiffness_N_per_m", o.stiffness_N_per_m);
  o.damping_N_s_per_m = r.nonNegative(n, p, "damping_N_s_per_m", o.damping_N_s_per_m);
  if (optional("mu")) o.mu = r.nonNegative(n, p, "mu", o.mu);
  if (optional("material")) {
    o.material = r.string(n, p, "material", o.material);
    if (o.material.empty()) r.fail(n["material"], p + ".material", "expected a non-empty material name");
  }
  return o;
}

ObjectSchema solidObjectSchema() {
  ObjectSchema schema;
  schema.defaults.name = "object";
  schema.defaults.shape = "cylinder";
  schema.defaults.stiffness_N_per_m = 2e4;
  schema.defaults.damping_N_s_per_m = 20;
  schema.shapes = {"box", "sphere", "cylinder", "mesh"};
  return schema;
}

ContactObjectSpec toContactObjectSpec(const ObjectConfig& o) {
  ContactObjectSpec s;
  s.name = o.name;
  s.shape = objectShapeFromName(o.shape == "half_space" ? "halfspace" : o.shape);
  s.free = !o.fixed;
  s.mass_kg = o.mass_kg > 0 ? o.mass_kg : s.mass_kg;
  s.material.name = o.material;
  s.material.stiffness_N_per_m = o.stiffness_N_per_m;
  s.material.damping_N_s_per_m = o.damping_N_s_per_m;
  s.material.mu_static = s.material.mu_dynamic = o.mu;
  if (o.shape == "half_space") {
    // a half-space through position with outward normal n: z_O = n
    const SimTK::Vec3 n = vec(o.normal);
    s.X_WO = SimTK::Transform(SimTK::Rotation(SimTK::UnitVec3(n), SimTK::ZAxis), vec(o.position_m));
  } else {
    s.X_WO = SimTK::Transform(
        SimTK::Rotation(SimTK::SpaceRotationSequence, o.rpy_rad[0], SimTK::XAxis, o.rpy_rad[1], SimTK::YAxis,
                        o.rpy_rad[2], SimTK::ZAxis),
        vec(o.position_m));
  }
  s.box_half_extents_m = vec(o.size_m) / 2;
  s.radius_m = o.radius_m;
  s.cylinder_half_length_m = o.length_m / 2;
  s.mesh = o.mesh;
  return s;
}

}  // namespace handsim
