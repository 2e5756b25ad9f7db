#include "perception/pinhole_camera.h"

#include <cmath>
#include <stdexcept>

namespace handsim {

ImagePoint projectPoint(const PinholeCamera& cam, const SimTK::Vec3& p_W) {
  ImagePoint ip;
  const SimTK::Vec3 p_C = ~cam.X_WC * p_W;
  ip.depth_m = p_C[2];
  ip.in_front = p_C[2] > 0;
  if (!ip.in_front) {
    ip.xy = ip.uv_px = Eigen::Vector2d::Constant(NAN);
    return ip;
  }
  // perspective division, then the intrinsics
  ip.xy = {p_C[0] / p_C[2], p_C[1] / p_C[2]};
  ip.uv_px = {cam.fx_px * ip.xy[0] + cam.cx_px, cam.fy_px * ip.xy[1] + cam.cy_px};
  ip.visible = ip.uv_px[0] >= 0 && ip.uv_px[0] < cam.width_px && ip.uv_px[1] >= 0 && ip.uv_px[1] < cam.height_px;
  return ip;
}

Eigen::Vector2d normalisedFromPixel(const PinholeCamera& cam, const Eigen::Vector2d& uv_px) {
  return {(uv_px[0] - cam.cx_px) / cam.fx_px, (uv_px[1] - cam.cy_px) / cam.fy_px};
}

SimTK::Transform lookAt(const SimTK::Vec3& p_WC, const SimTK::Vec3& p_WTarget, const SimTK::Vec3& up_W) {
  const SimTK::Vec3 view = p_WTarget - p_WC;
  if (view.norm() == 0) throw std::invalid_argument("lookAt: the camera is at its target");
  // z_C along the view, x_C = z_C x up (to the right), y_C = z_C x x_C (down in the image)
  const SimTK::Vec3 z = view / view.norm();
  SimTK::Vec3 x = SimTK::cross(z, up_W);
  if (x.norm() < 1e-12) throw std::invalid_argument("lookAt: the view direction is parallel to up");
  x /= x.norm();
  const SimTK::Vec3 y = SimTK::cross(z, x);
  SimTK::Mat33 R;
  for (int i = 0; i < 3; ++i) R(i, 0) = x[i], R(i, 1) = y[i], R(i, 2) = z[i];
  return SimTK::Transform(SimTK::Rotation(R, true), p_WC);
}

}  // namespace handsim
