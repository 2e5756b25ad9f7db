// libFuzzer target: parseUrdfString rejects (ModelError) or accepts, never crashes.
#include <cstddef>
#include <cstdint>
#include <string>

#include "model/model_error.h"
#include "model/urdf_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  try {
    handsim::parseUrdfString(xml, "<fuzz>", "/nonexistent");
  } catch (const handsim::ModelError&) {
  }
  return 0;
}
