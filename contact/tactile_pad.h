// A tactile pad on a hand link: a rectangle in the link frame L (origin o_L, unit axes
// u_L, v_L, size a × b), covered by a grid of taxels of pitch h (n_u × n_v cells, the
// taxel centres at the cell centres). What a taxel reads is the normal force the
// contact model puts on the pad: each contact of the pad's link whose point lies over the
// pad (within `depth_m` of its plane) has its normal force split among the four taxel
// centres around it by bilinear weights (clamped to the border taxels), so the taxels'
// forces sum to the contacts' normal forces and their centre of pressure is the
// contacts' own (exactly, inside the centres' hull). Shear: the tangential forces, split
// the same way, as optional in-plane components.
// Frames: L the link frame, W World. Units: SI (N, m).
#pragma once
#include <string>
#include <vector>

#include "contact/contact_force.h"

namespace handsim {

struct TactilePad {
  std::string name, link;
  SimTK::Vec3 o_L{0};                ///< pad corner (u = v = 0), link frame
  SimTK::UnitVec3 u_L{1, 0, 0};      ///< first edge direction
  SimTK::UnitVec3 v_L{0, 1, 0};      ///< second edge direction (made orthogonal to u_L)
  double size_u_m = 0.02, size_v_m = 0.02;
  double pitch_m = 0.005;            ///< taxel pitch: n_u = ceil(size_u / pitch) cells
  double depth_m = 0.003;            ///< a contact point within this of the pad plane is on the pad
};

/// One pad's reading at one instant.
struct TactileReading {
  int n_u = 0, n_v = 0;
  std::vector<double> fn_N;          ///< per taxel (row-major: index i_u * n_v + i_v), >= 0 for a clamped law
  std::vector<SimTK::Vec2> shear_N;  ///< per taxel: tangential force in (u, v)
  double total_fn_N = 0;
  SimTK::Vec2 cop_uv_m{NAN, NAN};    ///< centre of pressure in pad coordinates (NaN with no force)
  double contact_area_m2 = 0;        ///< taxels with fn > threshold, times the cell area
};

/// Throws std::invalid_argument naming the pad: empty name or link, non-positive sizes,
/// pitch or depth, parallel axes, more than 1e6 taxels.
void validatePad(const TactilePad& pad);

/// The pad's taxel grid size (n_u, n_v).
std::pair<int, int> padGrid(const TactilePad& pad);

/// The pad's reading from the contact reports (ContactModel::report and/or
/// handHandReport) whose point is on `pad.link` (point_link[k] names report k's link):
/// X_WL the link's pose. threshold_N: a taxel counts towards the contact area above it.
TactileReading readPad(const TactilePad& pad, const SimTK::Transform& X_WL, const std::vector<ContactReport>& reports,
                       const std::vector<std::string>& point_link, double threshold_N = 0);

}  // namespace handsim
