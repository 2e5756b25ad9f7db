#include "experiments/kinds/teleop.h"

#include <algorithm>
#include <cmath>

#include "control/computed_torque.h"
#include "experiments/config_schema.h"
#include "experiments/experiment.h"
#include "experiments/kinds/common.h"
#include "model/barrett_urdf.h"
#include "model/human_hand.h"
#include "model/model_error.h"
#include "model/units.h"

using nlohmann::ordered_json;

namespace handsim {

namespace {

constexpr BarrettFinger kFingers[3] = {BarrettFinger::F1, BarrettFinger::F2, BarrettFinger::F3};
const char* kFingerKey[3] = {"f1", "f2", "f3"};

struct MappingConfig {
  std::string projection = "exact";        ///< exact (nearest point of the tip path) | circle ([Telemanip]'s fit)
  double force_display_scale = 1.0;        ///< F = scale · τ3 / l ([Telemanip] eq. 19)
  double force_moment_arm_m = 0.055;       ///< l: distal joint to fingertip (config: mm)
  /// τ3 fed back: contact (the distal joint torque of the contact forces, Jᵀ F:
  /// 0 in free motion) | coupling (the transmission's torque on the distal
  /// joint, as a joint torque sensor reads it: also carries the distal link's
  /// weight and inertia)
  std::string feedback_torque = "contact";
};

struct TeleopConfig : KindConfig {
  std::string recording;                   ///< CSV of human joint angles (absolute path)
  std::string human_hand;                  ///< optional human hand YAML (model/human_hand.h)
  MappingConfig mapping;
  long frame_stride = 1;                   ///< every n-th frame is a via point
  /// spread motor : spread joint (libbarrett SPREAD_RATIO 17.5; the telemanipulation paper prints 35)
  double spread_motor_ratio = 17.5;
};

Section<TeleopConfig> teleopSection() {
  Section<MappingConfig> m;
  m.choice("projection", &MappingConfig::projection, "exact", {"exact", "circle"})
      .num("force_display_scale", &MappingConfig::force_display_scale, 1, Check::NonNegative)
      .num("force_moment_arm_mm", &MappingConfig::force_moment_arm_m, 55, Check::Positive, kMm)
      .choice("feedback_torque", &MappingConfig::feedback_torque, "contact", {"contact", "coupling"});
  Section<TeleopConfig> s;
  s.file("recording", &TeleopConfig::recording, true)
      .file("human_hand", &TeleopConfig::human_hand, false)
      .sub("mapping", &TeleopConfig::mapping, m)
      .integer("frame_stride", &TeleopConfig::frame_stride, 1, 1)
      .num("spread_motor_ratio", &TeleopConfig::spread_motor_ratio, 17.5, Check::Positive);
  return s;
}

struct TeleopRun : ExperimentRun {
  const TeleopConfig* tc = nullptr;
  std::vector<HumanRecordingFrame> rec;
  std::vector<TeleopMapping> maps;
  std::vector<int> via;
  int frames_used = 0;                     // frames up to the end time
  double t_end_s = 0;
  BarrettGeometry g;
  Telemanipulation tm;
  SimTK::Transform X_WH;
  std::unique_ptr<HandModel> plant;
  std::unique_ptr<ContactModel> contacts;
  JointComputedTorque* ct = nullptr;
  int u_distal[3] = {0, 0, 0};
  SimTK::State s0;
  // per-run scratch and results
  SimTK::Vector_<SimTK::SpatialVec> cbf;
  SimTK::Vector cmf, contact_f;
  size_t next_via = 0;
  double max_tip_err = 0, sum_tip_err2 = 0, max_joint_err = 0, max_force = 0;
  long n_tip = 0;
  int flagged = 0;
  std::vector<std::string> messages;

