#include "experiments/config.h"

#include "experiments/config_reader.h"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

namespace handsim {

int editDistance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

namespace {

constexpr double kDeg = M_PI / 180;
constexpr double kMm = 1e-3;


HandConfig parseHand(const ConfigReader& r, const YAML::Node& n) {
  r.checkKeys(n, "hand", {"urdf", "coupled", "base_xyz_mm", "base_rpy_deg", "gravity_m_per_s2", "joint_limits",
                          "limit_stiffness_Nm_per_rad"});
  HandConfig h;
  h.urdf = r.resolvePath(n, "hand", "urdf");
  h.coupled = r.boolean(n, "hand", "coupled", true);
  h.base_xyz_m = r.vec3(n, "hand", "base_xyz_mm", {0, 0, 0}, kMm);
  h.base_rpy_rad = r.vec3(n, "hand", "base_rpy_deg", {0, 0, 0}, kDeg);
  h.gravity_m_per_s2 = r.vec3(n, "hand", "gravity_m_per_s2", h.gravity_m_per_s2, 1.0);
  h.joint_limits = r.boolean(n, "hand", "joint_limits", true);
  h.limit_stiffness_Nm_per_rad = r.nonNegative(n, "hand", "limit_stiffness_Nm_per_rad", 1e3);
  return h;
}

ControllerConfig parseController(const ConfigReader& r, const YAML::Node& n) {
  const std::string p = "controller";
  r.checkKeys(n, p, {"kind", "omega_n_rad_per_s", "zeta", "kp", "kd", "reference", "time_constant_s", "move_time_s",
                     "targets_deg", "target_mm", "effort_limit", "effort_limit_Nm", "mismatch",
                     "null_space_damping_Nms"});
  ControllerConfig c;
  c.kind = r.choice(n, p, "kind", c.kind, {"joint_ct", "ik_cartesian", "task_space", "jacobian_transpose", "none"});
  if (n["omega_n_rad_per_s"]) c.omega_n_rad_per_s = r.positive(n, p, "omega_n_rad_per_s", 1);
  c.zeta = r.positive(n, p, "zeta", c.zeta);
  c.kp = r.perJoint(n, p, "kp");
  c.kd = r.perJoint(n, p, "kd");
  if (c.omega_n_rad_per_s && (!c.kp.empty() || !c.kd.empty()))
    r.fail(n["omega_n_rad_per_s"], p + ".omega_n_rad_per_s", "give either omega_n_rad_per_s/zeta or kp/kd, not both");
  c.reference = r.choice(n, p, "reference", c.reference, {"exponential", "step", "quintic"});
  c.time_constant_s = r.positive(n, p, "time_constant_s", c.time_constant_s);
  c.move_time_s = r.positive(n, p, "move_time_s", c.move_time_s);
  c.targets_rad = r.numberMap(n, p, "targets_deg", kDeg);
  if (const YAML::Node t = n["target_mm"]) {
    r.checkKeys(t, p + ".target_mm", {"link", "xyz"});
    c.target_link = r.string(t, p + ".target_mm", "link", "");
    if (c.target_link.empty()) r.fail(t, p + ".target_mm.link", "required: the fingertip link");
    if (!t["xyz"]) r.fail(t, p + ".target_mm.xyz", "required: [x, y, z] in mm, World frame");
    c.target_xyz_m = r.vec3(t, p + ".target_mm", "xyz", {0, 0, 0}, kMm);
  }
  c.null_space_damping_Nms = r.nonNegative(n, p, "null_space_damping_Nms", 0);
  c.effort_limit = r.choice(n, p, "effort_limit", c.effort_limit, {"none", "urdf", "values"});
  c.effort_limit_Nm = r.perJoint(n, p, "effort_limit_Nm");
  if (c.effort_limit == "values" && c.effort_limit_Nm.empty())
    r.fail(n, p + ".effort_limit_Nm", "required when effort_limit is 'values'");
  if (const YAML::Node m = n["mismatch"]) {
    r.checkKeys(m, p + ".mismatch", {"mass_scale", "length_scale"});
    c.mass_scale = r.positive(m, p + ".mismatch", "mass_scale", 1.0);
    c.length_scale = r.positive(m, p + ".mismatch", "length_scale", 1.0);
  }
  return c;
}

// objects.N: every shape, `name` required (unique), `mu` a number, `material` a label.
ObjectSchema runObjectSchema() {
  ObjectSchema schema;
  schema.shapes = {"half_space", "box", "sphere", "cylinder", "mesh"};
  schema.optional_keys = {"name", "fixed", "normal", "mass_kg", "mu", "material"};
  return schema;
}

ContactPointConfig parseContact(const ConfigReader& r, const YAML::Node& n, const std::string& p) {
  r.checkKeys(n, p, {"name", "link", "point_mm", "radius_mm"});
  ContactPointConfig c;
  c.link = r.string(n, p, "link", "");
  if (c.link.empty()) r.fail(n, p + ".link", "required: the hand link carrying the contact point");
  c.name = r.string(n, p, "name", c.link);
  c.point_m = r.vec3(n, p, "point_mm", c.point_m, kMm);
  c.radius_m = r.nonNegative(n, p, "radius_mm", 0) * kMm;
  return c;
}

void parseValues(const ConfigReader& r, const YAML::Node& n, const std::string& p, SweepParameter& sp) {
  const int kinds = (n["values"] ? 1 : 0) + (n["range"] ? 1 : 0) + (n["log_range"] ? 1 : 0);
  if (kinds != 1) r.fail(n, p, "give exactly one of values, range, log_range");
  if (const YAML::Node v = n["values"]) {
    if (!v.IsSequence() || v.size() == 0) r.fail(v, p + ".values", "expected a non-empty list");
    for (const auto& x : v) {
      if (!x.IsScalar()) r.fail(x, p + ".values", "expected scalars");
      sp.values.push_back(x.Scalar());
    }
    return;
  }
  sp.is_range = true;
  sp.log = static_cast<bool>(n["log_range"]);
  const std::string key = sp.log ? "log_range" : "range";
  const YAML::Node rg = n[key];
  r.checkKeys(rg, p + "." + key, {"from", "to", "num"});
  if (!rg["from"] || !rg["to"] || !rg["num"]) r.fail(rg, p + "." + key, "needs from, to and num");
  sp.from = r.number(rg, p + "." + key, "from", NAN);
  sp.to = r.number(rg, p + "." + key, "to", NAN);
  const double numd = r.number(rg, p + "." + key, "num", 0);
  if (numd < 1 || numd != std::floor(numd) || numd > 1e12) r.fail(rg["num"], p + "." + key + ".num", "must be a positive integer");
  sp.num = static_cast<size_t>(numd);
  if (sp.log && !(sp.from > 0 && sp.to > 0)) r.fail(rg, p + "." + key, "log_range needs from > 0 and to > 0");
}

SweepConfig parseSweep(const ConfigReader& r, const YAML::Node& n) {
  r.checkKeys(n, "sweep", {"mode", "parameters"});
  SweepConfig s;
  s.present = true;
  s.mode = r.choice(n, "sweep", "mode", s.mode, {"product", "zip"});
  const YAML::Node ps = n["parameters"];
  if (!ps || !ps.IsSequence() || ps.size() == 0) r.fail(n, "sweep.parameters", "expected a non-empty list");
  for (size_t i = 0; i < ps.size(); ++i) {
    const std::string p = "sweep.parameters." + std::to_string(i);
    r.checkKeys(ps[i], p, {"path", "values", "range", "log_range"});
    SweepParameter sp;
    sp.path = r.string(ps[i], p, "path", "");
    if (sp.path.empty()) r.fail(ps[i], p + ".path", "required: a dotted config path");
    if (sp.path.rfind("sweep", 0) == 0) r.fail(ps[i], p + ".path", "cannot sweep the sweep section");
    parseValues(r, ps[i], p, sp);
    s.parameters.push_back(sp);
  }
  if (s.mode == "zip")
    for (const auto& sp : s.parameters)
      if (sp.size() != s.parameters[0].size())
        r.fail(ps, "sweep.parameters", "zip mode needs lists of equal length ('" + sp.path + "' differs)");
  return s;
}

}  // namespace

std::string SweepParameter::value(size_t i) const {
  if (!is_range) return values.at(i);
  const double f = num == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(num - 1);
  // log: 10^(log10 from + f (log10 to - log10 from)) (exact at powers of ten); linear: from + f (to - from)
  const double v = log ? std::pow(10.0, std::log10(from) + f * (std::log10(to) - std::log10(from)))
                       : from + f * (to - from);
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

YAML::Node readConfigYaml(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw ConfigError(path + ": config file not found");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": cannot read: " + e.what());
  }
}

