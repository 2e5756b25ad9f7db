// Error type for bad model input (URDF files, joint/link names, options).
#pragma once
#include <stdexcept>
#include <string>

namespace handsim {

/// Thrown on bad model input. The message names the file and the element.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace handsim
