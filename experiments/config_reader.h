// Typed, located reads from one YAML config file: every error names
// file:line, the dotted key and what was expected; unknown keys suggest the
// nearest valid one. Used by the declared sections (experiments/config_schema.h)
// and by the kinds for their cross-section checks.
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

class ConfigReader {
 public:
  explicit ConfigReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& what) const {
    std::ostringstream os;
    os << source_;
    if (at && at.Mark().line >= 0) os << ":" << at.Mark().line + 1;
    os << ": " << key << ": " << what;
    throw ConfigError(os.str());
  }

  // A mapping key as text; a key that is itself a mapping or a list (YAML `? ...`) is refused.
  std::string keyName(const YAML::Node& key, const std::string& path) const {
    if (!key.IsScalar()) fail(key, path.empty() ? "(top level)" : path, "a key must be a plain name, not a mapping or a list");
    return key.Scalar();
  }

  // Every key of `node` must be in `allowed`; else name the nearest valid key.
  void checkKeys(const YAML::Node& node, const std::string& path, const std::vector<std::string>& allowed) const {
    if (!node.IsMap()) fail(node, path.empty() ? "(top level)" : path, "expected a mapping of keys");
    for (const auto& kv : node) {
      const std::string key = keyName(kv.first, path);
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string best;
      int best_d = 1 << 30;
      for (const auto& a : allowed) {
        const int d = editDistance(key, a);
        if (d < best_d) {
          best_d = d;
          best = a;
        }
      }
      fail(kv.first, join(path, key), "unknown key; did you mean '" + best + "'?");
    }
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a number");
    double v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, key, "expected a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(n, key, "expected a finite number, got '" + n.Scalar() + "'");
    return v;
  }

  double number(const YAML::Node& parent, const std::string& path, const std::string& key, double def) const {
    const YAML::Node n = parent[key];
    return n ? number(n, join(path, key)) : def;
  }

  std::string string(const YAML::Node& parent, const std::string& path, const std::string& key,
                     const std::string& def) const {
    const YAML::Node n = parent[key];
    if (!n) return def;
    if (!n.IsScalar()) fail(n, join(path, key), "expected a string");
    return n.Scalar();
  }

  std::string choice(const YAML::Node& parent, const std::string& path, const std::string& key,
                     const std::string& def, const std::vector<std::string>& options) const {
    const std::string v = string(parent, path, key, def);
    if (std::find(options.begin(), options.end(), v) == options.end()) {
      std::string list;
      for (const auto& o : options) list += (list.empty() ? "" : ", ") + o;
      fail(parent[key], join(path, key), "'" + v + "' is not one of: " + list);
    }
    return v;
  }

  /// A file path, relative paths resolved against the config's folder; must exist.
  std::string resolveFile(const YAML::Node& n, const std::string& key) const {
    if (!n || !n.IsScalar()) fail(n, key, "expected a file path");
    std::filesystem::path p(n.Scalar());
    if (p.is_relative()) p = std::filesystem::path(source_).parent_path() / p;
    std::error_code ec;
    if (!std::filesystem::exists(p, ec))
      fail(n, key, "file not found: " + p.string() + " (relative paths are resolved against the config's folder)");
    return std::filesystem::weakly_canonical(p).string();
  }

 private:
  std::string source_;
};

}  // namespace handsim