Config parseConfig(const YAML::Node& root, const std::string& source) {
  ConfigReader r(source);
  if (!root || !root.IsMap()) r.fail(root, "(top level)", "expected a mapping of sections");
  r.checkKeys(root, "", {"hand", "initial", "controller", "objects", "contacts", "contact_model", "integrator", "duration_s",
                         "sample_interval_s", "output", "sweep"});
  Config c;
  c.source = source;
  if (!root["hand"]) r.fail(root, "hand", "required section (hand.urdf)");
  c.hand = parseHand(r, root["hand"]);
  if (const YAML::Node in = root["initial"]) {
    r.checkKeys(in, "initial", {"q_deg", "qdot_deg_per_s"});
    c.initial_q_rad = r.numberMap(in, "initial", "q_deg", kDeg);
    c.initial_u_rad_per_s = r.numberMap(in, "initial", "qdot_deg_per_s", kDeg);
  }
  if (root["controller"]) c.controller = parseController(r, root["controller"]);
  if (const YAML::Node objs = root["objects"]) {
    if (!objs.IsSequence()) r.fail(objs, "objects", "expected a list");
    std::set<std::string> names;
    for (size_t i = 0; i < objs.size(); ++i) {
      c.objects.push_back(parseObjectConfig(r, objs[i], "objects." + std::to_string(i), runObjectSchema()));
      if (!names.insert(c.objects.back().name).second)
        r.fail(objs[i], "objects." + std::to_string(i) + ".name", "duplicate name '" + c.objects.back().name + "'");
    }
  }
  if (const YAML::Node cs = root["contacts"]) {
    if (!cs.IsSequence()) r.fail(cs, "contacts", "expected a list");
    std::set<std::string> names;
    for (size_t i = 0; i < cs.size(); ++i) {
      c.contacts.push_back(parseContact(r, cs[i], "contacts." + std::to_string(i)));
      if (!names.insert(c.contacts.back().name).second)
        r.fail(cs[i], "contacts." + std::to_string(i) + ".name", "duplicate name '" + c.contacts.back().name + "'");
    }
  }
  if (!c.objects.empty() && c.contacts.empty()) r.fail(root["objects"], "contacts", "objects given but no contact points on the hand");
  if (const YAML::Node cm = root["contact_model"]) {
    const std::string p = "contact_model";
    r.checkKeys(cm, p, {"law", "hc_exponent", "hc_c_s_per_m", "friction", "transition_velocity_m_per_s"});
    ContactModelConfig& m = c.contact_model;
    m.law = r.choice(cm, p, "law", m.law, {"linear", "linear_clamped", "hunt_crossley"});
    m.hc_exponent = r.positive(cm, p, "hc_exponent", m.hc_exponent);
    m.hc_c_s_per_m = r.nonNegative(cm, p, "hc_c_s_per_m", m.hc_c_s_per_m);
    m.friction = r.boolean(cm, p, "friction", m.friction);
    m.transition_velocity_m_per_s = r.positive(cm, p, "transition_velocity_m_per_s", m.transition_velocity_m_per_s);
  }
  if (const YAML::Node ig = root["integrator"]) {
    r.checkKeys(ig, "integrator", {"name", "accuracy", "max_steps", "min_step_s"});
    c.integrator.name = r.choice(ig, "integrator", "name", c.integrator.name, {"cvode", "cpodes", "rk-merson"});
    c.integrator.accuracy = r.positive(ig, "integrator", "accuracy", c.integrator.accuracy);
    if (c.integrator.accuracy >= 1) r.fail(ig["accuracy"], "integrator.accuracy", "must be < 1");
    const double max_steps = r.positive(ig, "integrator", "max_steps", static_cast<double>(c.integrator.max_steps));
    if (max_steps != std::floor(max_steps) || max_steps > 1e15)
      r.fail(ig["max_steps"], "integrator.max_steps", "must be a positive integer");
    c.integrator.max_steps = static_cast<long>(max_steps);
    c.integrator.min_step_s = r.positive(ig, "integrator", "min_step_s", c.integrator.min_step_s);
  }
  c.duration_s = r.positive(root, "", "duration_s", c.duration_s);
  c.sample_interval_s = r.positive(root, "", "sample_interval_s", c.sample_interval_s);
  if (c.sample_interval_s > c.duration_s)
    r.fail(root["sample_interval_s"], "sample_interval_s", "is longer than duration_s");
  // samples = duration / interval + 1; output ~ samples x (1 + 2 moving joints) x 20 B at least
  const double samples = c.duration_s / c.sample_interval_s + 1;
  if (samples > kMaxSamplesPerRun) {
    std::ostringstream os;
    os.precision(3);
    os << "duration_s / sample_interval_s asks for " << samples << " samples (estimated trajectory.csv >= "
       << samples * 3 * 20 / 1e9 << " GB); at most " << kMaxSamplesPerRun << " samples per run";
    r.fail(root["sample_interval_s"] ? root["sample_interval_s"] : root["duration_s"], "sample_interval_s", os.str());
  }
  if (const YAML::Node o = root["output"]) {
    r.checkKeys(o, "output", {"plots"});
    c.output.plots = r.boolean(o, "output", "plots", true);
  }
  if (root["sweep"]) c.sweep = parseSweep(r, root["sweep"]);
  return c;
}

