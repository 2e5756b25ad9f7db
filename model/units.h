// Units of the config files and plots; SI inside: a config value in mm or degrees times
// kMm or kDeg is in m or rad, and an SI value divided by them is in mm or degrees.
#pragma once
#include <cmath>

namespace handsim {

constexpr double kMm = 1e-3;          ///< m per mm
constexpr double kDeg = M_PI / 180;   ///< rad per degree

}  // namespace handsim
