// The planar finger's inertial values as written in model/hands/planar_finger.urdf
// (uniform rods), for the closed-form twin (model/planar_dynamics.h): one copy for every test.
#pragma once
#include "model/planar_dynamics.h"

namespace handsim::testing {

/// m1, m2 (kg), lc1 = lc2 = 25 mm, I1, I2 (kg m², central), l1 = 50 mm; gravity g (m/s²) along -y.
inline PlanarFingerInertia planarFingerInertia(double g_m_per_s2 = 9.80665) {
  PlanarFingerInertia p;
  p.l1_m = 0.05;
  p.m1_kg = 0.062139;
  p.m2_kg = 0.041377;
  p.lc1_m = 0.025;
  p.lc2_m = 0.025;
  p.I1_kgm2 = 1.2945625e-05;
  p.I2_kgm2 = 8.6202083e-06;
  p.g_m_per_s2 = g_m_per_s2;
  return p;
}

}  // namespace handsim::testing
