#include "experiments/object_config.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "contact/contact_object.h"
#include "contact/convex_mesh.h"
#include "experiments/config_schema.h"
#include "model/units.h"

namespace handsim {

namespace {


SimTK::Vec3 vec(const Vec3d& v) { return {v[0], v[1], v[2]}; }


std::string lowerExt(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// The hulls of a mesh file: one per `o`/`g` group of an OBJ file with several
// groups, else the one hull of all its vertices (loadConvexMesh). Throws std::invalid_argument.
std::vector<std::shared_ptr<const ConvexMesh>> loadMeshHulls(const std::string& file, double scale_to_m) {
  if (lowerExt(file) == ".obj") {
    const std::vector<ObjGroup> groups = readObjGroups(file, scale_to_m);
    if (groups.size() > 1) {
      std::vector<std::shared_ptr<const ConvexMesh>> hulls;
      for (const ObjGroup& g : groups) {
        const std::string label = file + ":" + std::to_string(g.line) + " group '" + g.name + "'";
        hulls.push_back(std::make_shared<const ConvexMesh>(convexHullOf(g.vertices, label)));
      }
      return hulls;
    }
  }
  return {loadConvexMesh(file, scale_to_m)};
}

// The size checks of a solid given as object or part keys (box, sphere, cylinder, mesh).
template <class T>
void checkSolidKeys(const ConfigReader& r, const YAML::Node& n, const std::string& p, const T& o) {
  if (o.shape == "box" && !(o.size_m[0] > 0 && o.size_m[1] > 0 && o.size_m[2] > 0))
    r.fail(n, p + ".size_mm", "required for a box: three edge lengths > 0");
  if ((o.shape == "sphere" || o.shape == "cylinder") && !(o.radius_m > 0))
    r.fail(n["radius_mm"] ? n["radius_mm"] : n, p + ".radius_mm", "required for a " + o.shape + ": > 0");
  if (o.shape == "cylinder" && !(o.length_m > 0))
    r.fail(n["length_mm"] ? n["length_mm"] : n, p + ".length_mm", "required for a cylinder: > 0");
  if (o.shape == "mesh" && o.mesh_file.empty())
    r.fail(n, p + ".mesh_file", "required when " + p + ".shape is 'mesh': an OBJ or STL file");
  if (o.shape != "mesh" && !o.mesh_file.empty())
    r.fail(n["mesh_file"], p + ".mesh_file", "only used with shape: mesh (shape is '" + o.shape + "')");
}

Section<ObjectPartConfig> makePartSection() {
  using P = ObjectPartConfig;
  Section<P> s;
  s.text("shape", &P::shape)
      .vec3("position_mm", &P::position_m, {0, 0, 0}, kMm)
      .vec3("rpy_deg", &P::rpy_rad, {0, 0, 0}, kDeg)
      .vec3("size_mm", &P::size_m, {0, 0, 0}, kMm)
      .num("radius_mm", &P::radius_m, 0, Check::NonNegative, kMm)
      .num("length_mm", &P::length_m, 0, Check::NonNegative, kMm)
      .file("mesh_file", &P::mesh_file, false)
      .num("mesh_scale_to_m", &P::mesh_scale_to_m, 1e-3, Check::Positive);
  s.validate([](const ConfigReader& r, const YAML::Node& n, const std::string& p, P& o) {
    if (o.shape.empty()) r.fail(n, p + ".shape", "required: box | sphere | cylinder | mesh");
    if (o.shape == "union") r.fail(n["shape"], p + ".shape", "a part cannot be a union (no nested unions)");
    if (o.shape != "box" && o.shape != "sphere" && o.shape != "cylinder" && o.shape != "mesh")
      r.fail(n["shape"], p + ".shape", "'" + o.shape + "' is not one of: box, sphere, cylinder, mesh");
    checkSolidKeys(r, n, p, o);
    if (o.shape == "mesh") {
      try {
        o.meshes = loadMeshHulls(o.mesh_file, o.mesh_scale_to_m);
      } catch (const std::invalid_argument& e) {
        r.fail(n["mesh_file"], p + ".mesh_file", e.what());
      }
    }
  });
  return s;
}

const Section<ObjectPartConfig>& partSection() {
  static const Section<ObjectPartConfig> s = makePartSection();
  return s;
}

}  // namespace

namespace {

Section<ObjectConfig> makeObjectSection() {
  using O = ObjectConfig;
  Section<O> s;
  s.text("name", &O::name)
      .choice("shape", &O::shape, "half_space", {"half_space", "box", "sphere", "cylinder", "mesh", "union"})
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
      .text("material", &O::material, "metal")
      .list("parts", &O::parts, partSection());
  // parts belong to a union only: not recorded for other shapes (where giving them is an error)
  s.prune([](const O& o) { return o.shape == "union" ? std::vector<std::string>{} : std::vector<std::string>{"parts"}; });
  s.validate([](const ConfigReader& r, const YAML::Node& n, const std::string& p, O& o) {
    if (o.name.empty()) r.fail(n, p + ".name", "required");
    if (std::hypot(o.normal[0], o.normal[1], o.normal[2]) < 1e-12) r.fail(n["normal"], p + ".normal", "must be non-zero");
    checkSolidKeys(r, n, p, o);
    if (o.shape == "mesh") {
      // one group: the hull of the file (o.mesh); several OBJ groups: a union of their hulls
      try {
        std::vector<std::shared_ptr<const ConvexMesh>> hulls = loadMeshHulls(o.mesh_file, o.mesh_scale_to_m);
        if (hulls.size() == 1) {
          o.mesh = hulls.front();
        } else {
          ObjectPartConfig whole;
          whole.shape = "mesh";
          whole.mesh_file = o.mesh_file;
          whole.mesh_scale_to_m = o.mesh_scale_to_m;
          whole.meshes = std::move(hulls);
          o.parts = {whole};
        }
      } catch (const std::invalid_argument& e) {
        r.fail(n["mesh_file"], p + ".mesh_file", e.what());
      }
    }
    if (o.shape == "union" && o.parts.empty())
      r.fail(n["parts"] ? n["parts"] : n, p + ".parts", "required for shape 'union': a list of >= 1 parts (box | sphere | cylinder | mesh)");
    if (o.shape != "union" && n["parts"])
      r.fail(n["parts"], p + ".parts", "only used with shape: union (shape is '" + o.shape + "')");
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

SimTK::Transform poseOf(const Vec3d& position_m, const Vec3d& rpy_rad) {
  return SimTK::Transform(SimTK::Rotation(SimTK::SpaceRotationSequence, rpy_rad[0], SimTK::XAxis, rpy_rad[1], SimTK::YAxis,
                                          rpy_rad[2], SimTK::ZAxis),
                          vec(position_m));
}

Vec3d rpyOf(const SimTK::Rotation& R) {
  const SimTK::Vec3 a = R.convertThreeAxesRotationToThreeAngles(SimTK::SpaceRotationSequence, SimTK::XAxis, SimTK::YAxis,
                                                                SimTK::ZAxis);
  return {a[0], a[1], a[2]};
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
    s.X_WO = poseOf(o.position_m, o.rpy_rad);
  }
  s.box_half_extents_m = vec(o.size_m) / 2;
  s.radius_m = o.radius_m;
  s.cylinder_half_length_m = o.length_m / 2;
  s.mesh = o.mesh;
  if (o.shape == "union" || (o.shape == "mesh" && !o.parts.empty())) {
    // one ContactObjectPart per part (a mesh part: one per hull), X_OP from its position and rpy
    s.shape = ObjectShape::Union;
    for (const ObjectPartConfig& c : o.parts) {
      ContactObjectPart part;
      part.shape = objectShapeFromName(c.shape);
      part.X_OP = poseOf(c.position_m, c.rpy_rad);
      part.box_half_extents_m = vec(c.size_m) / 2;
      part.radius_m = c.radius_m;
      part.cylinder_half_length_m = c.length_m / 2;
      if (c.shape != "mesh") {
        s.parts.push_back(part);
        continue;
      }
      for (const auto& hull : c.meshes) {
        part.mesh = hull;
        s.parts.push_back(part);
      }
    }
  }
  return s;
}

}  // namespace handsim
