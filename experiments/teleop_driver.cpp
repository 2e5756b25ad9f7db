#include "experiments/teleop_driver.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "contact/contact_force.h"
#include "contact/contact_object.h"
#include "contact/integrators.h"
#include "contact/link_contact_points.h"
#include "control/computed_torque.h"
#include "experiments/atomic_file.h"
#include "experiments/csv_writer.h"
#include "experiments/yaml_reader.h"
#include "model/model_error.h"
#include "model/urdf_loader.h"

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace handsim {

namespace {

constexpr double kDeg = M_PI / 180;
constexpr double kMm = 1e-3;

SimTK::Vec3 vec(const Vec3d& v) { return {v[0], v[1], v[2]}; }
SimTK::Rotation rpy(const Vec3d& r) {
  return SimTK::Rotation(SimTK::SpaceRotationSequence, r[0], SimTK::XAxis, r[1], SimTK::YAxis, r[2], SimTK::ZAxis);
}

[[noreturn]] void fail(const TeleopConfig& cfg, const std::string& key, const std::string& what) {
  throw ConfigError(cfg.source + ": " + key + ": " + what);
}

// object: one fixed solid named "object", its own mu; the contact-point keys are teleop's.
ObjectSchema teleopObjectSchema() {
  ObjectSchema schema = solidObjectSchema();
  schema.defaults.material = "object";
  schema.defaults.mu = 0.5;
  schema.optional_keys = {"mu"};
  schema.caller_keys = {"contact_links", "spacing_mm", "sphere_radius_mm"};
  return schema;
}

constexpr BarrettFinger kFingers[3] = {BarrettFinger::F1, BarrettFinger::F2, BarrettFinger::F3};
const char* kFingerKey[3] = {"f1", "f2", "f3"};

}  // namespace

TeleopConfig parseTeleopConfig(const YAML::Node& root, const std::string& source) {
  TeleopConfig c;
  c.source = source;
  YamlReader r(source);
  r.keys(root, "", {"hand", "human_hand", "recording", "mapping", "reference", "controller", "object", "integrator",
                    "duration_s", "sample_interval_s"});
  const YAML::Node h = root["hand"];
  if (!h) r.fail(root, "hand", "required");
  r.keys(h, "hand", {"urdf", "coupled", "base_xyz_mm", "base_rpy_deg", "gravity_m_per_s2", "joint_limits"});
  if (!h["urdf"]) r.fail(h, "hand.urdf", "required: a file path");
  c.hand.urdf = r.file(h["urdf"], "hand.urdf");
  r.boolean(h, "hand", "coupled", c.hand.coupled);
  if (!c.hand.coupled) r.fail(h["coupled"], "hand.coupled", "teleop drives the coupled BarrettHand: must be true");
  r.vec3(h, "hand", "base_xyz_mm", c.hand.base_xyz_m, kMm);
  r.vec3(h, "hand", "base_rpy_deg", c.hand.base_rpy_rad, kDeg);
  r.vec3(h, "hand", "gravity_m_per_s2", c.hand.gravity_m_per_s2, 1);
  r.boolean(h, "hand", "joint_limits", c.hand.joint_limits);
  if (root["human_hand"]) c.human_hand = r.file(root["human_hand"], "human_hand");
  if (!root["recording"]) r.fail(root, "recording", "required: a CSV of human joint angles");
  c.recording = r.file(root["recording"], "recording");
  if (const YAML::Node m = root["mapping"]) {
    r.keys(m, "mapping", {"projection", "force_display_scale", "force_moment_arm_mm"});
    std::string p = "exact";
    r.str(m, "mapping", "projection", p);
    if (p == "exact") c.projection = PathProjectionMethod::kExactNearest;
    else if (p == "circle") c.projection = PathProjectionMethod::kCircleVertical;
    else r.fail(m["projection"], "mapping.projection", "'" + p + "' is not one of: exact, circle");
    r.nonneg(m, "mapping", "force_display_scale", c.force_display_scale);
    r.pos(m, "mapping", "force_moment_arm_mm", c.force_moment_arm_m, kMm);
  }
  if (const YAML::Node f = root["reference"]) {
    r.keys(f, "reference", {"frame_stride"});
    if (f["frame_stride"]) {
      const double s = r.num(f["frame_stride"], "reference.frame_stride");
      if (s < 1 || s != std::floor(s)) r.fail(f["frame_stride"], "reference.frame_stride", "must be an integer >= 1");
      c.frame_stride = static_cast<int>(s);
    }
  }
  if (const YAML::Node k = root["controller"]) {
    r.keys(k, "controller", {"omega_n_rad_per_s", "zeta", "torque_limits"});
    r.pos(k, "controller", "omega_n_rad_per_s", c.omega_n_rad_per_s);
    r.pos(k, "controller", "zeta", c.zeta);
    std::string lim = "none";
    r.str(k, "controller", "torque_limits", lim);
    if (lim != "none" && lim != "urdf") r.fail(k["torque_limits"], "controller.torque_limits", "'" + lim + "' is not one of: none, urdf");
    c.torque_limits = lim == "urdf";
  }
  if (const YAML::Node o = root["object"]) {
    TeleopObjectConfig ob;
    ob.object = parseObjectConfig(r, o, "object", teleopObjectSchema());
    r.strings(o, "object", "contact_links", ob.contact_links);
    r.pos(o, "object", "spacing_mm", ob.spacing_m, kMm);
    r.pos(o, "object", "sphere_radius_mm", ob.sphere_radius_m, kMm);
    c.object = ob;
  }
  if (const YAML::Node i = root["integrator"]) {
    r.keys(i, "integrator", {"name", "accuracy"});
    r.str(i, "integrator", "name", c.integrator);
    try {
      integratorFromName(c.integrator);
    } catch (const std::invalid_argument& e) {
      r.fail(i["name"], "integrator.name", e.what());
    }
    r.pos(i, "integrator", "accuracy", c.accuracy);
  }
  r.pos(root, "", "duration_s", c.duration_s);
  r.pos(root, "", "sample_interval_s", c.sample_interval_s);
  return c;
}

TeleopConfig loadTeleopConfig(const std::string& path) { return parseTeleopConfig(readConfigYaml(path), path); }

std::vector<HumanRecordingFrame> loadHumanRecording(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot read the recording");
  const std::vector<std::string> want = humanFrameColumns();
  std::vector<int> col(want.size() + 1, -1);  // time_s, then the frame columns
  std::vector<HumanRecordingFrame> out;
  std::string line;
  int lineno = 0;
  bool header = false;
  auto split = [](const std::string& s) {
    std::vector<std::string> f;
    std::stringstream ss(s);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    return f;
  };
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> f = split(line);
    const std::string where = path + ":" + std::to_string(lineno) + ": ";
    if (!header) {
      header = true;
      for (size_t k = 0; k < f.size(); ++k) {
        if (f[k] == "time_s") col[0] = static_cast<int>(k);
        for (size_t w = 0; w < want.size(); ++w)
          if (f[k] == want[w]) col[w + 1] = static_cast<int>(k);
      }
      if (col[0] < 0) throw ConfigError(where + "time_s: missing column");
      for (size_t w = 0; w < want.size(); ++w)
        if (col[w + 1] < 0) throw ConfigError(where + want[w] + ": missing column");
      continue;
    }
    auto value = [&](size_t w) {
      const std::string& name = w == 0 ? std::string("time_s") : want[w - 1];
      const int k = col[w];
      if (k >= static_cast<int>(f.size())) throw ConfigError(where + name + ": missing value");
      size_t used = 0;
      double v = 0;
      try {
        v = std::stod(f[k], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != f[k].size() || !std::isfinite(v))
        throw ConfigError(where + name + ": expected a finite number, got '" + f[k] + "'");
      return v;
    };
    HumanRecordingFrame fr;
    fr.time_s = value(0);
    if (!out.empty() && !(fr.time_s > out.back().time_s)) throw ConfigError(where + "time_s: must increase strictly");
    std::array<double, 4 * kHumanFingerCount> deg{};
    for (size_t w = 0; w < want.size(); ++w) deg[w] = value(w + 1);
    fr.frame = humanFrameFromDegrees(deg);
    out.push_back(fr);
  }
  if (out.size() < 2) throw ConfigError(path + ": recording: expected at least 2 frames");
  return out;
}

TeleopOutcome runTeleop(const TeleopConfig& cfg, const std::string& out_dir) {
  const auto wall0 = std::chrono::steady_clock::now();
  TeleopOutcome out;
  const std::vector<HumanRecordingFrame> rec = loadHumanRecording(cfg.recording);
  HumanHandParams human;
  if (!cfg.human_hand.empty()) {
    try {
      human = loadHumanHandYaml(cfg.human_hand);
    } catch (const std::invalid_argument& e) {
      fail(cfg, "human_hand", e.what());
    }
  }
  const BarrettGeometry g;
  TelemanipulationOptions to;
  to.projection = cfg.projection;
  const Telemanipulation tm = makeTelemanipulation(g, human, to);

  // Map every frame; a frame maps to (spread, proximal F1, F2, F3) = the actuated q.
  std::vector<TeleopMapping> maps;
  for (const auto& fr : rec) {
    maps.push_back(mapHumanFrame(tm, fr.frame));
    if (maps.back().flagged()) ++out.flagged_frames;
  }
  out.frames = static_cast<int>(rec.size());

  HandDescription desc;
  try {
    desc = loadUrdfFile(cfg.hand.urdf);
  } catch (const ModelError& e) {
    fail(cfg, "hand.urdf", e.what());
  }
  ModelOptions mo;
  mo.gravity_W = vec(cfg.hand.gravity_m_per_s2);
  const SimTK::Transform X_WH(rpy(cfg.hand.base_rpy_rad), vec(cfg.hand.base_xyz_m));
  mo.X_WRoot = X_WH;
  mo.joint_limit_stops = cfg.hand.joint_limits;
  HandModel model(desc, mo);
  const std::vector<std::string> expected{"f1_spread", "f1_j2", "f2_j2", "f3_j2"};
  std::vector<std::string> act;
  for (int a = 0; a < model.numActuated(); ++a) act.push_back(model.joints()[model.actuatedJoints()[a]].name);
  if (act != expected)
    fail(cfg, "hand.urdf", "expected the coupled BarrettHand (actuated f1_spread, f1_j2, f2_j2, f3_j2)");

  // Via points: every stride-th frame and the last one; q = (spread, θF2 of F1, F2, F3).
  const double t_end = cfg.duration_s > 0 ? std::min(cfg.duration_s + rec.front().time_s, rec.back().time_s)
                                          : rec.back().time_s;
  std::vector<int> via;
  for (int i = 0; i < out.frames && rec[i].time_s <= t_end + 1e-12; i += cfg.frame_stride) via.push_back(i);
  int last = 0;
  while (last + 1 < out.frames && rec[last + 1].time_s <= t_end + 1e-12) ++last;
  if (via.back() != last) via.push_back(last);
  if (via.size() < 2) fail(cfg, "duration_s", "shorter than two via points of the recording");
  std::vector<double> times;
  std::vector<SimTK::Vector> points;
  for (int i : via) {
    SimTK::Vector q(4);
    q[0] = maps[i].spread_rad;
    for (int k = 0; k < 3; ++k) q[k + 1] = maps[i].finger(kFingers[k]).proximal_rad;
    times.push_back(rec[i].time_s);
    points.push_back(q);
  }
  const auto reference = makeJointViaPoints(times, points);

  // Optional object with contacts on the links' collision shapes.
  std::unique_ptr<ContactModel> contacts;
  if (cfg.object) {
    const TeleopObjectConfig& o = *cfg.object;
    const ContactObjectSpec s = toContactObjectSpec(o.object);
    std::vector<std::string> links = o.contact_links;
    if (links.empty())
      for (const auto& l : desc.links)
        if (!l.collisions.empty()) links.push_back(l.name);
    LinkContactSampling sampling;
    sampling.spacing_m = o.spacing_m;
    sampling.box_sphere_radius_m = o.sphere_radius_m;
    std::vector<ContactPointSpec> pts;
    for (const std::string& l : links) {
      if (desc.findLink(l) < 0) fail(cfg, "object.contact_links", "no link '" + l + "' in " + cfg.hand.urdf);
      try {
        for (const ContactPointSpec& p : linkContactPoints(desc, l, sampling)) pts.push_back(p);
      } catch (const std::invalid_argument& e) {
        fail(cfg, "object.contact_links", e.what());
      }
    }
    if (pts.empty()) fail(cfg, "object.contact_links", "no collision geometry on the listed links");
    try {
      contacts = std::make_unique<ContactModel>(model, std::vector<ContactObjectSpec>{s}, pts, ContactOptions{});
    } catch (const std::invalid_argument& e) {
      fail(cfg, "object", e.what());
    }
  }

  ControllerOptions co;
  if (!cfg.torque_limits) co.torque_limit.assign(4, INFINITY);
  JointComputedTorque& ct =
      addJointComputedTorque(model, reference, uniformGains(4, cfg.omega_n_rad_per_s, cfg.zeta), co);
  model.finalize();
  SimTK::State state = model.makeState();
  state.setTime(rec.front().time_s);
  setActuatedQ(model, state, points.front());
  model.system().realize(state, SimTK::Stage::Velocity);
  if (contacts) {
    try {
      contacts->checkInitialState(state);
    } catch (const std::invalid_argument& e) {
      fail(cfg, "object.position_mm", std::string("the object overlaps the hand at start: ") + e.what());
    }
  }

  int u_distal[3];
  for (int k = 0; k < 3; ++k) u_distal[k] = model.joints()[model.jointIndex(std::string(kFingerKey[k]) + "_j3")].q_index;

  fs::create_directories(out_dir);
  for (const char* stale : {"meta.json", "teleop.csv", "teleop.partial.csv"}) fs::remove(fs::path(out_dir) / stale);
  std::vector<std::string> th{"time_s", "frame", "spread_cmd_rad", "spread_rad", "spread_motor_cmd_rad", "spread_motor_rad",
                              "spread_clamped"};
  for (const char* k : kFingerKey) {
    const std::string f(k);
    for (const char* n : {"_proximal_cmd_rad", "_proximal_rad", "_distal_cmd_rad", "_distal_rad", "_motor_cmd_rad",
                          "_motor_rad"})
      th.push_back(f + n);
    for (const char* p : {"_human", "_target", "_cmd", "_tip"})
      for (const char* x : {"x", "y", "z"}) th.push_back(f + p + "_" + x + "_H_m");
    for (const char* n : {"_distal_torque_Nm", "_feedback_force_N", "_human_out_of_range", "_at_path_end",
                          "_circle_clamped", "_flagged"})
      th.push_back(f + n);
  }
  th.push_back("num_saturated");
  CsvWriter csv((fs::path(out_dir) / "teleop.csv").string(), th);
  std::vector<double> row(th.size());
  const SimTK::SimbodyMatterSubsystem& matter = model.matter();
  SimTK::Vector_<SimTK::SpatialVec> cbf;
  SimTK::Vector cmf;
  size_t next_via = 0;
  std::vector<std::string> first_messages;

  auto onSample = [&](const SimTK::State& s) {
    const double t = s.getTime();
    const ControlSample cs = ct.sample(s);
    int fi = 0;
    while (fi + 1 < out.frames && rec[fi + 1].time_s <= t + 1e-9) ++fi;
    const TeleopMapping& m = maps[fi];
    // constraint (coupling) torques: M u̇ + Gᵀλ = f, so the coupling applies −Gᵀλ
    matter.calcConstraintForcesFromMultipliers(s, s.getMultipliers(), cbf, cmf);
    size_t c = 0;
    row[c++] = t;
    row[c++] = fi;
    row[c++] = cs.q_des[0];
    row[c++] = cs.q[0];
    row[c++] = g.spread_ratio * cs.q_des[0];
    row[c++] = g.spread_ratio * cs.q[0];
    row[c++] = m.spread_clamped ? 1 : 0;
    const bool at_via = next_via < via.size() && std::abs(rec[via[next_via]].time_s - t) < 1e-9;
    for (int k = 0; k < 3; ++k) {
      const BarrettFinger bf = kFingers[k];
      const BarrettFingerCommand& fc = m.finger(bf);
      const double spread_cmd = bf == BarrettFinger::F3 ? 0 : cs.q_des[0];
      const double prox_cmd = cs.q_des[k + 1], dist_cmd = g.coupling * prox_cmd;
      const double prox = cs.q[k + 1], dist = s.getQ()[u_distal[k]];
      row[c++] = prox_cmd;
      row[c++] = prox;
      row[c++] = dist_cmd;
      row[c++] = dist;
      row[c++] = barrettProximalToMotor(g, prox_cmd);
      row[c++] = barrettProximalToMotor(g, prox);
      // scaled human tip (y_K, z_K) in H with the frame's spread
      const double spread_frame = bf == BarrettFinger::F3 ? 0 : fc.spread_rad;
      const Eigen::Vector3d p_human = barrettFingerOrigin(g, bf) + barrettFingerRotation(g, bf, spread_frame) *
                                                                       Eigen::Vector3d(0, fc.p_KScaled_m[0], fc.p_KScaled_m[1]);
      const Eigen::Vector3d p_cmd = barrettTipInHand(g, bf, spread_cmd, prox_cmd, dist_cmd);
      const SimTK::Vec3 p_tip = ~X_WH * stationLocationInWorld(model, s, std::string(kFingerKey[k]) + "_tip", SimTK::Vec3(0));
      for (int x = 0; x < 3; ++x) row[c++] = p_human[x];
      for (int x = 0; x < 3; ++x) row[c++] = fc.p_HTarget_m[x];
      for (int x = 0; x < 3; ++x) row[c++] = p_cmd[x];
      for (int x = 0; x < 3; ++x) row[c++] = p_tip[x];
      // τ3 applied by the transmission to the distal joint; F = scale τ3 / l (seed 004 eq. 19)
      const double tau3 = -cmf[u_distal[k]];
      row[c++] = tau3;
      row[c++] = mapFingertipForce(tau3, cfg.force_moment_arm_m, cfg.force_display_scale);
      row[c++] = fc.human_out_of_range ? 1 : 0;
      row[c++] = fc.projection_at_end ? 1 : 0;
      row[c++] = fc.circle_clamped ? 1 : 0;
      row[c++] = fc.flagged() ? 1 : 0;
      if (at_via) {
        const Eigen::Vector3d e(p_tip[0] - fc.p_HTarget_m[0], p_tip[1] - fc.p_HTarget_m[1], p_tip[2] - fc.p_HTarget_m[2]);
        out.max_tip_error_at_frames_m = std::max(out.max_tip_error_at_frames_m, e.norm());
      }
    }
    if (at_via) ++next_via;
    for (int a = 0; a < 4; ++a) out.max_joint_error_rad = std::max(out.max_joint_error_rad, std::abs(cs.q_des[a] - cs.q[a]));
    row[c++] = cs.numSaturated();
    csv.row(row);
    if (m.flagged() && first_messages.size() < 20) {
      std::string msg = "t = " + formatDouble(rec[fi].time_s) + " s:";
      for (const auto& x : m.messages) msg += " " + x + ";";
      for (int k = 0; k < 3; ++k)
        for (const auto& x : m.fingers[k].messages) msg += " " + std::string(barrettFingerName(kFingers[k])) + ": " + x + ";";
      if (first_messages.empty() || first_messages.back() != msg) first_messages.push_back(msg);
    }
    ++out.samples;
  };

  SimulationOptions so;
  so.integrator = cfg.integrator;
  so.accuracy = cfg.accuracy;
  so.t_final_s = t_end;
  so.sample_dt_s = cfg.sample_interval_s;
  if (contacts) so.events = contacts->eventFunctions();
  const SimulationResult res = simulate(model, state, so, onSample);
  out.ok = res.status == RunStatus::Ok;
  out.reason = res.reason;
  out.t_end_s = res.t_end_s;
  const std::string csv_path = out.ok ? csv.finish() : csv.abandon();

  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  ordered_json meta;
  meta["handsim_version"] = HANDSIM_VERSION;
  meta["git_revision"] = HANDSIM_GIT_REV;
  meta["status"] = out.ok ? "ok" : "failed";
  meta["t_end_s"] = out.t_end_s;
  meta["reason"] = out.reason;
  meta["teleop"] = fs::path(csv_path).filename().string();
  meta["recording"] = cfg.recording;
  meta["recording_frames"] = out.frames;
  meta["flagged_frames"] = out.flagged_frames;
  meta["flag_messages"] = first_messages;
  meta["via_points"] = via.size();
  meta["projection"] = cfg.projection == PathProjectionMethod::kExactNearest ? "exact" : "circle";
  meta["circle"] = {{"center_K_m", {tm.circle.center_K_m[0], tm.circle.center_K_m[1]}}, {"radius_m", tm.circle.radius_m}};
  meta["controller"] = {{"kind", "joint_ct"}, {"omega_n_rad_per_s", cfg.omega_n_rad_per_s}, {"zeta", cfg.zeta},
                        {"torque_limits", cfg.torque_limits ? "urdf" : "none"}};
  meta["force_display_scale"] = cfg.force_display_scale;
  meta["force_moment_arm_m"] = cfg.force_moment_arm_m;
  meta["object"] = cfg.object ? cfg.object->object.shape : "none";
  meta["samples"] = out.samples;
  meta["max_tip_error_at_via_points_m"] = out.max_tip_error_at_frames_m;
  meta["max_joint_error_rad"] = out.max_joint_error_rad;
  meta["integrator"] = {{"name", cfg.integrator}, {"accuracy", cfg.accuracy}, {"steps", res.stats.steps},
                        {"rhs_evaluations", res.stats.rhs_evaluations}};
  meta["config"] = cfg.source;
  meta["wall_time_s"] = out.wall_time_s;
  writeFileAtomic((fs::path(out_dir) / "meta.json").string(), meta.dump(2) + "\n");
  return out;
}

}  // namespace handsim
