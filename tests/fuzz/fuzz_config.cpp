// libFuzzer target: a YAML config is parsed (parseConfig) or rejected with
// ConfigError, never crashes. YAML syntax errors are rejected by yaml-cpp first,
// as readConfigYaml does.
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "experiments/config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const YAML::Exception&) {
    return 0;
  }
  try {
    handsim::parseConfig(root, HANDSIM_FUZZ_CONFIG_SOURCE);
  } catch (const handsim::ConfigError&) {
  }
  return 0;
}
