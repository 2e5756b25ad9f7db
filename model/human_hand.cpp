#include "model/human_hand.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "model/yaml_input_check.h"
#include "model/units.h"

namespace handsim {

namespace {

constexpr double kRangeTol_rad = 1e-12;

const char* const kJointNames[4] = {"metacarpal", "proximal", "distal", "abduction"};

std::string fmtDeg(double rad) {
  std::ostringstream os;
  os.precision(6);
  os << rad / kDeg << "°";
  return os.str();
}

void requireFinite(const HumanFingerAngles& q) {
  const double v[4] = {q.metacarpal_rad, q.proximal_rad, q.distal_rad, q.abduction_rad};
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(v[i]))
      throw std::invalid_argument(std::string("human finger angle '") + kJointNames[i] + "' is not finite");
}

std::string join(const std::string& path, const std::string& key) { return path + "." + key; }

[[noreturn]] void fail(const std::string& where, const YAML::Node& at, const std::string& key,
                       const std::string& what) {
  std::ostringstream os;
  os << where;
  if (at && at.Mark().line >= 0) os << ":" << at.Mark().line + 1;
  os << ": " << key << ": " << what;
  throw std::invalid_argument(os.str());
}

double readNumber(const std::string& where, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) fail(where, n, key, "expected a number");
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(where, n, key, "expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail(where, n, key, "expected a finite number");
  return v;
}

double readLength(const std::string& where, const YAML::Node& parent, const std::string& path,
                  const std::string& key, double def_m) {
  const YAML::Node n = parent[key];
  if (!n) return def_m;
  const double v = readNumber(where, n, join(path, key));
  if (v <= 0) fail(where, n, join(path, key), "expected a positive length in mm");
  return v * kMm;
}

std::vector<double> readList(const std::string& where, const YAML::Node& n, const std::string& key, size_t size) {
  if (!n.IsSequence() || n.size() != size)
    fail(where, n, key, "expected a list of " + std::to_string(size) + " numbers");
  std::vector<double> out;
  for (size_t i = 0; i < size; ++i) out.push_back(readNumber(where, n[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

AngleRange readRange(const std::string& where, const YAML::Node& parent, const std::string& path,
                     const std::string& key, AngleRange def) {
  const YAML::Node n = parent[key];
  if (!n) return def;
  const std::vector<double> v = readList(where, n, join(path, key), 2);
  if (!(v[0] < v[1])) fail(where, n, join(path, key), "expected [min, max] with min < max (degrees)");
  return {v[0] * kDeg, v[1] * kDeg};
}

}  // namespace

const char* humanFingerName(HumanFinger f) {
  switch (f) {
    case HumanFinger::Thumb: return "thumb";
    case HumanFinger::Index: return "index";
    case HumanFinger::Middle: return "middle";
    case HumanFinger::Ring: return "ring";
  }
  return "?";
}

HumanHandParams::HumanHandParams() {
  finger(HumanFinger::Thumb).p_HhBase_m = Eigen::Vector3d(35, 25, -10) * kMm;
  finger(HumanFinger::Index).p_HhBase_m = Eigen::Vector3d(22, 85, 0) * kMm;
  finger(HumanFinger::Middle).p_HhBase_m = Eigen::Vector3d(0, 90, 0) * kMm;
  finger(HumanFinger::Ring).p_HhBase_m = Eigen::Vector3d(-20, 85, 0) * kMm;
}

Eigen::Vector2d humanFingertipInPlane(const HumanFingerParams& p, const HumanFingerAngles& q) {
  requireFinite(q);
  const double a1 = q.metacarpal_rad, a2 = a1 + q.proximal_rad, a3 = a2 + q.distal_rad;
  // (s, h) = Σ l_i (cos, sin)(cumulative flexion)
  return {p.metacarpal_m * std::cos(a1) + p.proximal_m * std::cos(a2) + p.distal_m * std::cos(a3),
          p.metacarpal_m * std::sin(a1) + p.proximal_m * std::sin(a2) + p.distal_m * std::sin(a3)};
}

Eigen::Vector3d humanFingertipInHand(const HumanFingerParams& p, const HumanFingerAngles& q) {
  const Eigen::Vector2d sh = humanFingertipInPlane(p, q);
  // p_Hh = r_k + (sin θka s, cos θka s, h)
  return p.p_HhBase_m + Eigen::Vector3d(std::sin(q.abduction_rad) * sh.x(), std::cos(q.abduction_rad) * sh.x(), sh.y());
}

double humanFingerOpenLength(const HumanFingerParams& p) { return p.metacarpal_m + p.proximal_m + p.distal_m; }

std::vector<std::string> humanRangeViolations(const HumanFingerParams& p, HumanFinger f, const HumanFingerAngles& q) {
  const double v[4] = {q.metacarpal_rad, q.proximal_rad, q.distal_rad, q.abduction_rad};
  const AngleRange r[4] = {p.metacarpal_range, p.proximal_range, p.distal_range, p.abduction_range};
  std::vector<std::string> out;
  for (int i = 0; i < 4; ++i) {
    if (std::isfinite(v[i]) && v[i] >= r[i].min_rad - kRangeTol_rad && v[i] <= r[i].max_rad + kRangeTol_rad) continue;
    out.push_back(std::string(humanFingerName(f)) + "." + kJointNames[i] + " = " + fmtDeg(v[i]) + " outside [" +
                  fmtDeg(r[i].min_rad) + ", " + fmtDeg(r[i].max_rad) + "]");
  }
  return out;
}

HumanHandParams humanHandFromYaml(const YAML::Node& node, const std::string& where) {
  HumanHandParams hand;
  if (!node || node.IsNull()) return hand;
  if (!node.IsMap()) fail(where, node, "(top level)", "expected a mapping of fingers (thumb, index, middle, ring)");
  const std::vector<std::string> finger_keys = {"thumb", "index", "middle", "ring"};
  const std::vector<std::string> keys = {"metacarpal_mm",         "proximal_mm",        "distal_mm",
                                         "base_mm",               "metacarpal_range_deg", "proximal_range_deg",
                                         "distal_range_deg",      "abduction_range_deg"};
  for (const auto& kv : node) {
    const std::string name = kv.first.as<std::string>();
    int k = -1;
    for (int i = 0; i < kHumanFingerCount; ++i)
      if (finger_keys[i] == name) k = i;
    if (k < 0) fail(where, kv.first, name, "unknown finger; expected one of thumb, index, middle, ring");
    const YAML::Node fn = kv.second;
    if (!fn.IsMap()) fail(where, fn, name, "expected a mapping of finger parameters");
    for (const auto& fk : fn) {
      const std::string key = fk.first.as<std::string>();
      if (std::find(keys.begin(), keys.end(), key) == keys.end())
        fail(where, fk.first, join(name, key),
             "unknown key; expected metacarpal_mm, proximal_mm, distal_mm, base_mm or "
             "<metacarpal|proximal|distal|abduction>_range_deg");
    }
    HumanFingerParams& p = hand.fingers[k];
    p.metacarpal_m = readLength(where, fn, name, "metacarpal_mm", p.metacarpal_m);
    p.proximal_m = readLength(where, fn, name, "proximal_mm", p.proximal_m);
    p.distal_m = readLength(where, fn, name, "distal_mm", p.distal_m);
    if (fn["base_mm"]) {
      const std::vector<double> b = readList(where, fn["base_mm"], join(name, "base_mm"), 3);
      p.p_HhBase_m = Eigen::Vector3d(b[0], b[1], b[2]) * kMm;
    }
    p.metacarpal_range = readRange(where, fn, name, "metacarpal_range_deg", p.metacarpal_range);
    p.proximal_range = readRange(where, fn, name, "proximal_range_deg", p.proximal_range);
    p.distal_range = readRange(where, fn, name, "distal_range_deg", p.distal_range);
    p.abduction_range = readRange(where, fn, name, "abduction_range_deg", p.abduction_range);
  }
  return hand;
}

HumanHandParams loadHumanHandYaml(const std::string& path) {
  YAML::Node root;
  try {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw YAML::BadFile(path);
    std::ostringstream whole;
    whole << in.rdbuf();
    if (const std::string dup = findYamlInputError(whole.str()); !dup.empty()) throw std::invalid_argument(path + ":" + dup);
    root = YAML::Load(whole.str());
  } catch (const YAML::BadFile&) {
    throw std::invalid_argument(path + ": cannot read the human hand file");
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(path + ": YAML parse error: " + e.what());
  }
  return humanHandFromYaml(root, path);
}

}  // namespace handsim
