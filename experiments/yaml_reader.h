// Typed, located YAML reads shared by the teleop and tendon-grasp drivers
// (the same checks and messages as the grasp driver's): numbers, positive and
// non-negative values, strings, booleans, 3-vectors, name lists, file paths
// resolved against the config's folder, and unknown-key detection.
#pragma once
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/config.h"

namespace handsim {

/// Typed, located reads from one YAML file: every error is a ConfigError
/// "file:line: key: what" (line of the offending node); unknown keys suggest the nearest valid one.
class YamlReader {
 public:
  explicit YamlReader(std::string source) : source_(std::move(source)) {}
  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& what) const {
    std::ostringstream os;
    os << source_;
    if (at && at.Mark().line >= 0) os << ":" << at.Mark().line + 1;
    os << ": " << key << ": " << what;
    throw ConfigError(os.str());
  }
  void keys(const YAML::Node& n, const std::string& path, const std::vector<std::string>& allowed) const {
    if (!n.IsMap()) fail(n, path.empty() ? "(top level)" : path, "expected a mapping of keys");
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
      std::string best;
      int bd = 1 << 30;
      for (const auto& a : allowed)
        if (editDistance(k, a) < bd) bd = editDistance(k, a), best = a;
      fail(kv.first, join(path, k), "unknown key; did you mean '" + best + "'?");
    }
  }
  static std::string join(const std::string& p, const std::string& k) { return p.empty() ? k : p + "." + k; }
  double num(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a number");
    double v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, key, "expected a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(n, key, "expected a finite number");
    return v;
  }
  void pos(const YAML::Node& p, const std::string& path, const std::string& k, double& out, double scale = 1) const {
    if (!p[k]) return;
    out = num(p[k], join(path, k)) * scale;
    if (!(out > 0)) fail(p[k], join(path, k), "must be > 0");
  }
  void nonneg(const YAML::Node& p, const std::string& path, const std::string& k, double& out, double scale = 1) const {
    if (!p[k]) return;
    out = num(p[k], join(path, k)) * scale;
    if (!(out >= 0)) fail(p[k], join(path, k), "must be >= 0");
  }
  void str(const YAML::Node& p, const std::string& path, const std::string& k, std::string& out) const {
    if (!p[k]) return;
    if (!p[k].IsScalar() || p[k].Scalar().empty()) fail(p[k], join(path, k), "expected a non-empty string");
    out = p[k].Scalar();
  }
  void boolean(const YAML::Node& p, const std::string& path, const std::string& k, bool& out) const {
    if (!p[k]) return;
    try {
      out = p[k].as<bool>();
    } catch (const YAML::Exception&) {
      fail(p[k], join(path, k), "expected true or false");
    }
  }
  void vec3(const YAML::Node& p, const std::string& path, const std::string& k, Vec3d& out, double scale) const {
    if (!p[k]) return;
    const YAML::Node n = p[k];
    if (!n.IsSequence() || n.size() != 3) fail(n, join(path, k), "expected a list of 3 numbers");
    for (int i = 0; i < 3; ++i) out[i] = num(n[i], join(path, k)) * scale;
  }
  void strings(const YAML::Node& p, const std::string& path, const std::string& k, std::vector<std::string>& out) const {
    if (!p[k]) return;
    if (!p[k].IsSequence()) fail(p[k], join(path, k), "expected a list of names");
    out.clear();
    for (const auto& e : p[k]) {
      if (!e.IsScalar() || e.Scalar().empty()) fail(e, join(path, k), "expected a non-empty name");
      out.push_back(e.Scalar());
    }
  }
  std::string file(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a file path");
    std::filesystem::path f(n.Scalar());
    if (f.is_relative()) f = std::filesystem::path(source_).parent_path() / f;
    if (!std::filesystem::exists(f)) fail(n, key, "file not found: " + f.string() + " (relative paths are resolved against the config's folder)");
    return std::filesystem::weakly_canonical(f).string();
  }

 private:
  std::string source_;
};

}  // namespace handsim
