#include "experiments/config.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "experiments/config_schema.h"
#include "experiments/experiment.h"
#include "experiments/kinds.h"
#include "model/yaml_input_check.h"
#include "model/units.h"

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


// ---- the shared sections, each key declared once ----

Section<HandConfig> handSection() {
  using H = HandConfig;
  Section<H> s;
  s.file("urdf", &H::urdf, true)
      .flag("coupled", &H::coupled, true)
      .choice("inertia", &H::inertia, "repair", {"repair", "strict"})
      .vec3("base_xyz_mm", &H::base_xyz_m, {0, 0, 0}, kMm)
      .vec3("base_rpy_deg", &H::base_rpy_rad, {0, 0, 0}, kDeg)
      .vec3("gravity_m_per_s2", &H::gravity_m_per_s2, {0, 0, -9.80665})
      .flag("joint_limits", &H::joint_limits, true)
      .num("limit_stiffness_Nm_per_rad", &H::limit_stiffness_Nm_per_rad, 1e3, Check::NonNegative);
  return s;
}

Section<InitialConfig> initialSection() {
  Section<InitialConfig> s;
  s.numberMap("q_deg", &InitialConfig::q_rad, kDeg)
      .numberMap("qdot_deg_per_s", &InitialConfig::u_rad_per_s, kDeg)
      .numberMap("q_mm", &InitialConfig::q_m, kMm)
      .numberMap("qdot_mm_per_s", &InitialConfig::u_m_per_s, kMm);
  return s;
}

