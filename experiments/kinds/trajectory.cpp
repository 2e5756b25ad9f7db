#include "experiments/kinds/trajectory.h"

#include <cmath>

#include "control/computed_torque.h"
#include "control/finger_ik.h"
#include "control/force_sensor.h"
#include "control/impedance_control.h"
#include "control/task_space_control.h"
#include "experiments/experiment.h"
#include "experiments/config_reader.h"
#include "experiments/kinds/common.h"
#include "experiments/metrics.h"
#include "model/model_error.h"

namespace handsim {

namespace {

constexpr double kForceBand = 0.01;  // force settling band: 1 % of F_d

std::string fingerOf(const std::string& tip_link) {
  const std::string suffix = "_tip";
  if (tip_link.size() > suffix.size() && tip_link.compare(tip_link.size() - suffix.size(), suffix.size(), suffix) == 0)
    return tip_link.substr(0, tip_link.size() - suffix.size());
  return "finger";
}

double perJointValue(const Config& cfg, const PerJoint& pj, const std::string& key, const std::string& joint,
                     const std::vector<std::string>& names, double fallback) {
  for (const auto& [name, v] : pj.by_joint)
    if (std::find(names.begin(), names.end(), name) == names.end())
      configFail(cfg, key + "." + name, "not an actuated joint of the hand");
  if (pj.all) return *pj.all;
  auto it = pj.by_joint.find(joint);
  return it == pj.by_joint.end() ? fallback : it->second;
}

// The fingertip path of a Cartesian controller: from where the tip starts to the target.
std::shared_ptr<const CartesianReference> cartesianPath(const ControllerConfig& k, const SimTK::Vec3& p0_W) {
  const SimTK::Vec3 pf_W = toVec3(k.target->xyz_m);
  if (k.reference == "exponential") return makeCartesianExponential(p0_W, pf_W, k.time_constant_s);
  if (k.reference == "step") return makeCartesianStep(p0_W, pf_W, 0.0);
  return makeCartesianMinimumJerk(p0_W, pf_W, 0.0, k.move_time_s);
}

// Analytic IK for the target link: the planar finger (j1, j2) or a Barrett finger (fk_tip).
std::shared_ptr<const FingerIk> fingerIkFor(const Config& cfg, const HandModel& model, const std::string& link) {
  for (BarrettFinger f : {BarrettFinger::F1, BarrettFinger::F2, BarrettFinger::F3}) {
    std::string name = barrettFingerName(f);
    name[0] = 'f';
    if (link == name + "_tip") return makeBarrettFingerIk(model, f);
  }
  try {
    return makePlanarFingerIk(model);
  } catch (const std::invalid_argument& e) {
    configFail(cfg, "controller.target_mm.link",
               "no analytic IK for link '" + link + "' (planar finger 'tip' or Barrett 'f1_tip'/'f2_tip'/'f3_tip'): " + e.what());
  }
}

// Task-axis gains: Kp = ωn², Kd = 2ζωn on every axis, or the per-axis lists.
void taskGains(const Config& cfg, std::vector<double>& kp, std::vector<double>& kd) {
  const ControllerConfig& k = cfg.controller;
  if (k.omega_n_rad_per_s) {
    kp = {*k.omega_n_rad_per_s * *k.omega_n_rad_per_s};
    kd = {2 * k.zeta * *k.omega_n_rad_per_s};
  } else if (!k.task_kp_per_s2.empty() && !k.task_kd_per_s.empty()) {
    kp = k.task_kp_per_s2;
    kd = k.task_kd_per_s;
  } else {
    configFail(cfg, "controller", "kind task_space: give omega_n_rad_per_s (and zeta), or task_kp_per_s2 and task_kd_per_s");
  }
}

struct TrajectoryRun : ExperimentRun {
  std::shared_ptr<const HandDescription> desc;
  std::unique_ptr<HandModel> plant;
  std::unique_ptr<ContactModel> contacts;
  HandController* controller = nullptr;   // owned by the plant's force subsystem
  const CartesianImpedance* impedance = nullptr;  // kind impedance: the same controller
  bool sensor_columns = false;            // impedance with a non-ideal sensor: sensed-force columns
  TipForceSensor true_force;              // ... and the contact model's force to compare
  double sensor_error_max_N = 0;          // max |F_sensed - F_contact| over the samples
  double Ke_estimate_N_per_m = NAN;       // force tracking: K̂e at the last sample
  std::vector<std::string> actuated, tips, pair_names;
  std::string cartesian_tip;              // Cartesian controllers: the controlled fingertip link
  SimTK::Vector q0, qf;                   // actuated initial / final target
  SimTK::State s0;
  std::unique_ptr<MetricsAccumulator> metrics;
  std::string integrator;                 // cfg.integrator.name (which extremes are located)
  std::vector<double> err, qa, tip_err, fn;
  std::vector<long> saturated_samples;    // per actuated joint: samples at its torque limit
  double force_target_N = NAN;            // impedance: |F_d| (force metrics when > 0)
  double fn_final_N = NAN;                // Σ Fn at the last sample
  double fn_last_outside_s = 0;           // last sample with |Σ Fn - F_d| > kForceBand F_d
  double t_first_contact_s = NAN;         // first sample with Σ Fn > 0

