// The shared located config reader (experiments/config_reader.h) in the
// out-parameter style of the grasp, teleop and tendon-grasp parsers: a key
// that is absent leaves `out` as it is; every error is a ConfigError
// "file:line: key: what", unknown keys suggest the nearest valid one.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "experiments/config_reader.h"

namespace handsim {

class YamlReader : public ConfigReader {
 public:
  using ConfigReader::ConfigReader;
  void keys(const YAML::Node& n, const std::string& path, const std::vector<std::string>& allowed) const {
    checkKeys(n, path, allowed);
  }
  double num(const YAML::Node& n, const std::string& key) const { return number(n, key); }
  void num(const YAML::Node& p, const std::string& path, const std::string& k, double& out, double scale = 1) const {
    if (p[k]) out = number(p[k], join(path, k)) * scale;
  }
  void pos(const YAML::Node& p, const std::string& path, const std::string& k, double& out, double scale = 1) const {
    if (p[k]) out = positive(p, path, k, 0) * scale;
  }
  void nonneg(const YAML::Node& p, const std::string& path, const std::string& k, double& out, double scale = 1) const {
    if (p[k]) out = nonNegative(p, path, k, 0) * scale;
  }
  void str(const YAML::Node& p, const std::string& path, const std::string& k, std::string& out) const {
    if (!p[k]) return;
    out = string(p, path, k, "");
    if (out.empty()) fail(p[k], join(path, k), "expected a non-empty string");
  }
  void boolean(const YAML::Node& p, const std::string& path, const std::string& k, bool& out) const {
    out = ConfigReader::boolean(p, path, k, out);
  }
  void vec3(const YAML::Node& p, const std::string& path, const std::string& k, Vec3d& out, double scale) const {
    out = ConfigReader::vec3(p, path, k, out, scale);
  }
  void perJoint(const YAML::Node& p, const std::string& path, const std::string& k, std::map<std::string, double>& out,
                double scale) const {
    if (p[k]) out = numberMap(p, path, k, scale);
  }
  void strings(const YAML::Node& p, const std::string& path, const std::string& k, std::vector<std::string>& out) const {
    if (p[k]) out = ConfigReader::strings(p, path, k);
  }
  std::string file(const YAML::Node& n, const std::string& key) const { return resolveFile(n, key); }
};

}  // namespace handsim
