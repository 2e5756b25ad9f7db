// A calibrated pinhole camera ([VisionGrasp]: a CCD camera with a 25 mm lens
// about 2 m from the workcell). Camera frame C: origin at the optical centre,
// z_C along the optical axis (into the scene), x_C to the right and y_C down
// in the image. Normalised image point (x, y) = (X_C / Z_C, Y_C / Z_C); pixel
// (u, v) = (fx x + cx, fy y + cy), u to the right, v down, origin at the
// top-left pixel corner.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "model/simbody.h"

namespace handsim {

struct PinholeCamera {
  double fx_px = 2500, fy_px = 2500;   ///< focal length in pixels (25 mm / 10 µm pixels)
  double cx_px = 320, cy_px = 240;     ///< principal point (px)
  int width_px = 640, height_px = 480;
  SimTK::Transform X_WC;               ///< camera pose in World
};

/// One projected point: normalised (x, y), pixel (u, v), depth Z_C (m); in_front: Z_C > 0.
struct ImagePoint {
  Eigen::Vector2d xy{0, 0}, uv_px{0, 0};
  double depth_m = 0;
  bool in_front = false;
  /// In front of the camera and inside the image rectangle [0, width) x [0, height).
  bool visible = false;
};

/// Projects p_W: p_C = X_CW p_W, (x, y) = (X/Z, Y/Z), (u, v) = (fx x + cx, fy y + cy).
/// A point at or behind the optical centre (Z_C <= 0) is not in_front (xy, uv are NaN).
ImagePoint projectPoint(const PinholeCamera& cam, const SimTK::Vec3& p_W);

/// Pixel (u, v) to the normalised image point ((u - cx) / fx, (v - cy) / fy).
Eigen::Vector2d normalisedFromPixel(const PinholeCamera& cam, const Eigen::Vector2d& uv_px);

/// A camera at p_WC looking at p_WTarget, with the image's "up" (-y_C) as close to
/// up_W as it can be. Throws std::invalid_argument when the viewing direction is
/// zero or parallel to up_W.
SimTK::Transform lookAt(const SimTK::Vec3& p_WC, const SimTK::Vec3& p_WTarget, const SimTK::Vec3& up_W);

}  // namespace handsim