Config loadConfig(const std::string& path) { return parseConfig(readConfigYaml(path), path); }

void setConfigPath(YAML::Node& root, const std::string& path, const YAML::Node& value) {
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  if (parts.empty()) throw ConfigError("sweep path is empty");
  YAML::Node n = root;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next;
    if (n.IsSequence()) {
      const bool digits = !parts[i].empty() && std::all_of(parts[i].begin(), parts[i].end(), ::isdigit);
      const size_t idx = digits ? std::stoul(parts[i]) : n.size();
      if (idx >= n.size()) throw ConfigError("sweep path '" + path + "': no element '" + parts[i] + "'");
      next.reset(n[idx]);
    } else if (n.IsMap() && n[parts[i]]) {
      next.reset(n[parts[i]]);
    } else if (n.IsMap() || n.IsNull()) {
      n[parts[i]] = YAML::Node(YAML::NodeType::Map);  // create intermediate sections
      next.reset(n[parts[i]]);
    } else {
      throw ConfigError("sweep path '" + path + "': '" + parts[i] + "' is not a section");
    }
    n.reset(next);
  }
  if (n.IsSequence()) {
    const size_t idx = std::stoul(parts.back());
    if (idx >= n.size()) throw ConfigError("sweep path '" + path + "': no element '" + parts.back() + "'");
    n[idx] = value;
  } else {
    n[parts.back()] = value;
  }
}

