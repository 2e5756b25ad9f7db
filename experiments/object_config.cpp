#include "experiments/object_config.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "contact/contact_object.h"
#include "contact/convex_mesh.h"
#include "experiments/config_schema.h"

namespace handsim {

namespace {

constexpr double kDeg = M_PI / 180;
constexpr double kMm = 1e-3;

SimTK::Vec3 vec(const Vec3d& v) { return {v[0], v[1], v[2]}; }

}  // namespace

namespace {

Section<ObjectConfig> makeObjectSection() {
  using O = ObjectConfig;
  Section<O> s;
  s.text("name", &O::name)
      .choice("shape", &O::shape, "half_space", {"half_space", "box", "sphere", "cylinder", "mesh"})
      .flag("fixed", &O::fixed, true)
      .vec3("position_mm", &O::position_m, {0, 0, 0}, kMm)
      .vec3("rpy_deg", &O::rpy_rad, {0, 0, 0}, kDeg)
      .vec3("normal", &O::normal, {1, 0, 0})
      .vec3("size_mm", &O::size_m, {0, 0, 0}, kMm)
      .num("radius_mm", &O::radius_m, 0, Check::NonNegative, kMm)
      .num("length_mm", &O::length_m, 0, Check::NonNegative, kMm)
      .file("mesh_file", &O::mesh_file, false)
      .num("mesh_scale_to_m", &O::mesh_scale_to_m, 1e-3, Check::Positive)
      .num("mass_kg", &O::mass_kg, 0, Check::NonNegative)
      .num("stiffness_N_per_m", &O::stiffness_N_per_m, 1e5, Check::Positive)
      .num("damping_N_s_per_m", &O::damping_N_s_per_m, 0, Check::NonNegative)
      .num("mu", &O::mu, 0, Check::NonNegative)
      .text("material", &O::material, "metal");
  s.validate([](const ConfigReader& r, const YAML::Node& n, const std::string& p, O& o) {
    if (o.name.empty()) r.fail(n, p + ".name", "required");
    if (std::hypot(o.normal[0], o.normal[1], o.normal[2]) < 1e-12) r.fail(n["normal"], p + ".normal", "must be non-zero");
    if (o.shape == "box" && !(o.size_m[0] > 0 && o.size_m[1] > 0 && o.size_m[2] > 0))
      r.fail(n, p + ".size_mm", "required for a box: three edge lengths > 0");
    if ((o.shape == "sphere" || o.shape == "cylinder") && !(o.radius_m > 0))
      r.fail(n["radius_mm"] ? n["radius_mm"] : n, p + ".radius_mm", "required for a " + o.shape + ": > 0");
    if (o.shape == "cylinder" && !(o.length_m > 0))
      r.fail(n["length_mm"] ? n["length_mm"] : n, p + ".length_mm", "required for a cylinder: > 0");
    if (o.shape == "mesh") {
      if (o.mesh_file.empty()) r.fail(n, p + ".mesh_file", "required when " + p + ".shape is 'mesh': an OBJ or STL file");
      try {
        o.mesh = loadConvexMesh(o.mesh_file, o.mesh_scale_to_m);
      } catch (const std::invalid_argument& e) {
        r.fail(n["mesh_file"], p + ".mesh_file", e.what());
      }
    } else if (!o.mesh_file.empty()) {
      r.fail(n["mesh_file"], p + ".mesh_file", "only used with shape: mesh (shape is '" + o.shape + "')");
    }
    if (!o.fixed && !(o.mass_kg > 0)) r.fail(n, p + ".mass_kg", "a free object needs a mass > 0");
    if (!o.fixed && o.shape == "half_space") r.fail(n, p + ".fixed", "a half_space cannot be free");
  });
  return s;
}

}  // namespace

const Section<ObjectConfig>& objectSection() {
  static const Section<ObjectConfig> s = makeObjectSection();
  return s;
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