Section<ControllerConfig> controllerSection() {
  using K = ControllerConfig;
  Section<TargetConfig> target;
  target.text("link", &TargetConfig::link).vec3("xyz", &TargetConfig::xyz_m, {0, 0, 0}, kMm);
  target.validate([](const ConfigReader& r, const YAML::Node& n, const std::string& p, TargetConfig& t) {
    if (t.link.empty()) r.fail(n, p + ".link", "required: the fingertip link");
    if (!n["xyz"]) r.fail(n, p + ".xyz", "required: [x, y, z] in mm, World frame");
  });
  Section<MismatchConfig> mismatch;
  mismatch.num("mass_scale", &MismatchConfig::mass_scale, 1, Check::Positive)
      .num("length_scale", &MismatchConfig::length_scale, 1, Check::Positive);
  using FS = ForceSensorConfig;
  Section<FS> sensor;
  sensor.choice("source", &FS::source, "contact", {"contact", "joint_torque"})
      .num("noise_N", &FS::noise_N, 0, Check::NonNegative)
      .num("period_s", &FS::period_s, 1e-3, Check::Positive)
      .num("lag_s", &FS::lag_s, 0, Check::NonNegative)
      .integer("seed", &FS::seed, 1, 0);
  Section<K> s;
  s.choice("kind", &K::kind, "joint_ct", {"joint_ct", "ik_cartesian", "task_space", "jacobian_transpose", "impedance", "none"})
      .optNum("omega_n_rad_per_s", &K::omega_n_rad_per_s, Check::Positive)
      .num("zeta", &K::zeta, 1, Check::Positive)
      .perJoint("kp", &K::kp)
      .perJoint("kd", &K::kd)
      .numbers("task_kp_per_s2", &K::task_kp_per_s2, {}, 1, 0, Check::NonNegative)
      .numbers("task_kd_per_s", &K::task_kd_per_s, {}, 1, 0, Check::NonNegative)
      .numbers("stiffness_N_per_m", &K::stiffness_N_per_m, {}, 1, 0, Check::NonNegative)
      .numbers("damping_N_s_per_m", &K::damping_N_s_per_m, {}, 1, 0, Check::NonNegative)
      .num("joint_damping_Nms", &K::joint_damping_Nms, 0, Check::NonNegative)
      .numbers("inertia_kg", &K::inertia_kg, {}, 1, 0, Check::Positive)
      .numbers("force_gain", &K::force_gain, {}, 1, 0, Check::NonNegative)
      .vec3("tip_force_W_N", &K::tip_force_W_N, {0, 0, 0})
      .choice("reference", &K::reference, "exponential", {"exponential", "step", "quintic"})
      .num("time_constant_s", &K::time_constant_s, 0.1, Check::Positive)
      .num("move_time_s", &K::move_time_s, 1.0, Check::Positive)
      .numberMap("targets_deg", &K::targets_rad, kDeg)
      .optSub("target_mm", &K::target, target)
      .choice("effort_limit", &K::effort_limit, "none", {"none", "urdf", "values"})
      .perJoint("effort_limit_Nm", &K::effort_limit_Nm)
      .num("null_space_damping_Nms", &K::null_space_damping_Nms, 0, Check::NonNegative)
      .sub("mismatch", &K::mismatch, mismatch)
      .sub("force_sensor", &K::force_sensor, sensor)
      .choice("force_tracking", &K::force_tracking, "none", {"none", "integral", "known_stiffness", "adaptive"})
      .optNum("environment_stiffness_N_per_m", &K::environment_stiffness_N_per_m, Check::Positive)
      .optNum("environment_position_mm", &K::environment_position_m, Check::Any, kMm)
      .num("adaptation_rate_per_s", &K::adaptation_rate_per_s, 20, Check::Positive)
      .num("adaptation_deadband_mm", &K::adaptation_deadband_m, 1e-3, Check::Positive, kMm);
  s.validate([](const ConfigReader& r, const YAML::Node& n, const std::string& p, K& c) {
    const bool joint_gains = !c.kp.empty() || !c.kd.empty();
    if (c.omega_n_rad_per_s && joint_gains)
      r.fail(n["omega_n_rad_per_s"], p + ".omega_n_rad_per_s", "give either omega_n_rad_per_s/zeta or kp/kd, not both");
    if (c.effort_limit == "values" && c.effort_limit_Nm.empty())
      r.fail(n, p + ".effort_limit_Nm", "required when effort_limit is 'values'");
    // each gain key belongs to the controller kinds that use it
    const bool task = c.kind == "task_space", jt = c.kind == "jacobian_transpose", imp = c.kind == "impedance";
    for (const char* k : {"kp", "kd"})
      if (n[k] && (task || jt || imp))
        r.fail(n[k], p + "." + k, std::string("joint gains (1/s², 1/s); kind '") + c.kind + "' takes " +
                                      (task ? "task_kp_per_s2 / task_kd_per_s" : "stiffness_N_per_m / damping_N_s_per_m") + " per task axis");
    for (const char* k : {"task_kp_per_s2", "task_kd_per_s"})
      if (n[k] && !task) r.fail(n[k], p + "." + k, "only for kind 'task_space' (kind is '" + c.kind + "')");
    for (const char* k : {"stiffness_N_per_m", "damping_N_s_per_m"})
      if (n[k] && !jt && !imp)
        r.fail(n[k], p + "." + k, "only for kinds 'jacobian_transpose' and 'impedance' (kind is '" + c.kind + "')");
    if (n["joint_damping_Nms"] && !jt)
      r.fail(n["joint_damping_Nms"], p + ".joint_damping_Nms", "only for kind 'jacobian_transpose' (kind is '" + c.kind + "')");
    for (const char* k : {"inertia_kg", "force_gain", "tip_force_W_N", "force_sensor", "force_tracking",
                          "environment_stiffness_N_per_m", "environment_position_mm", "adaptation_rate_per_s",
                          "adaptation_deadband_mm"})
      if (n[k] && !imp) r.fail(n[k], p + "." + k, "only for kind 'impedance' (kind is '" + c.kind + "')");
    if (n["null_space_damping_Nms"] && !task && !imp)
      r.fail(n["null_space_damping_Nms"], p + ".null_space_damping_Nms", "only for kinds 'task_space' and 'impedance' (kind is '" + c.kind + "')");
    const bool joint = c.kind == "joint_ct", none = c.kind == "none";
    if (n["targets_deg"] && !joint)
      r.fail(n["targets_deg"], p + ".targets_deg", "joint targets are for kind 'joint_ct' (kind is '" + c.kind + "'; Cartesian kinds take target_mm)");
    if (n["target_mm"] && (joint || none))
      r.fail(n["target_mm"], p + ".target_mm", "a fingertip target is for the Cartesian kinds (kind is '" + c.kind + "')");
    for (const char* k : {"omega_n_rad_per_s", "zeta", "kp", "kd", "reference", "time_constant_s", "move_time_s",
                          "effort_limit", "effort_limit_Nm", "mismatch"})
      if (n[k] && none) r.fail(n[k], p + "." + k, "not used by controller kind 'none'");
    // force tracking ([Seraji1997]): what each mode needs
    const bool known = c.force_tracking == "known_stiffness", adaptive = c.force_tracking == "adaptive";
    if ((known || adaptive) && !c.environment_stiffness_N_per_m)
      r.fail(n, p + ".environment_stiffness_N_per_m",
             "required for force_tracking '" + c.force_tracking + "' (N/m: " + (known ? "K_e" : "the initial estimate") + ")");
    if ((known || adaptive) && !c.environment_position_m)
      r.fail(n, p + ".environment_position_mm",
             "required for force_tracking '" + c.force_tracking + "' (mm: the environment's surface x_e on the force axis, World)");
    for (const char* k : {"environment_stiffness_N_per_m", "environment_position_mm"})
      if (n[k] && !known && !adaptive)
        r.fail(n[k], p + "." + k, "only for force_tracking 'known_stiffness' or 'adaptive' (it is '" + c.force_tracking + "')");
    for (const char* k : {"adaptation_rate_per_s", "adaptation_deadband_mm"})
      if (n[k] && !adaptive) r.fail(n[k], p + "." + k, "only for force_tracking 'adaptive' (it is '" + c.force_tracking + "')");
    if (n["omega_n_rad_per_s"] && (jt || imp))
      r.fail(n["omega_n_rad_per_s"], p + ".omega_n_rad_per_s", "kind '" + c.kind + "' takes stiffness_N_per_m / damping_N_s_per_m");
  });
  // the defaults of other controller kinds' keys are not recorded
  s.prune([](const K& c) {
    std::vector<std::string> drop;
    if (c.kind != "task_space" && c.kind != "impedance") drop.push_back("null_space_damping_Nms");
    if (c.kind != "impedance")
      for (const char* k : {"tip_force_W_N", "force_sensor", "force_tracking"}) drop.push_back(k);
    if (c.force_tracking != "adaptive")
      for (const char* k : {"adaptation_rate_per_s", "adaptation_deadband_mm"}) drop.push_back(k);
    if (c.kind != "jacobian_transpose") drop.push_back("joint_damping_Nms");
    if (c.kind != "joint_ct") drop.push_back("targets_deg");
    if (c.kind == "none")
      for (const char* k : {"zeta", "reference", "time_constant_s", "move_time_s", "effort_limit", "mismatch"}) drop.push_back(k);
    return drop;
  });
  return s;
}