  const HandModel& model() const override { return *plant; }
  SimTK::State& state() override { return s0; }
  double finalTime(const Config&) override { return t_end_s; }
  EventFunctions events() const override { return contacts ? contacts->eventFunctions() : EventFunctions{}; }
  std::vector<std::string> columns() const override;
  void sample(const SimTK::State& s, double* row) override;
  void finish(const SimTK::State* final_state, RunResults& out) override;
  void sampleFinger(const SimTK::State& s, const ControlSample& cs, int k, const TeleopMapping& m, bool at_via, double* row,
                    size_t& c);
};

// Via points: every stride-th frame and the last one; q = (spread, θF2 of F1, F2, F3).
std::shared_ptr<const JointReference> viaPointReference(const Config& cfg, TeleopRun& run, SimTK::Vector& q0) {
  const double t0 = run.rec.front().time_s;
  run.t_end_s = std::min(t0 + cfg.duration_s, run.rec.back().time_s);
  const int n = static_cast<int>(run.rec.size());
  for (int i = 0; i < n && run.rec[i].time_s <= run.t_end_s + 1e-12; i += static_cast<int>(run.tc->frame_stride))
    run.via.push_back(i);
  int last = 0;
  while (last + 1 < n && run.rec[last + 1].time_s <= run.t_end_s + 1e-12) ++last;
  run.frames_used = last + 1;
  if (run.via.back() != last) run.via.push_back(last);
  if (run.via.size() < 2) configFail(cfg, "duration_s", "shorter than two via points of the recording");
  std::vector<double> times;
  std::vector<SimTK::Vector> points;
  for (int i : run.via) {
    SimTK::Vector q(4);
    q[0] = run.maps[i].spread_rad;
    for (int k = 0; k < 3; ++k) q[k + 1] = run.maps[i].finger(kFingers[k]).proximal_rad;
    times.push_back(run.rec[i].time_s);
    points.push_back(q);
  }
  q0 = points.front();
  return makeJointViaPoints(times, points);
}

void mapRecording(const Config& cfg, TeleopRun& run) {
  run.rec = loadHumanRecording(run.tc->recording);
  HumanHandParams human;
  if (!run.tc->human_hand.empty()) {
    try {
      human = loadHumanHandYaml(run.tc->human_hand);
    } catch (const std::invalid_argument& e) {
      configFail(cfg, "teleop.human_hand", e.what());
    }
  }
  TelemanipulationOptions to;
  to.projection = run.tc->mapping.projection == "exact" ? PathProjectionMethod::kExactNearest
                                                        : PathProjectionMethod::kCircleVertical;
  run.tm = makeTelemanipulation(run.g, human, to);
  for (const auto& fr : run.rec) run.maps.push_back(mapHumanFrame(run.tm, fr.frame));
}

void addObject(const Config& cfg, const HandDescription& desc, TeleopRun& run) {
  if (cfg.objects.empty()) return;
  if (cfg.objects.size() > 1) configFail(cfg, "objects", "kind teleop: at most one object");
  if (!cfg.objects[0].fixed) configFail(cfg, "objects.0.fixed", "kind teleop: the object is fixed");
  const std::vector<ContactPointSpec> pts = sampledContactPoints(cfg, desc, [](const std::string&) { return -1.0; });
  try {
    run.contacts = std::make_unique<ContactModel>(*run.plant, std::vector<ContactObjectSpec>{toContactObjectSpec(cfg.objects[0])},
                                                  pts, contactOptions(cfg.contact_model));
  } catch (const std::invalid_argument& e) {
    configFail(cfg, "objects.0", e.what());
  }
}

JointGains teleopGains(const Config& cfg) {
  const ControllerConfig& k = cfg.controller;
  if (k.kind != "joint_ct") configFail(cfg, "controller.kind", "kind teleop tracks the mapped joints: joint_ct");
  if (k.effort_limit == "values") configFail(cfg, "controller.effort_limit", "kind teleop: none or urdf");
  if (k.omega_n_rad_per_s) return uniformGains(4, *k.omega_n_rad_per_s, k.zeta);
  if (!k.kp.all || !k.kd.all || !k.kp.by_joint.empty() || !k.kd.by_joint.empty())
    configFail(cfg, "controller", "kind teleop: give omega_n_rad_per_s (and zeta), or one kp and one kd");
  JointGains gains;
  gains.kp_per_s2.assign(4, *k.kp.all);
  gains.kd_per_s.assign(4, *k.kd.all);
  return gains;
}

std::unique_ptr<TeleopRun> buildRun(const Config& cfg) {
  auto run = std::make_unique<TeleopRun>();
  run->tc = &cfg.ownAs<TeleopConfig>();
  const auto desc = handDescription(cfg);
  try {
    run->g = barrettGeometryFromUrdf(*desc);  // the mapping's closed-form FK/IK: the simulated hand's
  } catch (const ModelError& e) {
    configFail(cfg, "hand.urdf", std::string("expected the coupled BarrettHand layout: ") + e.what());
  }
  run->g.spread_ratio = run->tc->spread_motor_ratio;
  mapRecording(cfg, *run);
  const ModelOptions mo = modelOptions(cfg.hand);
  run->X_WH = mo.X_WRoot;
  run->plant = std::make_unique<HandModel>(*desc, mo);
  HandModel& model = *run->plant;
  if (actuatedNames(model) != std::vector<std::string>{"f1_spread", "f1_j2", "f2_j2", "f3_j2"})
    configFail(cfg, "hand.urdf", "expected the coupled BarrettHand (actuated f1_spread, f1_j2, f2_j2, f3_j2)");
  SimTK::Vector q0;
  const auto reference = viaPointReference(cfg, *run, q0);
  addObject(cfg, *desc, *run);
  ControllerOptions co;
  if (cfg.controller.effort_limit == "none") co.torque_limit.assign(4, INFINITY);
  run->ct = &addJointComputedTorque(model, reference, teleopGains(cfg), co);
  model.finalize();
  run->s0 = model.makeState();
  run->s0.setTime(run->rec.front().time_s);
  setActuatedQ(model, run->s0, q0);
  model.system().realize(run->s0, SimTK::Stage::Velocity);
  if (run->contacts) {
    try {
      run->contacts->checkInitialState(run->s0);
    } catch (const std::invalid_argument& e) {
      configFail(cfg, "objects.0.position_mm", std::string("the object overlaps the hand at start: ") + e.what());
    }
  }
  for (int k = 0; k < 3; ++k) run->u_distal[k] = model.joints()[model.jointIndex(std::string(kFingerKey[k]) + "_j3")].q_index;
  return run;
}

std::vector<std::string> TeleopRun::columns() const {
  std::vector<std::string> th{"frame", "spread_cmd_rad", "spread_rad", "spread_motor_cmd_rad", "spread_motor_rad", "spread_clamped"};
  for (const char* k : kFingerKey) {
    const std::string f(k);
    for (const char* n : {"_proximal_cmd_rad", "_proximal_rad", "_distal_cmd_rad", "_distal_rad", "_motor_cmd_rad", "_motor_rad"})
      th.push_back(f + n);
    for (const char* p : {"_human", "_target", "_cmd", "_tip"})
      for (const char* x : {"x", "y", "z"}) th.push_back(f + p + "_" + x + "_H_m");
    for (const char* n : {"_distal_torque_Nm", "_contact_torque_Nm", "_feedback_force_N", "_human_out_of_range", "_at_path_end", "_circle_clamped",
                          "_flagged"})
      th.push_back(f + n);
  }
  th.push_back("num_saturated");
  return th;
}

void TeleopRun::sampleFinger(const SimTK::State& s, const ControlSample& cs, int k, const TeleopMapping& m, bool at_via,
                             double* row, size_t& c) {
  const BarrettFinger bf = kFingers[k];
  const BarrettFingerCommand& fc = m.finger(bf);
  const double spread_cmd = bf == BarrettFinger::F3 ? 0 : cs.q_des[0];
  const double prox_cmd = cs.q_des[k + 1], dist_cmd = g.coupling * prox_cmd;
  const double prox = cs.q[k + 1], dist = s.getQ()[u_distal[k]];
  for (double v : {prox_cmd, prox, dist_cmd, dist, barrettProximalToMotor(g, prox_cmd), barrettProximalToMotor(g, prox)})
    row[c++] = v;
  // scaled human tip (y_K, z_K) in H with the frame's spread
  const double spread_frame = bf == BarrettFinger::F3 ? 0 : fc.spread_rad;
  const Eigen::Vector3d p_human = barrettFingerOrigin(g, bf) + barrettFingerRotation(g, bf, spread_frame) *
                                                                   Eigen::Vector3d(0, fc.p_KScaled_m[0], fc.p_KScaled_m[1]);
  const Eigen::Vector3d p_cmd = barrettTipInHand(g, bf, spread_cmd, prox_cmd, dist_cmd);
  const SimTK::Vec3 p_tip = ~X_WH * stationLocationInWorld(*plant, s, std::string(kFingerKey[k]) + "_tip", SimTK::Vec3(0));
  for (int x = 0; x < 3; ++x) row[c++] = p_human[x];
  for (int x = 0; x < 3; ++x) row[c++] = fc.p_HTarget_m[x];
  for (int x = 0; x < 3; ++x) row[c++] = p_cmd[x];
  for (int x = 0; x < 3; ++x) row[c++] = p_tip[x];
  // τ3 applied by the transmission to the distal joint; the contact's part
  // -(Jᵀ F)_3 (what holds the contact); F = scale τ3 / l ([Telemanip] eq. 19)
  const double tau3 = -cmf[u_distal[k]];
  const double tau3_contact = contacts ? -contact_f[u_distal[k]] : 0.0;
  const double force = mapFingertipForce(tc->mapping.feedback_torque == "contact" ? tau3_contact : tau3,
                                         tc->mapping.force_moment_arm_m, tc->mapping.force_display_scale);
  max_force = std::max(max_force, std::abs(force));
  for (double v : {tau3, tau3_contact, force, fc.human_out_of_range ? 1.0 : 0.0, fc.projection_at_end ? 1.0 : 0.0,
                   fc.circle_clamped ? 1.0 : 0.0, fc.flagged() ? 1.0 : 0.0})
    row[c++] = v;
  if (at_via) {
    const double e = (Eigen::Vector3d(p_tip[0], p_tip[1], p_tip[2]) - fc.p_HTarget_m).norm();
    max_tip_err = std::max(max_tip_err, e);
    sum_tip_err2 += e * e;
    ++n_tip;
  }
}

void TeleopRun::sample(const SimTK::State& s, double* row) {
  const double t = s.getTime();
  const ControlSample cs = ct->sample(s);
  int fi = 0;
  while (fi + 1 < static_cast<int>(rec.size()) && rec[fi + 1].time_s <= t + 1e-9) ++fi;
  const TeleopMapping& m = maps[fi];
  // constraint (coupling) torques: M u̇ + Gᵀλ = f, so the coupling applies −Gᵀλ
  plant->matter().calcConstraintForcesFromMultipliers(s, s.getMultipliers(), cbf, cmf);
  if (contacts) contact_f = contacts->handGeneralizedForces(s);
  size_t c = 0;
  for (double v : {static_cast<double>(fi), cs.q_des[0], cs.q[0], g.spread_ratio * cs.q_des[0], g.spread_ratio * cs.q[0],
                   m.spread_clamped ? 1.0 : 0.0})
    row[c++] = v;
  const bool at_via = next_via < via.size() && std::abs(rec[via[next_via]].time_s - t) < 1e-9;
  for (int k = 0; k < 3; ++k) sampleFinger(s, cs, k, m, at_via, row, c);
  if (at_via) ++next_via;
  for (int a = 0; a < 4; ++a) max_joint_err = std::max(max_joint_err, std::abs(cs.q_des[a] - cs.q[a]));
  row[c++] = cs.numSaturated();
  if (m.flagged() && messages.size() < 20) {
    std::string msg = "t = " + formatDouble(rec[fi].time_s) + " s:";
    for (const auto& x : m.messages) msg += " " + x + ";";
    for (int k = 0; k < 3; ++k)
      for (const auto& x : m.fingers[k].messages) msg += " " + std::string(barrettFingerName(kFingers[k])) + ": " + x + ";";
    if (messages.empty() || messages.back() != msg) messages.push_back(msg);
  }
}

void TeleopRun::finish(const SimTK::State*, RunResults& out) {
  int flagged_frames = 0;
  for (int i = 0; i < frames_used; ++i) flagged_frames += maps[i].flagged() ? 1 : 0;
  out.metrics = {{"frames", frames_used},
                 {"flagged_frames", flagged_frames},
                 {"via_points", via.size()},
                 {"max_tip_error_at_via_points_m", max_tip_err},
                 {"rms_tip_error_at_via_points_m", n_tip ? std::sqrt(sum_tip_err2 / n_tip) : NAN},
                 {"max_joint_error_rad", max_joint_err},
                 {"max_feedback_force_N", max_force}};
  out.meta["recording"] = tc->recording;
  out.meta["recording_frames"] = rec.size();
  out.meta["flag_messages"] = messages;
  out.meta["circle"] = {{"center_K_m", {tm.circle.center_K_m[0], tm.circle.center_K_m[1]}}, {"radius_m", tm.circle.radius_m}};
}

class TeleopKind : public ExperimentKind {
 public:
  std::string name() const override { return "teleop"; }
  std::vector<std::string> sharedSections() const override {
    return {"hand", "controller", "objects", "contact_points", "contact_model", "integrator", "duration_s",
            "sample_interval_s", "output"};
  }
  std::vector<std::string> unusedKeys() const override {
    return {"controller.reference", "controller.time_constant_s", "controller.move_time_s", "controller.targets_deg",
            "controller.target_mm", "controller.mismatch", "controller.effort_limit_Nm"};
  }
  std::shared_ptr<const KindConfig> parseOwn(const ConfigReader& r, const YAML::Node& section,
                                             YAML::Node& record) const override {
    if (!section) r.fail(YAML::Node(), "teleop", "required section for kind 'teleop' (teleop.recording)");
    auto c = std::make_shared<TeleopConfig>();
    record = teleopSection().parse(r, section, "teleop", *c);
    return c;
  }
  void check(const ConfigReader& r, const YAML::Node& root, const Config& cfg) const override {
    if (!cfg.hand.coupled) r.fail(root["hand"]["coupled"], "hand.coupled", "kind teleop drives the coupled BarrettHand: must be true");
  }
  std::unique_ptr<ExperimentRun> build(const Config& cfg) const override { return buildRun(cfg); }
  std::vector<std::string> plotCommand(const std::string& dir) const override { return {"teleop_figures.py", dir}; }
};

}  // namespace

const ExperimentKind& teleopKind() {
  static const TeleopKind kind;
  return kind;
}

}  // namespace handsim