  const HandModel& model() const override { return *plant; }
  SimTK::State& state() override { return s0; }
  EventFunctions events() const override;
  std::vector<std::string> columns() const override;
  void sample(const SimTK::State& s, double* row) override;
  void finish(const SimTK::State* final_state, RunResults& out) override;
};

// Contact onset/release, and the normal forces located between samples: each new
// running maximum (the peak) and the values at onset/release (the pull before release).
EventFunctions TrajectoryRun::events() const {
  if (!contacts) return {};
  MetricsAccumulator* acc = metrics.get();
  return contacts->eventFunctionsWithForceMonitor([acc](double t_s, int, double fn_N) { acc->addForce(t_s, fn_N); });
}

// The force the controlled link exerts on the objects, as the contact model computes it
// (an ideal sensor: no noise, no delay). No contacts: always zero.
TipForceSensor contactForceSensor(const TrajectoryRun& run, const std::string& link) {
  if (!run.contacts) return [](const SimTK::State&) { return SimTK::Vec3(0); };
  std::vector<std::string> on_link;
  for (const auto& p : run.contacts->points())
    if (p.link == link) on_link.push_back(p.name);
  const ContactModel* contacts = run.contacts.get();
  return [contacts, on_link](const SimTK::State& s) {
    SimTK::Vec3 F_Tip_W(0);
    for (const ContactReport& r : contacts->report(s))
      if (std::find(on_link.begin(), on_link.end(), r.point) != on_link.end()) F_Tip_W -= r.F_Hand_W;
    return F_Tip_W;
  };
}

// The sensor of controller.force_sensor: the contact model's force on the link, or
// J⁻ᵀ τ_ext from the contacts' joint torques (ContactModel::handGeneralizedForces),
// with seeded noise held over each period (the lag is the controller's state).
TipForceSensor impedanceSensor(const Config& cfg, const TrajectoryRun& run, const StationTask& task) {
  const ForceSensorConfig& fs = cfg.controller.force_sensor;
  TipForceSensor sensor = contactForceSensor(run, task.link);
  if (fs.source == "joint_torque") {
    const ContactModel* contacts = run.contacts.get();
    const HandModel* plant = run.plant.get();
    JointTorqueSensor tau_ext = [contacts, plant](const SimTK::State& s) {
      return contacts ? contacts->handGeneralizedForces(s) : SimTK::Vector(plant->matter().getNumMobilities(), 0.0);
    };
    sensor = makeJointTorqueTipForceSensor(*run.plant, task, std::move(tau_ext));
  }
  return withSensorNoise(std::move(sensor), fs.noise_N, fs.period_s, static_cast<std::uint64_t>(fs.seed));
}

ForceTrackingOptions forceTracking(const ControllerConfig& k) {
  ForceTrackingOptions t;
  if (k.force_tracking == "known_stiffness") t.mode = ForceTracking::KnownStiffness;
  if (k.force_tracking == "adaptive") t.mode = ForceTracking::Adaptive;
  t.environment_position_m = k.environment_position_m.value_or(NAN);
  t.environment_stiffness_N_per_m = k.environment_stiffness_N_per_m.value_or(NAN);
  t.adaptation_rate_per_s = k.adaptation_rate_per_s;
  t.adaptation_deadband_m = k.adaptation_deadband_m;
  return t;
}

HandController* addImpedance(const Config& cfg, TrajectoryRun& run, const StationTask& task,
                             std::shared_ptr<const CartesianReference> path, const ControllerOptions& copt) {
  const ControllerConfig& k = cfg.controller;
  if (k.force_tracking == "integral") {
    // the integral scheme: a force axis (stiffness 0) along a desired force
    const SimTK::Vec3 Fd = toVec3(k.tip_force_W_N);
    bool force_axis = false;
    for (size_t i = 0; i < task.axes_W.size(); ++i) {
      const size_t j = k.stiffness_N_per_m.size() == 1 ? 0 : i;
      force_axis = force_axis || (j < k.stiffness_N_per_m.size() && k.stiffness_N_per_m[j] == 0 &&
                                  SimTK::dot(task.axes_W[i], Fd) != 0);
    }
    if (!force_axis)
      configFail(cfg, "controller.force_tracking",
                 "'integral' needs a force axis: stiffness_N_per_m 0 on a task axis along tip_force_W_N != 0");
  }
  ImpedanceGains g;
  g.stiffness_N_per_m = k.stiffness_N_per_m;
  g.damping_Ns_per_m = k.damping_N_s_per_m;
  g.inertia_kg = k.inertia_kg;
  g.force_gain = k.force_gain;
  g.F_Tip_W_desired = toVec3(k.tip_force_W_N);
  g.null_damping_Nms = k.null_space_damping_Nms;
  g.sensor_lag_s = k.force_sensor.lag_s;
  run.force_target_N = toVec3(k.tip_force_W_N).norm();
  auto& law = addCartesianImpedance(*run.plant, task, std::move(path), g, impedanceSensor(cfg, run, task), copt,
                                    forceTracking(k));
  run.impedance = &law;
  const ForceSensorConfig& fs = k.force_sensor;
  run.sensor_columns = fs.source != "contact" || fs.noise_N > 0 || fs.lag_s > 0;
  if (run.sensor_columns) run.true_force = contactForceSensor(run, task.link);
  return &law;
}

HandController* addCartesianController(const Config& cfg, TrajectoryRun& run, const JointGains& gains,
                                       const ControllerOptions& copt) {
  const ControllerConfig& k = cfg.controller;
  if (!k.target) configFail(cfg, "controller.target_mm", "required for controller kind '" + k.kind + "'");
  HandModel& model = *run.plant;
  try {
    model.link(k.target->link);
  } catch (const ModelError&) {
    configFail(cfg, "controller.target_mm.link", "no link '" + k.target->link + "' in " + cfg.hand.urdf);
  }
  // Where the fingertip starts: the same hand, no forces, at the initial q.
  HandModel probe(*run.desc, modelOptions(cfg.hand));
  probe.finalize();
  SimTK::State s = probe.makeState();
  setActuatedQ(probe, s, run.q0);
  probe.system().realize(s, SimTK::Stage::Position);
  const auto path = cartesianPath(k, stationLocationInWorld(probe, s, k.target->link, SimTK::Vec3(0)));
  if (k.kind == "ik_cartesian") {
    std::vector<CartesianIkTask> tasks{{fingerIkFor(cfg, model, k.target->link), path}};
    return &addIkComputedTorque(model, tasks, makeJointConstant(run.q0), cfg.duration_s, gains, copt);
  }
  const StationTask task = fingertipTask(model, k.target->link);
  if (k.kind == "task_space") {
    TaskSpaceGains g;
    taskGains(cfg, g.kp_per_s2, g.kd_per_s);
    g.null_damping_Nms = k.null_space_damping_Nms;
    return &addTaskSpaceComputedTorque(model, task, path, g, copt);
  }
  if (k.stiffness_N_per_m.empty() || k.damping_N_s_per_m.empty())
    configFail(cfg, "controller", "kind " + k.kind + ": give stiffness_N_per_m and damping_N_s_per_m (per task axis)");
  if (k.kind == "impedance") return addImpedance(cfg, run, task, path, copt);
  JacobianTransposeGains g;
  g.stiffness_N_per_m = k.stiffness_N_per_m;
  g.damping_Ns_per_m = k.damping_N_s_per_m;
  g.joint_damping_Nms = k.joint_damping_Nms;
  return &addJacobianTransposePd(model, task, path, g, copt);
}

JointGains jointGains(const Config& cfg, const TrajectoryRun& run) {
  const ControllerConfig& k = cfg.controller;
  if (k.omega_n_rad_per_s) return uniformGains(static_cast<int>(run.actuated.size()), *k.omega_n_rad_per_s, k.zeta);
  JointGains gains;
  if (k.kind == "task_space" || k.kind == "jacobian_transpose" || k.kind == "impedance") return gains;  // task-axis gains instead
  if (k.kp.empty() || k.kd.empty()) configFail(cfg, "controller", "give omega_n_rad_per_s (and zeta), or kp and kd");
  for (const auto& n : run.actuated) {
    gains.kp_per_s2.push_back(perJointValue(cfg, k.kp, "controller.kp", n, run.actuated, NAN));
    gains.kd_per_s.push_back(perJointValue(cfg, k.kd, "controller.kd", n, run.actuated, NAN));
    if (std::isnan(gains.kp_per_s2.back()) || std::isnan(gains.kd_per_s.back()))
      configFail(cfg, "controller.kp/kd", "no gain for joint '" + n + "'");
  }
  return gains;
}

ControllerOptions controllerOptions(const Config& cfg, const TrajectoryRun& run) {
  const ControllerConfig& k = cfg.controller;
  ControllerOptions copt;
  copt.mismatch.mass_scale = k.mismatch.mass_scale;
  copt.mismatch.length_scale = k.mismatch.length_scale;
  const int na = static_cast<int>(run.actuated.size());
  if (k.effort_limit == "urdf") return copt.torque_limit = torqueLimitsFromUrdf(*run.plant), copt;
  copt.torque_limit.assign(na, INFINITY);
  if (k.effort_limit == "values")
    for (int a = 0; a < na; ++a)
      copt.torque_limit[a] = perJointValue(cfg, k.effort_limit_Nm, "controller.effort_limit_Nm", run.actuated[a],
                                           run.actuated, INFINITY);
  return copt;
}

void addController(const Config& cfg, TrajectoryRun& run) {
  const ControllerConfig& k = cfg.controller;
  if (k.kind == "none") return;
  const JointGains gains = jointGains(cfg, run);
  const ControllerOptions copt = controllerOptions(cfg, run);
  try {
    if (k.kind == "joint_ct") {
      std::shared_ptr<const JointReference> ref;
      if (k.reference == "exponential") ref = makeJointExponential(run.q0, run.qf, k.time_constant_s);
      else if (k.reference == "step") ref = makeJointStep(run.q0, run.qf, 0.0);
      else ref = makeJointMinimumJerk(run.q0, run.qf, 0.0, k.move_time_s);
      run.controller = &addJointComputedTorque(*run.plant, ref, gains, copt);
    } else {
      run.cartesian_tip = k.target ? k.target->link : "";
      run.controller = addCartesianController(cfg, run, gains, copt);
    }
  } catch (const std::invalid_argument& e) {
    configFail(cfg, "controller", e.what());
  }
}

void addContacts(const Config& cfg, TrajectoryRun& run) {
  if (cfg.objects.empty()) return;  // check(): objects and contacts come together
  std::vector<ContactObjectSpec> objs;
  for (const auto& o : cfg.objects) objs.push_back(toContactObjectSpec(o));
  std::vector<ContactPointSpec> pts;
  for (size_t i = 0; i < cfg.contacts.size(); ++i) {
    const ContactPointConfig& c = cfg.contacts[i];
    try {
      run.plant->link(c.link);
    } catch (const ModelError&) {
      configFail(cfg, "contacts." + std::to_string(i) + ".link", "no link '" + c.link + "' in " + cfg.hand.urdf);
    }
    pts.push_back({c.name, c.link, toVec3(c.point_m), c.radius_m});
  }
  try {
    run.contacts = std::make_unique<ContactModel>(*run.plant, objs, pts, contactOptions(cfg.contact_model));
  } catch (const std::invalid_argument& e) {
    configFail(cfg, "objects", e.what());
  }
  for (const auto& p : run.contacts->points())
    for (const auto& o : run.contacts->objects())
      run.pair_names.push_back(objs.size() == 1 ? p.name : p.name + "_" + o.spec.name);
}

std::unique_ptr<TrajectoryRun> buildRun(const Config& cfg) {
  auto run = std::make_unique<TrajectoryRun>();
  run->desc = handDescription(cfg);
  run->plant = std::make_unique<HandModel>(*run->desc, modelOptions(cfg.hand));
  HandModel& model = *run->plant;
  run->actuated = actuatedNames(model);
  for (const auto& l : model.links())
    if (l.name.size() >= 3 && l.name.compare(l.name.size() - 3, 3, "tip") == 0) run->tips.push_back(l.name);
  SimTK::Vector u0;
  initialActuatedState(cfg, model, run->q0, u0);
  run->qf = run->q0;
  for (const auto& [name, q] : cfg.controller.targets_rad) {
    run->qf[actuatedIndex(cfg, model, "controller.targets_deg", name)] = q;
    checkJointLimits(cfg, model, "controller.targets_deg", name, q);
  }
  addContacts(cfg, *run);
  addController(cfg, *run);
  model.finalize();
  run->s0 = model.makeState();
  setActuatedQ(model, run->s0, run->q0);
  setActuatedU(model, run->s0, u0);
  model.system().realize(run->s0, SimTK::Stage::Velocity);
  if (run->contacts) {
    try {
      run->contacts->checkInitialState(run->s0);
    } catch (const std::invalid_argument& e) {
      configFail(cfg, "objects", e.what());
    }
  }
  const bool ctrl = run->controller != nullptr;
  std::vector<double> q0v(run->q0.begin(), run->q0.end()), qfv(run->qf.begin(), run->qf.end());
  run->integrator = cfg.integrator.name;
  run->metrics = std::make_unique<MetricsAccumulator>(cfg.duration_s, ctrl ? q0v : std::vector<double>{},
                                                      ctrl ? qfv : std::vector<double>{});
  return run;
}

std::vector<std::string> TrajectoryRun::columns() const {
  std::vector<std::string> h;
  if (controller) {
    for (const auto& n : actuated) h.push_back(n + "_qdes_rad");
    for (const auto& n : actuated) h.push_back(n + "_tau_Nm");
    h.push_back("saturated_dofs");
  }
  for (const auto& t : tips)
    for (const char* ax : {"x", "y", "z"}) h.push_back(fingerOf(t) + "_tip_" + ax + "_m");
  if (!cartesian_tip.empty())
    for (const char* ax : {"x", "y", "z"}) h.push_back(fingerOf(cartesian_tip) + "_tipdes_" + ax + "_m");
  if (impedance && sensor_columns)
    for (const char* ax : {"x", "y", "z"}) h.push_back(fingerOf(cartesian_tip) + "_sensed_f" + ax + "_N");
  if (impedance && impedance->forceAxis() >= 0) h.push_back(fingerOf(cartesian_tip) + "_Ke_estimate_N_per_m");
  for (const auto& n : pair_names) {
    h.push_back(n + "_depth_m");
    h.push_back(n + "_fn_N");
  }
  return h;
}

void TrajectoryRun::sample(const SimTK::State& s, double* row) {
  size_t c = 0;
  err.clear();
  qa.clear();
  tip_err.clear();
  fn.clear();
  bool saturated = false;
  SimTK::Vec3 p_des(NAN);
  const int na = static_cast<int>(actuated.size());
  if (controller) {
    const ControlSample cs = controller->sample(s);
    for (int a = 0; a < na; ++a) row[c++] = cs.q_des.size() == na ? cs.q_des[a] : NAN;
    for (int a = 0; a < na; ++a) row[c++] = cs.tau[a];
    row[c++] = cs.numSaturated();
    saturated = cs.numSaturated() > 0;
    saturated_samples.resize(na, 0);
    for (int a = 0; a < na && a < static_cast<int>(cs.saturated.size()); ++a) saturated_samples[a] += cs.saturated[a] ? 1 : 0;
    for (int a = 0; a < na; ++a) {
      qa.push_back(cs.q[a]);
      if (cs.q_des.size() == na) err.push_back(cs.q_des[a] - cs.q[a]);
    }
    for (size_t i = 0; i < cs.p_des_W.size() && i < cs.p_W.size(); ++i) tip_err.push_back((cs.p_des_W[i] - cs.p_W[i]).norm());
    if (!cs.p_des_W.empty()) p_des = cs.p_des_W.front();
  }
  for (const auto& t : tips) {
    const SimTK::Vec3 p = stationLocationInWorld(*plant, s, t, SimTK::Vec3(0));
    for (int i = 0; i < 3; ++i) row[c++] = p[i];
  }
  if (!cartesian_tip.empty())
    for (int i = 0; i < 3; ++i) row[c++] = p_des[i];
  if (impedance && sensor_columns) {
    const SimTK::Vec3 F_s = impedance->sensedForce(s);
    for (int i = 0; i < 3; ++i) row[c++] = F_s[i];
    sensor_error_max_N = std::max(sensor_error_max_N, (F_s - true_force(s)).norm());
  }
  if (impedance && impedance->forceAxis() >= 0) {
    Ke_estimate_N_per_m = impedance->stiffnessEstimate(s);
    row[c++] = Ke_estimate_N_per_m;
  }
  if (contacts) {
    for (const ContactReport& r : contacts->report(s)) {
      row[c++] = r.penetration_m;
      row[c++] = r.normal_force_N;
      fn.push_back(r.normal_force_N);
    }
  }
  metrics->add(s.getTime(), err, qa, tip_err, fn, saturated);
  if (force_target_N > 0) {
    fn_final_N = 0;
    for (double f : fn) fn_final_N += f;
    if (std::abs(fn_final_N - force_target_N) > kForceBand * force_target_N) fn_last_outside_s = s.getTime();
    if (fn_final_N > 0 && std::isnan(t_first_contact_s)) t_first_contact_s = s.getTime();
  }
}

// Force tracking: F_d, the final Σ Fn and its error, the overshoot of the located peak
// past F_d, the first sample in contact and the time after which Σ Fn stays within
// kForceBand of F_d (NaN: never).
void addForceMetrics(const TrajectoryRun& run, const RunMetrics& m, double end_s, RunResults& out) {
  const double fd = run.force_target_N;
  const auto num = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); };
  out.metrics["fn_target_N"] = fd;
  out.metrics["fn_final_N"] = num(run.fn_final_N);
  out.metrics["fn_final_error_pct"] = num(100 * std::abs(run.fn_final_N - fd) / fd);
  out.metrics["fn_overshoot_pct"] = num(100 * std::max(0.0, m.peak_fn_N - fd) / fd);
  out.metrics["t_first_contact_s"] = num(run.t_first_contact_s);
  out.metrics["fn_settling_1pct_s"] = num(run.fn_last_outside_s < end_s ? run.fn_last_outside_s : NAN);
  if (run.sensor_columns) out.metrics["sensed_force_error_max_N"] = run.sensor_error_max_N;
  if (run.impedance && run.impedance->forceAxis() >= 0)
    out.metrics["stiffness_estimate_final_N_per_m"] = num(run.Ke_estimate_N_per_m);
}