Section<ContactPointConfig> contactSection() {
  using C = ContactPointConfig;
  Section<C> s;
  s.text("name", &C::name)
      .text("link", &C::link)
      .vec3("point_mm", &C::point_m, {0, 0, 0}, kMm)
      .num("radius_mm", &C::radius_m, 0, Check::NonNegative, kMm);
  s.validate([](const ConfigReader& r, const YAML::Node& n, const std::string& p, C& c) {
    if (c.link.empty()) r.fail(n, p + ".link", "required: the hand link carrying the contact point");
    if (c.name.empty()) c.name = c.link;  // absent: the link's name (CSV columns <name>_fn_N ...)
  });
  return s;
}

Section<ContactSamplingConfig> contactPointsSection() {
  using C = ContactSamplingConfig;
  Section<C> s;
  s.names("links", &C::links)
      .num("spacing_mm", &C::spacing_m, 15, Check::Positive, kMm)
      .num("sphere_radius_mm", &C::sphere_radius_m, 1, Check::Positive, kMm)
      .names("faces", &C::faces, {"+z"});
  // a bound on the number of points: a hand's link faces are centimetres, 0.1 mm makes ~1e4 a face
  s.validate([](const ConfigReader& r, const YAML::Node& n, const std::string& path, C& c) {
    if (c.spacing_m < 1e-4) r.fail(n["spacing_mm"], path + ".spacing_mm", "must be >= 0.1 (mm): every point is a contact pair");
  });
  return s;
}

