// Declare once: every config key is one Field of a Section: its key, its
// default as written in a file (degrees, mm), its check, and where it lands
// (SI) in the struct. From that one list come the accepted keys (an unknown key
// names the nearest valid one), the parse, and the resolved record: the section
// with every default filled in and file paths made absolute, itself a valid
// config (meta.json's "config", DIR/config.yaml). A default is parsed by the
// same code as a value from the file, so re-reading the record gives the same
// doubles, bit for bit.
#pragma once
#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "experiments/config_reader.h"
#include "experiments/csv_writer.h"

namespace handsim {

/// Range checks of numeric fields.
enum class Check { Any, Positive, NonNegative };

template <class T>
class Section {
 public:
  /// Parses `value` (the input node, or the default when absent) into `out`;
  /// returns the node to record (the value itself, or a resolved form).
  using Read = std::function<YAML::Node(const ConfigReader&, const YAML::Node& value, const std::string& key, T& out)>;
  /// Cross-field check after all fields: the section node, its path, the result.
  using Validate = std::function<void(const ConfigReader&, const YAML::Node& n, const std::string& path, T& out)>;

  /// A field: absent keys use `def` (an undefined node: no default, nothing recorded).
  Section& field(const std::string& key, YAML::Node def, Read read) {
    fields_.push_back({key, std::move(def), std::move(read)});
    return *this;
  }
  Section& validate(Validate v) {
    validators_.push_back(std::move(v));
    return *this;
  }
  /// Drops keys from the record that the parsed values make irrelevant (e.g.
  /// the gains of another controller kind), so the record stays valid input.
  using Prune = std::function<std::vector<std::string>(const T& out)>;
  Section& prune(Prune p) {
    prune_ = std::move(p);
    return *this;
  }

