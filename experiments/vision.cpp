#include "experiments/vision.h"

#include <cmath>

#include "perception/pose_estimation.h"
#include "control/simulated_annealing.h"
#include "experiments/kinds/common.h"
#include "experiments/object_config.h"
#include "model/units.h"

namespace handsim {

namespace {


// Model features of one solid in its own frame: box corners, cylinder rims (4 per rim).
void shapeFeatures(const std::string& shape, const Vec3d& size_m, double radius_m, double length_m,
                   const SimTK::Transform& X_OP, std::vector<SimTK::Vec3>& out) {
  if (shape == "box") {
    for (double x : {-0.5, 0.5})
      for (double y : {-0.5, 0.5})
        for (double z : {-0.5, 0.5}) out.push_back(X_OP * SimTK::Vec3(x * size_m[0], y * size_m[1], z * size_m[2]));
  } else if (shape == "cylinder") {
    for (double z : {-0.5, 0.5})
      for (int k = 0; k < 4; ++k)
        out.push_back(X_OP * SimTK::Vec3(radius_m * std::cos(k * M_PI / 2), radius_m * std::sin(k * M_PI / 2), z * length_m));
  }
}

}  // namespace

Section<CameraConfig> cameraSection() {
  Section<CameraConfig> c;
  c.num("fx_px", &CameraConfig::fx_px, 2500, Check::Positive)
      .num("fy_px", &CameraConfig::fy_px, 2500, Check::Positive)
      .num("cx_px", &CameraConfig::cx_px, 320)
      .num("cy_px", &CameraConfig::cy_px, 240)
      .integer("width_px", &CameraConfig::width_px, 640, 1, 100000)
      .integer("height_px", &CameraConfig::height_px, 480, 1, 100000)
      .vec3("position_mm", &CameraConfig::position_m, {2000, 0, 500}, kMm)
      .vec3("target_mm", &CameraConfig::target_m, {0, 0, 0}, kMm)
      .vec3("up", &CameraConfig::up, {0, 0, 1});
  return c;
}

PinholeCamera makeCamera(const Config& cfg, const std::string& key, const CameraConfig& c) {
  PinholeCamera cam{c.fx_px, c.fy_px, c.cx_px, c.cy_px, static_cast<int>(c.width_px), static_cast<int>(c.height_px), {}};
  try {
    cam.X_WC = lookAt(toVec3(c.position_m), toVec3(c.target_m), toVec3(c.up));
  } catch (const std::invalid_argument& e) {
    configFail(cfg, key, e.what());
  }
  return cam;
}

std::vector<SimTK::Vec3> objectFeatures(const ObjectConfig& o, const Config& cfg, const std::string& key) {
  std::vector<SimTK::Vec3> p_O;
  shapeFeatures(o.shape, o.size_m, o.radius_m, o.length_m, SimTK::Transform(), p_O);
  for (const ObjectPartConfig& part : o.parts) {
    shapeFeatures(part.shape, part.size_m, part.radius_m, part.length_m, poseOf(part.position_m, part.rpy_rad), p_O);
    for (const auto& m : part.meshes) p_O.insert(p_O.end(), m->vertices_O.begin(), m->vertices_O.end());
  }
  if (o.mesh) p_O.insert(p_O.end(), o.mesh->vertices_O.begin(), o.mesh->vertices_O.end());
  if (p_O.size() < static_cast<size_t>(kPositMinPoints))
    configFail(cfg, key, "the object '" + o.name + "' (" + o.shape +
                             ") has no feature points to see (a box, cylinder, mesh or union is needed)");
  return p_O;
}

double standardNormal(std::mt19937_64& rng) {
  const double u1 = 1 - unitUniform(rng), u2 = unitUniform(rng);
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

nlohmann::ordered_json poseJson(const SimTK::Transform& X) {
  const Vec3d rpy = rpyOf(X.R());
  return {{"position_mm", {X.p()[0] / kMm, X.p()[1] / kMm, X.p()[2] / kMm}},
          {"rpy_deg", {rpy[0] / kDeg, rpy[1] / kDeg, rpy[2] / kDeg}}};
}

nlohmann::ordered_json cameraJson(const PinholeCamera& cam) {
  return {{"fx_px", cam.fx_px}, {"fy_px", cam.fy_px}, {"cx_px", cam.cx_px}, {"cy_px", cam.cy_px},
          {"width_px", cam.width_px}, {"height_px", cam.height_px}, {"X_WC", poseJson(cam.X_WC)}};
}

}  // namespace handsim