Section<HandHandConfig> handHandSection() {
  using H = HandHandConfig;
  Section<LinkPairConfig> pair;
  pair.text("link1", &LinkPairConfig::link1).text("link2", &LinkPairConfig::link2);
  pair.validate([](const ConfigReader& r, const YAML::Node& n, const std::string& p, LinkPairConfig& c) {
    if (c.link1.empty() || c.link2.empty()) r.fail(n, p, "needs link1 and link2: the two links never tested");
  });
  Section<H> s;
  s.flag("enabled", &H::enabled, true)
      .num("stiffness_N_per_m", &H::stiffness_N_per_m, 1e5, Check::Positive)
      .num("damping_N_s_per_m", &H::damping_N_s_per_m, 0, Check::NonNegative)
      .num("mu", &H::mu, 0.5, Check::NonNegative)
      .integer("min_joints_apart", &H::min_joints_apart, 2, 1, 64)
      .list("exclude", &H::exclude, pair);
  return s;
}

Section<ContactModelConfig> contactModelSection() {
  using M = ContactModelConfig;
  Section<M> s;
  s.choice("law", &M::law, "linear_clamped", {"linear", "linear_clamped", "hunt_crossley"})
      .num("hc_exponent", &M::hc_exponent, 1.5, Check::Positive)
      .num("hc_c_s_per_m", &M::hc_c_s_per_m, 0, Check::NonNegative)
      .flag("friction", &M::friction, true)
      .num("transition_velocity_m_per_s", &M::transition_velocity_m_per_s, 1e-3, Check::Positive)
      .flag("broad_phase", &M::broad_phase, true)
      .optSub("hand_hand", &M::hand_hand, handHandSection());
  return s;
}

Section<IntegratorConfig> integratorSection() {
  using I = IntegratorConfig;
  Section<I> s;
  s.choice("name", &I::name, "cvode", {"cvode", "cpodes", "rk-merson"})
      .num("accuracy", &I::accuracy, 1e-6, Check::Positive)
      .integer("max_steps", &I::max_steps, 20000000, 1)
      .num("min_step_s", &I::min_step_s, 1e-14, Check::Positive)
      .num("abs_tolerance_scale", &I::abs_tolerance_scale, 1e-3, Check::Positive)
      .flag("check_accuracy", &I::check_accuracy, false);
  s.validate([](const ConfigReader& r, const YAML::Node& n, const std::string& p, I& c) {
    if (c.accuracy >= 1) r.fail(n["accuracy"], p + ".accuracy", "must be < 1");
  });
  return s;
}

template <class T>
void uniqueNames(const ConfigReader& r, const YAML::Node& list, const std::string& key, const std::vector<T>& items) {
  std::set<std::string> names;
  for (size_t i = 0; i < items.size(); ++i)
    if (!names.insert(items[i].name).second)
      r.fail(list[i], key + "." + std::to_string(i) + ".name", "duplicate name '" + items[i].name + "'");
}

// samples = duration / interval + 1; output ~ samples x (1 + 2 moving joints) x 20 B at least
void checkSampling(const ConfigReader& r, const YAML::Node& root, const Config& c) {
  if (c.sample_interval_s > c.duration_s)
    r.fail(root["sample_interval_s"], "sample_interval_s", "is longer than duration_s");
  const double samples = c.duration_s / c.sample_interval_s + 1;
  if (samples > kMaxSamplesPerRun) {
    std::ostringstream os;
    os.precision(3);
    os << "duration_s / sample_interval_s asks for " << samples << " samples (estimated trajectory.csv >= "
       << samples * 3 * 20 / 1e9 << " GB); at most " << kMaxSamplesPerRun << " samples per run";
    r.fail(root["sample_interval_s"] ? root["sample_interval_s"] : root["duration_s"], "sample_interval_s", os.str());
  }
}

