// What the vision kinds (pipeline, arm) share, declared once: the camera
// section (intrinsics, resolution, pose; mm in the file), the object's model
// feature points, the pixel noise draw and the JSON form of a pose.
#pragma once
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "perception/pinhole_camera.h"
#include "experiments/config.h"
#include "experiments/config_schema.h"

namespace handsim {

struct CameraConfig {
  double fx_px = 2500, fy_px = 2500, cx_px = 320, cy_px = 240;  ///< 25 mm lens, 10 µm pixels
  long width_px = 640, height_px = 480;
  Vec3d position_m{2, 0, 0.5}, target_m{0, 0, 0}, up{0, 0, 1};   ///< about 2 m from the workcell
};

/// The camera section: fx_px, fy_px, cx_px, cy_px, width_px, height_px,
/// position_mm, target_mm, up (defaults above).
Section<CameraConfig> cameraSection();

/// The calibrated camera of a camera section. Throws ConfigError naming `key`
/// when its viewing direction is zero or parallel to `up`.
PinholeCamera makeCamera(const Config& cfg, const std::string& key, const CameraConfig& c);

/// The model feature points of an object in its frame O: box corners, the
/// 4 + 4 rim points of a cylinder, every mesh vertex, and those of each part.
/// Throws ConfigError at `key` when there are fewer than 4 (POSIT's minimum).
std::vector<SimTK::Vec3> objectFeatures(const ObjectConfig& o, const Config& cfg, const std::string& key);

/// A standard normal draw from two seeded uniforms (Box-Muller; portable, unlike std::normal_distribution).
double standardNormal(std::mt19937_64& rng);

/// {"position_mm": [...], "rpy_deg": [...]} of a pose.
nlohmann::ordered_json poseJson(const SimTK::Transform& X);

/// The camera for the figures (plots/vision_figures.py): intrinsics (px), image
/// size and X_WC (poseJson).
nlohmann::ordered_json cameraJson(const PinholeCamera& cam);

}  // namespace handsim