  /// A number × scale into `m` (def in file units).
  template <class M>
  Section& num(const std::string& key, M T::*m, double def, Check c = Check::Any, double scale = 1) {
    return field(key, YAML::Node(formatDouble(def)), [m, c, scale](const ConfigReader& r, const YAML::Node& v, const std::string& k, T& o) {
      o.*m = checked(r, v, k, c) * scale;
      return v;
    });
  }
  /// An optional number (no default: absent leaves it empty).
  Section& optNum(const std::string& key, std::optional<double> T::*m, Check c = Check::Any, double scale = 1) {
    return field(key, YAML::Node(), [m, c, scale](const ConfigReader& r, const YAML::Node& v, const std::string& k, T& o) {
      o.*m = checked(r, v, k, c) * scale;
      return v;
    });
  }
  /// An integer in [min, max] (every count is bounded: the bound is in the message).
  template <class M>
  Section& integer(const std::string& key, M T::*m, long def, long min, long max = 1000000000000000L) {
    return field(key, YAML::Node(std::to_string(def)), [m, min, max](const ConfigReader& r, const YAML::Node& v, const std::string& k, T& o) {
      const double x = r.number(v, k);
      if (x < static_cast<double>(min) || x != std::floor(x) || x > static_cast<double>(max))
        r.fail(v, k, "must be an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " + formatDouble(x));
      o.*m = static_cast<M>(x);
      return v;
    });
  }
  Section& flag(const std::string& key, bool T::*m, bool def) {
    return field(key, YAML::Node(def ? "true" : "false"), [m](const ConfigReader& r, const YAML::Node& v, const std::string& k, T& o) {
      try {
        o.*m = v.as<bool>();
      } catch (const YAML::Exception&) {
        r.fail(v, k, "expected true or false, got '" + (v.IsScalar() ? v.Scalar() : std::string("a ") + "non-scalar") + "'");
      }
      return v;
    });
  }
  /// One of `options` (def "" : no default).
  Section& choice(const std::string& key, std::string T::*m, const std::string& def, std::vector<std::string> options) {
    return field(key, def.empty() ? YAML::Node() : YAML::Node(def),
                 [m, options](const ConfigReader& r, const YAML::Node& v, const std::string& k, T& o) {
                   const std::string s = scalar(r, v, k);
                   if (!options.empty() && std::find(options.begin(), options.end(), s) == options.end()) {
                     std::string list;
                     for (const auto& x : options) list += (list.empty() ? "" : ", ") + x;
                     r.fail(v, k, "'" + s + "' is not one of: " + list);
                   }
                   o.*m = s;
                   return v;
                 });
  }
  /// A non-empty string (def "": no default).
  Section& text(const std::string& key, std::string T::*m, const std::string& def = "") { return choice(key, m, def, {}); }
  /// [x, y, z] × scale.
  Section& vec3(const std::string& key, Vec3d T::*m, Vec3d def, double scale = 1) {
    YAML::Node d(YAML::NodeType::Sequence);
    for (double x : def) d.push_back(formatDouble(x));
    d.SetStyle(YAML::EmitterStyle::Flow);
    return field(key, d, [m, scale](const ConfigReader& r, const YAML::Node& v, const std::string& k, T& o) {
      if (!v.IsSequence() || v.size() != 3) r.fail(v, k, "expected a list of 3 numbers");
      for (int i = 0; i < 3; ++i) (o.*m)[i] = scale * r.number(v[i], k + "[" + std::to_string(i) + "]");
      return v;
    });
  }
  /// A list of numbers × scale (any length >= 1; `size` > 0 fixes it).
  Section& numbers(const std::string& key, std::vector<double> T::*m, std::vector<double> def, double scale = 1,
                   size_t size = 0, Check c = Check::Any) {
    YAML::Node d(YAML::NodeType::Sequence);
    for (double x : def) d.push_back(formatDouble(x));
    d.SetStyle(YAML::EmitterStyle::Flow);
    return field(key, def.empty() ? YAML::Node() : d,
                 [m, scale, size, c](const ConfigReader& r, const YAML::Node& v, const std::string& k, T& o) {
                   (o.*m).clear();
                   if (v.IsScalar() && size <= 1) {  // one number: a list of one
                     (o.*m).push_back(checked(r, v, k, c) * scale);
                     return v;
                   }
                   if (!v.IsSequence() || v.size() == 0 || (size > 0 && v.size() != size))
                     r.fail(v, k, size ? "expected a list of " + std::to_string(size) + " numbers" : "expected a number or a list of numbers");
                   for (size_t i = 0; i < v.size(); ++i) (o.*m).push_back(checked(r, v[i], k, c) * scale);
                   return v;
                 });
  }
  /// A mapping name: number × scale (default: empty).
  Section& numberMap(const std::string& key, std::map<std::string, double> T::*m, double scale = 1) {
    YAML::Node d(YAML::NodeType::Map);
    d.SetStyle(YAML::EmitterStyle::Flow);
    return field(key, d, [m, scale](const ConfigReader& r, const YAML::Node& v, const std::string& k, T& o) {
      if (!v.IsMap()) r.fail(v, k, "expected a mapping name: value");
      (o.*m).clear();
      for (const auto& kv : v) {
        const std::string name = r.keyName(kv.first, k);
        (o.*m)[name] = scale * r.number(kv.second, k + "." + name);
      }
      return v;
    });
  }
  /// One number for every joint, or a mapping joint: number (no default).
  Section& perJoint(const std::string& key, PerJoint T::*m, double scale = 1) {
    return field(key, YAML::Node(), [m, scale](const ConfigReader& r, const YAML::Node& v, const std::string& k, T& o) {
      PerJoint pj;
      if (v.IsScalar()) {
        pj.all = r.number(v, k) * scale;
      } else {
        if (!v.IsMap()) r.fail(v, k, "expected a number or a mapping joint: number");
        for (const auto& kv : v) {
          const std::string name = r.keyName(kv.first, k);
          pj.by_joint[name] = scale * r.number(kv.second, k + "." + name);
        }
      }
      o.*m = pj;
      return v;
    });
  }
  /// A mapping name: text (default: empty).
  Section& textMap(const std::string& key, std::map<std::string, std::string> T::*m) {
    YAML::Node d(YAML::NodeType::Map);
    d.SetStyle(YAML::EmitterStyle::Flow);
    return field(key, d, [m](const ConfigReader& r, const YAML::Node& v, const std::string& k, T& o) {
      if (!v.IsMap()) r.fail(v, k, "expected a mapping name: text");
      (o.*m).clear();
      for (const auto& kv : v) {
        const std::string name = r.keyName(kv.first, k);
        (o.*m)[name] = scalar(r, kv.second, k + "." + name);
      }
      return v;
    });
  }
  /// A list of non-empty names.
  Section& names(const std::string& key, std::vector<std::string> T::*m, std::vector<std::string> def = {}) {
    YAML::Node d(YAML::NodeType::Sequence);
    for (const auto& x : def) d.push_back(x);
    d.SetStyle(YAML::EmitterStyle::Flow);
    return field(key, d, [m](const ConfigReader& r, const YAML::Node& v, const std::string& k, T& o) {
      if (!v.IsSequence()) r.fail(v, k, "expected a list of names");
      (o.*m).clear();
      for (const auto& e : v) (o.*m).push_back(scalar(r, e, k));
      return v;
    });
  }
  /// A file path relative to the config's folder; recorded absolute. Without
  /// `required` an absent key leaves `m` empty.
  Section& file(const std::string& key, std::string T::*m, bool required) {
    const std::string k0 = key;
    field(key, YAML::Node(), [m](const ConfigReader& r, const YAML::Node& v, const std::string& k, T& o) {
      o.*m = r.resolveFile(v, k);
      return YAML::Node(o.*m);
    });
    if (required)
      validate([m, k0](const ConfigReader& r, const YAML::Node& n, const std::string& path, T& o) {
        if ((o.*m).empty()) r.fail(n, ConfigReader::join(path, k0), "required: a file path");
      });
    return *this;
  }
  /// A nested section (absent: all its defaults).
  template <class U>
  Section& sub(const std::string& key, U T::*m, const Section<U>& s) {
    return field(key, YAML::Node(YAML::NodeType::Map), [m, s](const ConfigReader& r, const YAML::Node& v, const std::string& k, T& o) {
      return s.parse(r, v, k, o.*m);
    });
  }
  /// An optional nested section (absent: empty, nothing recorded).
  template <class U>
  Section& optSub(const std::string& key, std::optional<U> T::*m, const Section<U>& s) {
    return field(key, YAML::Node(), [m, s](const ConfigReader& r, const YAML::Node& v, const std::string& k, T& o) {
      U u{};
      YAML::Node rec = s.parse(r, v, k, u);
      o.*m = u;
      return rec;
    });
  }
  /// A list of nested sections (default: empty), element paths key.0, key.1, ...
  template <class U>
  Section& list(const std::string& key, std::vector<U> T::*m, const Section<U>& s) {
    return field(key, YAML::Node(YAML::NodeType::Sequence), [m, s](const ConfigReader& r, const YAML::Node& v, const std::string& k, T& o) {
      if (!v.IsSequence()) r.fail(v, k, "expected a list");
      YAML::Node rec(YAML::NodeType::Sequence);
      (o.*m).clear();
      for (size_t i = 0; i < v.size(); ++i) {
        U u{};
        rec.push_back(s.parse(r, v[i], k + "." + std::to_string(i), u));
        (o.*m).push_back(std::move(u));
      }
      return rec;
    });
  }