Section<Config> configSection() {
  Section<OutputConfig> output;
  output.flag("plots", &OutputConfig::plots, true);
  Section<Config> s;
  s.sub("hand", &Config::hand, handSection())
      .sub("initial", &Config::initial, initialSection())
      .sub("controller", &Config::controller, controllerSection())
      .list("objects", &Config::objects, objectSection())
      .list("contacts", &Config::contacts, contactSection())
      .sub("contact_points", &Config::contact_points, contactPointsSection())
      .sub("contact_model", &Config::contact_model, contactModelSection())
      .sub("integrator", &Config::integrator, integratorSection())
      .num("duration_s", &Config::duration_s, 1.0, Check::Positive)
      .num("sample_interval_s", &Config::sample_interval_s, 1e-3, Check::Positive)
      .sub("output", &Config::output, output);
  return s;
}

const Section<Config>& configSections() {
  static const Section<Config> s = configSection();
  return s;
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


// The kind's sections: known anywhere (for "did you mean"), used by this kind, or refused naming it.
void checkTopLevel(const ConfigReader& r, const YAML::Node& root, const ExperimentKind& kind) {
  std::vector<std::string> known{"kind", "sweep"}, used{"kind", "sweep", kind.name()};
  for (const auto& k : configSections().keys()) known.push_back(k);
  for (const auto& k : kindNames()) known.push_back(k);
  for (const auto& k : kind.sharedSections()) used.push_back(k);
  r.checkKeys(root, "", known);
  for (const auto& kv : root) {
    const std::string key = r.keyName(kv.first, "");
    if (std::find(used.begin(), used.end(), key) == used.end())
      r.fail(kv.first, key, "not used by kind '" + kind.name() + "'");
  }
  for (const std::string& dotted : kind.unusedKeys()) {
    YAML::Node n = root;
    std::stringstream ss(dotted);
    bool present = true;
    for (std::string part; present && std::getline(ss, part, '.');) {
      const YAML::Node& cur = n;  // const access: reading never inserts
      if (!cur.IsMap() || !cur[part]) present = false;
      else n.reset(cur[part]);
    }
    if (present) r.fail(n, dotted, "not used by kind '" + kind.name() + "'");
  }
}

}  // namespace

Config parseConfig(const YAML::Node& root, const std::string& source) {
  ConfigReader r(source);
  if (!root || !root.IsMap()) r.fail(root, "(top level)", "expected a mapping of sections");
  Config c;
  c.source = source;
  c.input = root;
  if (root["kind"]) {
    if (!root["kind"].IsScalar()) r.fail(root["kind"], "kind", "expected a kind name");
    c.kind = root["kind"].Scalar();
  }
  c.experiment = findKind(c.kind);
  if (!c.experiment) {
    std::string list;
    for (const auto& k : kindNames()) list += (list.empty() ? "" : ", ") + k;
    r.fail(root["kind"], "kind", "'" + c.kind + "' is not one of: " + list);
  }
  const ExperimentKind& kind = *c.experiment;
  checkTopLevel(r, root, kind);
  const std::vector<std::string> used = kind.sharedSections();
  if (!root["hand"] && std::count(used.begin(), used.end(), "hand")) r.fail(root, "hand", "required section (hand.urdf)");
  c.record = YAML::Node(YAML::NodeType::Map);
  c.record["kind"] = c.kind;
  const YAML::Node shared = configSections().parse(r, root, "", c, &used);
  for (const auto& kv : shared) c.record[kv.first] = kv.second;
  // keys the kind does not use were refused when given; their defaults are not recorded
  for (const std::string& dotted : kind.unusedKeys()) {
    const size_t dot = dotted.rfind('.');
    YAML::Node sec = c.record[dotted.substr(0, dot)];
    if (sec.IsMap()) sec.remove(dotted.substr(dot + 1));
  }
  uniqueNames(r, root["objects"], "objects", c.objects);
  uniqueNames(r, root["contacts"], "contacts", c.contacts);
  checkSampling(r, root, c);
  YAML::Node own;
  c.own = kind.parseOwn(r, root[kind.name()], own);
  if (own && own.IsMap()) c.record[kind.name()] = own;
  kind.check(r, root, c);
  if (root["sweep"]) c.sweep = parseSweep(r, root["sweep"]);
  return c;
}