void TrajectoryRun::finish(const SimTK::State* final_state, RunResults& out) {
  RunMetrics m = metrics->finish();
  if (contacts && final_state) m.pull_impulse_Ns = contacts->pullingImpulse(*final_state);
  if (contacts && integratorFromName(integrator) != IntegratorKind::Cvode)
    out.warnings.push_back("peak_fn_N and min_fn_N are the sampled extremes: only cvode locates them between samples "
                           "(an impact shorter than sample_interval_s can be missed)");
  const auto names = metricNames();
  const auto values = metricValues(m);
  for (size_t i = 0; i < names.size(); ++i)
    out.metrics[names[i]] = std::isfinite(values[i]) ? nlohmann::ordered_json(values[i]) : nlohmann::ordered_json(nullptr);
  if (force_target_N > 0) addForceMetrics(*this, m, final_state ? final_state->getTime() : NAN, out);
  if (controller) {
    // samples with the joint at its torque limit (the integrator's own evaluations are not counted:
    // they differ between integrators and are not part of the trajectory)
    nlohmann::ordered_json sat;
    for (size_t a = 0; a < actuated.size(); ++a) sat[actuated[a]] = a < saturated_samples.size() ? saturated_samples[a] : 0;
    out.meta["saturated_samples_by_joint"] = sat;
  }
}