namespace {
nlohmann::ordered_json perJointJson(const PerJoint& p) {
  if (p.all) return *p.all;
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& [k, v] : p.by_joint) j[k] = v;
  return j;
}
}  // namespace

std::string configToJson(const Config& c) {
  using nlohmann::ordered_json;
  ordered_json j;
  j["source"] = c.source;
  j["hand"] = {{"urdf", c.hand.urdf},
               {"coupled", c.hand.coupled},
               {"base_xyz_m", c.hand.base_xyz_m},
               {"base_rpy_rad", c.hand.base_rpy_rad},
               {"gravity_m_per_s2", c.hand.gravity_m_per_s2},
               {"joint_limits", c.hand.joint_limits},
               {"limit_stiffness_Nm_per_rad", c.hand.limit_stiffness_Nm_per_rad}};
  j["initial"] = {{"q_rad", c.initial_q_rad}, {"qdot_rad_per_s", c.initial_u_rad_per_s}};
  const ControllerConfig& k = c.controller;
  ordered_json kj;
  kj["kind"] = k.kind;
  if (k.omega_n_rad_per_s) {
    kj["omega_n_rad_per_s"] = *k.omega_n_rad_per_s;
    kj["zeta"] = k.zeta;
  } else {
    kj["kp"] = perJointJson(k.kp);
    kj["kd"] = perJointJson(k.kd);
  }
  kj["reference"] = k.reference;
  kj["time_constant_s"] = k.time_constant_s;
  kj["move_time_s"] = k.move_time_s;
  kj["targets_rad"] = k.targets_rad;
  if (k.target_xyz_m) kj["target"] = {{"link", k.target_link}, {"xyz_m", *k.target_xyz_m}};
  kj["null_space_damping_Nms"] = k.null_space_damping_Nms;
  kj["effort_limit"] = k.effort_limit;
  if (k.effort_limit == "values") kj["effort_limit_Nm"] = perJointJson(k.effort_limit_Nm);
  kj["mismatch"] = {{"mass_scale", k.mass_scale}, {"length_scale", k.length_scale}};
  j["controller"] = kj;
  ordered_json objs = ordered_json::array();
  for (const auto& o : c.objects) {
    ordered_json oj = {{"name", o.name}, {"shape", o.shape}, {"fixed", o.fixed}, {"position_m", o.position_m},
                       {"rpy_rad", o.rpy_rad}, {"normal", o.normal}, {"size_m", o.size_m}, {"radius_m", o.radius_m},
                       {"length_m", o.length_m}, {"mass_kg", o.mass_kg}, {"stiffness_N_per_m", o.stiffness_N_per_m},
                       {"damping_N_s_per_m", o.damping_N_s_per_m}, {"mu", o.mu}, {"material", o.material}};
    if (o.shape == "mesh") {
      oj["mesh_file"] = o.mesh_file;
      oj["mesh_scale_to_m"] = o.mesh_scale_to_m;
    }
    objs.push_back(oj);
  }
  j["objects"] = objs;
  ordered_json cs = ordered_json::array();
  for (const auto& p : c.contacts)
    cs.push_back({{"name", p.name}, {"link", p.link}, {"point_m", p.point_m}, {"radius_m", p.radius_m}});
  j["contacts"] = cs;
  const ContactModelConfig& cm = c.contact_model;
  j["contact_model"] = {{"law", cm.law}, {"hc_exponent", cm.hc_exponent}, {"hc_c_s_per_m", cm.hc_c_s_per_m},
                        {"friction", cm.friction}, {"transition_velocity_m_per_s", cm.transition_velocity_m_per_s}};
  j["integrator"] = {{"name", c.integrator.name}, {"accuracy", c.integrator.accuracy},
                     {"max_steps", c.integrator.max_steps}, {"min_step_s", c.integrator.min_step_s}};
  j["duration_s"] = c.duration_s;
  j["sample_interval_s"] = c.sample_interval_s;
  j["output"] = {{"plots", c.output.plots}};
  return j.dump(2);
}

}  // namespace handsim