  std::vector<std::string> keys() const {
    std::vector<std::string> k;
    for (const auto& f : fields_) k.push_back(f.key);
    return k;
  }

  /// Parses section `n` (absent: all defaults) at dotted `path` into `out`;
  /// returns the resolved record. Throws ConfigError "file:line: path.key: what".
  /// With `only`, just those fields are read and recorded (the caller has
  /// checked the keys).
  YAML::Node parse(const ConfigReader& r, const YAML::Node& n, const std::string& path, T& out,
                   const std::vector<std::string>* only = nullptr) const {
    const YAML::Node in = n && !n.IsNull() ? n : YAML::Node(YAML::NodeType::Map);
    if (!only) r.checkKeys(in, path, keys());
    YAML::Node rec(YAML::NodeType::Map);
    for (const auto& f : fields_) {
      if (only && std::find(only->begin(), only->end(), f.key) == only->end()) continue;
      const YAML::Node given = in[f.key];
      const YAML::Node v = given ? given : YAML::Clone(f.def);
      if (!v.IsDefined() || (v.IsNull() && !given)) continue;
      rec[f.key] = f.read(r, v, ConfigReader::join(path, f.key), out);
    }
    for (const auto& check : validators_) check(r, in, path, out);
    if (prune_)
      for (const std::string& k : prune_(out))
        if (!in[k]) rec.remove(k);
    return rec;
  }

  static std::string scalar(const ConfigReader& r, const YAML::Node& v, const std::string& k) {
    if (!v.IsScalar() || v.Scalar().empty()) r.fail(v, k, "expected a non-empty string");
    return v.Scalar();
  }
  static double checked(const ConfigReader& r, const YAML::Node& v, const std::string& k, Check c) {
    const double x = r.number(v, k);
    if (c == Check::Positive && !(x > 0)) r.fail(v, k, "must be > 0");
    if (c == Check::NonNegative && !(x >= 0)) r.fail(v, k, "must be >= 0");
    return x;
  }

 private:
  struct Field {
    std::string key;
    YAML::Node def;
    Read read;
  };
  std::vector<Field> fields_;
  std::vector<Validate> validators_;
  Prune prune_;
};

}  // namespace handsim