class TrajectoryKind : public ExperimentKind {
 public:
  std::string name() const override { return "trajectory"; }
  std::vector<std::string> sharedSections() const override {
    return {"hand", "initial", "controller", "objects", "contacts", "contact_model", "integrator", "duration_s",
            "sample_interval_s", "output"};
  }
  std::shared_ptr<const KindConfig> parseOwn(const ConfigReader& r, const YAML::Node& section, YAML::Node&) const override {
    if (section) r.fail(section, name(), "kind 'trajectory' has no section of its own");
    return nullptr;
  }
  void check(const ConfigReader& r, const YAML::Node& root, const Config& cfg) const override {
    if (!cfg.objects.empty() && cfg.contacts.empty())
      r.fail(root["objects"], "contacts", "objects given but no contact points on the hand");
    if (cfg.objects.empty() && !cfg.contacts.empty()) r.fail(root["contacts"], "contacts", "contact points given but no objects");
  }
  std::unique_ptr<ExperimentRun> build(const Config& cfg) const override { return buildRun(cfg); }
  std::vector<std::string> plotCommand(const std::string& dir) const override {
    return {"paper_figures.py", "--run", dir, "--out", dir};
  }
};

}  // namespace

const ExperimentKind& trajectoryKind() {
  static const TrajectoryKind kind;
  return kind;
}

}  // namespace handsim