std::string locatedMessage(const Config& cfg, const std::string& key, const std::string& what) {
  YAML::Node n = cfg.input;
  int line = -1;
  std::stringstream ss(key);
  for (std::string part; n && std::getline(ss, part, '.');) {
    YAML::Node next;
    const YAML::Node& cur = n;  // const access: reading never inserts (runs may share no state)
    const bool digits = !part.empty() && std::all_of(part.begin(), part.end(), ::isdigit);
    if (cur.IsSequence() && digits && std::stoul(part) < cur.size()) next.reset(cur[std::stoul(part)]);
    else if (cur.IsMap() && cur[part]) next.reset(cur[part]);
    else break;
    n.reset(next);
    if (n.Mark().line >= 0) line = n.Mark().line;
  }
  return cfg.source + (line >= 0 ? ":" + std::to_string(line + 1) : "") + ": " + key + ": " + what;
}

Config loadConfig(const std::string& path) {
  YAML::Node root = readConfigYaml(path);
  // a run's meta.json: its resolved config
  if (root.IsMap() && root["handsim_version"] && root["config"] && root["config"].IsMap()) root = root["config"];
  return parseConfig(root, path);
}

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
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path + ": is a folder, expected a YAML config file");
  std::ifstream in(path, std::ios::binary);
  // a bound on the size: configs are kilobytes
  constexpr std::uintmax_t kMaxConfigBytes = 16u << 20;
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > kMaxConfigBytes)
    throw ConfigError(path + ": " + std::to_string(bytes) + " bytes: a config is at most " + std::to_string(kMaxConfigBytes) + " bytes");
  if (!in) throw ConfigError(path + ": cannot open the config file");
  std::ostringstream whole;
  whole << in.rdbuf();
  const std::string text = whole.str();
  if (const std::string dup = findYamlInputError(text); !dup.empty()) throw ConfigError(path + ":" + dup);
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": cannot read: " + e.what());
  }
}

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

// A YAML scalar as JSON: true/false, an integer, a number, else a string.
nlohmann::ordered_json scalarJson(const std::string& s) {
  if (s == "true") return true;
  if (s == "false") return false;
  long long i = 0;
  const char* end = s.data() + s.size();
  auto ri = std::from_chars(s.data(), end, i);
  if (!s.empty() && ri.ec == std::errc() && ri.ptr == end) return i;
  double d = 0;
  auto rd = std::from_chars(s.data(), end, d);
  if (!s.empty() && rd.ec == std::errc() && rd.ptr == end && std::isfinite(d)) return d;
  return s;
}

nlohmann::ordered_json yamlJson(const YAML::Node& n) {
  if (n.IsMap()) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (const auto& kv : n) j[kv.first.as<std::string>()] = yamlJson(kv.second);
    return j;
  }
  if (n.IsSequence()) {
    nlohmann::ordered_json j = nlohmann::ordered_json::array();
    for (const auto& e : n) j.push_back(yamlJson(e));
    return j;
  }
  if (n.IsScalar()) return scalarJson(n.Scalar());
  return nullptr;
}

}  // namespace

std::string configToJson(const Config& c) { return yamlJson(c.record).dump(2); }

std::string configToYaml(const Config& c) {
  YAML::Emitter out;
  out << c.record;
  return std::string("# resolved config of this run (every default, absolute paths): handsim run on it reproduces the run\n") +
         out.c_str() + "\n";
}

}  // namespace handsim
