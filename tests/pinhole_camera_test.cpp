// The pinhole camera (perception/pinhole_camera.h) against a hand-computed case,
// and lookAt against its definition (optical axis on the target, image up).
#include "perception/pinhole_camera.h"

#include <gtest/gtest.h>

#include <cmath>

namespace handsim {
namespace {

constexpr double kTol = 1e-12;

TEST(PinholeCamera, ProjectsAHandComputedPoint) {
  PinholeCamera cam;
  cam.fx_px = 2500;
  cam.fy_px = 2400;
  cam.cx_px = 320;
  cam.cy_px = 240;
  // camera 2 m behind the World origin along -z_W, axes aligned with World
  cam.X_WC = SimTK::Transform(SimTK::Vec3(0, 0, -2));
  // p_C = (0.1, -0.05, 2.5): x = 0.04, y = -0.02, u = 2500 * 0.04 + 320 = 420, v = 2400 * -0.02 + 240 = 192
  const ImagePoint ip = projectPoint(cam, SimTK::Vec3(0.1, -0.05, 0.5));
  EXPECT_TRUE(ip.in_front);
  EXPECT_TRUE(ip.visible);
  EXPECT_NEAR(ip.depth_m, 2.5, kTol);
  EXPECT_NEAR(ip.xy[0], 0.04, kTol);
  EXPECT_NEAR(ip.xy[1], -0.02, kTol);
  EXPECT_NEAR(ip.uv_px[0], 420, 1e-9);
  EXPECT_NEAR(ip.uv_px[1], 192, 1e-9);
  EXPECT_NEAR((normalisedFromPixel(cam, ip.uv_px) - ip.xy).norm(), 0, kTol);
  // behind the camera; in front but outside the 640 x 480 image
  EXPECT_FALSE(projectPoint(cam, SimTK::Vec3(0, 0, -3)).in_front);
  const ImagePoint off = projectPoint(cam, SimTK::Vec3(1, 0, 0));  // u = 2500 * 0.5 + 320
  EXPECT_TRUE(off.in_front);
  EXPECT_FALSE(off.visible);
}

TEST(PinholeCamera, LookAtPutsTheTargetOnTheOpticalAxisWithUpUp) {
  const SimTK::Vec3 p_WC(2, -1, 1.5), target(0.1, 0.2, 0.05), up(0, 0, 1);
  PinholeCamera cam;
  cam.X_WC = lookAt(p_WC, target, up);
  // the target projects to the principal point; a point above it projects higher (smaller v)
  const ImagePoint t = projectPoint(cam, target);
  EXPECT_NEAR(t.uv_px[0], cam.cx_px, 1e-9);
  EXPECT_NEAR(t.uv_px[1], cam.cy_px, 1e-9);
  EXPECT_NEAR(t.depth_m, (target - p_WC).norm(), kTol);
  EXPECT_LT(projectPoint(cam, target + SimTK::Vec3(0, 0, 0.1)).uv_px[1], cam.cy_px);
  EXPECT_THROW(lookAt(p_WC, p_WC, up), std::invalid_argument);
  EXPECT_THROW(lookAt(SimTK::Vec3(0, 0, 2), SimTK::Vec3(0, 0, 0), up), std::invalid_argument);
}

}  // namespace
}  // namespace handsim
