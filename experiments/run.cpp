#include "experiments/run.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>

#include "contact/contact_force.h"
#include "contact/integrators.h"
#include "control/computed_torque.h"
#include "control/finger_ik.h"
#include "control/task_space_control.h"
#include "experiments/atomic_file.h"
#include "experiments/csv_writer.h"
#include "model/model_error.h"
#include "model/urdf_loader.h"

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace handsim {

namespace {

// Parsed URDFs, shared read-only by all runs of a process (one parse per file).
std::shared_ptr<const HandDescription> sharedDescription(const std::string& path) {
  static std::mutex mu;
  static std::map<std::string, std::shared_ptr<const HandDescription>> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto it = cache.find(path);
  if (it != cache.end()) return it->second;
  auto d = std::make_shared<const HandDescription>(loadUrdfFile(path));
  cache[path] = d;
  return d;
}

[[noreturn]] void fail(const Config& cfg, const std::string& key, const std::string& what) {
  throw ConfigError(cfg.source + ": " + key + ": " + what);
}

std::string deg(double rad) {
  return formatDouble(std::round(rad * 180 / M_PI * 1e6) / 1e6) + "°";
}

SimTK::Vec3 vec(const Vec3d& v) { return {v[0], v[1], v[2]}; }

// URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll).
SimTK::Rotation rpy(const Vec3d& r) {
  return SimTK::Rotation(SimTK::SpaceRotationSequence, r[0], SimTK::XAxis, r[1], SimTK::YAxis, r[2], SimTK::ZAxis);
}

std::string fingerOf(const std::string& tip_link) {
  const std::string suffix = "_tip";
  if (tip_link.size() > suffix.size() && tip_link.compare(tip_link.size() - suffix.size(), suffix.size(), suffix) == 0)
    return tip_link.substr(0, tip_link.size() - suffix.size());
  return "finger";
}

struct Experiment {
  std::shared_ptr<const HandDescription> desc;
  std::unique_ptr<HandModel> model;
  std::unique_ptr<ContactModel> contacts;
  HandController* controller = nullptr;   // owned by the model's force subsystem
  std::vector<std::string> actuated;      // actuated joint names
  std::vector<int> moving;                // joint indices with a mobilizer
  std::vector<std::string> tips;          // fingertip links (names ending in "tip")
  std::string cartesian_tip;              // Cartesian controllers: the controlled fingertip link
  SimTK::Vector q0, qf;                   // actuated initial / final target
  SimTK::State state;
};

double perJointValue(const Config& cfg, const PerJoint& pj, const std::string& key, const std::string& joint,
                     const std::vector<std::string>& names, double fallback) {
  for (const auto& [name, v] : pj.by_joint)
    if (std::find(names.begin(), names.end(), name) == names.end())
      fail(cfg, key + "." + name, "not an actuated joint of the hand");
  if (pj.all) return *pj.all;
  auto it = pj.by_joint.find(joint);
  return it == pj.by_joint.end() ? fallback : it->second;
}

// The fingertip path of a Cartesian controller: from where the tip starts to the target.
std::shared_ptr<const CartesianReference> cartesianPath(const ControllerConfig& k, const SimTK::Vec3& p0_W) {
  const SimTK::Vec3 pf_W = vec(*k.target_xyz_m);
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
    fail(cfg, "controller.target_mm.link",
         "no analytic IK for link '" + link + "' (planar finger 'tip' or Barrett 'f1_tip'/'f2_tip'/'f3_tip'): " + e.what());
  }
}

HandController* addCartesianController(const Config& cfg, Experiment& ex, const ModelOptions& mo,
                                       const JointGains& gains, const ControllerOptions& copt) {
  const ControllerConfig& k = cfg.controller;
  if (!k.target_xyz_m) fail(cfg, "controller.target_mm", "required for controller kind '" + k.kind + "'");
  HandModel& model = *ex.model;
  try {
    model.link(k.target_link);
  } catch (const ModelError&) {
    fail(cfg, "controller.target_mm.link", "no link '" + k.target_link + "' in " + cfg.hand.urdf);
  }
  // Where the fingertip starts: the same hand, no forces, at the initial q.
  HandModel probe(*ex.desc, mo);
  probe.finalize();
  SimTK::State s = probe.makeState();
  setActuatedQ(probe, s, ex.q0);
  probe.system().realize(s, SimTK::Stage::Position);
  const SimTK::Vec3 p0_W = stationLocationInWorld(probe, s, k.target_link, SimTK::Vec3(0));
  const auto path = cartesianPath(k, p0_W);
  if (k.kind == "ik_cartesian") {
    std::vector<CartesianIkTask> tasks{{fingerIkFor(cfg, model, k.target_link), path}};
    return &addIkComputedTorque(model, tasks, makeJointConstant(ex.q0), cfg.duration_s, gains, copt);
  }
  // one gain for all task axes
  const StationTask task = fingertipTask(model, k.target_link);
  if (k.kind == "task_space") {
    TaskSpaceGains g;
    g.kp_per_s2 = {gains.kp_per_s2.front()};
    g.kd_per_s = {gains.kd_per_s.front()};
    g.null_damping_Nms = k.null_space_damping_Nms;
    return &addTaskSpaceComputedTorque(model, task, path, g, copt);
  }
  JacobianTransposeGains g;
  g.stiffness_N_per_m = {gains.kp_per_s2.front()};
  g.damping_Ns_per_m = {gains.kd_per_s.front()};
  g.joint_damping_Nms = k.null_space_damping_Nms;
  return &addJacobianTransposePd(model, task, path, g, copt);
}

std::unique_ptr<Experiment> build(const Config& cfg) {
  auto ex = std::make_unique<Experiment>();
  try {
    ex->desc = sharedDescription(cfg.hand.urdf);
  } catch (const ModelError& e) {
    fail(cfg, "hand.urdf", e.what());
  }
  ModelOptions mo;
  mo.gravity_W = vec(cfg.hand.gravity_m_per_s2);
  mo.X_WRoot = SimTK::Transform(rpy(cfg.hand.base_rpy_rad), vec(cfg.hand.base_xyz_m));
  mo.enforce_mimic = cfg.hand.coupled;
  mo.joint_limit_stops = cfg.hand.joint_limits;
  mo.limit_stiffness = cfg.hand.limit_stiffness_Nm_per_rad;
  ex->model = std::make_unique<HandModel>(*ex->desc, mo);
  HandModel& model = *ex->model;
  const auto& joints = model.joints();
  for (int a : model.actuatedJoints()) ex->actuated.push_back(joints[a].name);
  for (size_t j = 0; j < joints.size(); ++j)
    if (joints[j].type != JointType::Fixed) ex->moving.push_back(static_cast<int>(j));
  for (const auto& l : model.links())
    if (l.name.size() >= 3 && l.name.compare(l.name.size() - 3, 3, "tip") == 0) ex->tips.push_back(l.name);

  // Initial state and targets, by joint name, checked against the model.
  const int na = model.numActuated();
  ex->q0 = SimTK::Vector(na, 0.0);
  SimTK::Vector u0(na, 0.0);
  auto actuatedIndex = [&](const std::string& key, const std::string& name) {
    for (int a = 0; a < na; ++a)
      if (ex->actuated[a] == name) return a;
    for (const auto& j : joints)
      if (j.name == name && j.coupled)
        fail(cfg, key + "." + name, "is coupled to '" + joints[j.leader].name + "' (set the leader, or hand.coupled: false)");
    fail(cfg, key + "." + name, "no such actuated joint in " + cfg.hand.urdf);
  };
  auto checkLimits = [&](const std::string& key, const std::string& name, double q) {
    const JointInfo& j = joints[model.jointIndex(name)];
    if (j.has_limits && (q < j.lower - 1e-12 || q > j.upper + 1e-12))
      fail(cfg, key + "." + name, deg(q) + " is outside the joint limits [" + deg(j.lower) + ", " + deg(j.upper) + "]");
  };
  for (const auto& [name, q] : cfg.initial_q_rad) {
    ex->q0[actuatedIndex("initial.q_deg", name)] = q;
    checkLimits("initial.q_deg", name, q);
  }
  for (const auto& [name, u] : cfg.initial_u_rad_per_s) u0[actuatedIndex("initial.qdot_deg_per_s", name)] = u;
  ex->qf = ex->q0;
  for (const auto& [name, q] : cfg.controller.targets_rad) {
    ex->qf[actuatedIndex("controller.targets_deg", name)] = q;
    checkLimits("controller.targets_deg", name, q);
  }

  // Contacts.
  if (!cfg.objects.empty()) {
    std::vector<ContactObjectSpec> objs;
    for (const auto& o : cfg.objects) objs.push_back(toContactObjectSpec(o));
    std::vector<ContactPointSpec> pts;
    for (const auto& c : cfg.contacts) {
      try {
        model.link(c.link);
      } catch (const ModelError&) {
        fail(cfg, "contacts." + c.name + ".link", "no link '" + c.link + "' in " + cfg.hand.urdf);
      }
      pts.push_back({c.name, c.link, vec(c.point_m), c.radius_m});
    }
    ContactOptions co;
    co.law.kind = normalForceLawFromName(cfg.contact_model.law == "hunt_crossley" ? "hunt_crossley" : "linear");
    co.law.clamp_nonnegative = cfg.contact_model.law == "linear_clamped";
    co.law.hc_exponent = cfg.contact_model.hc_exponent;
    co.law.hc_dissipation_s_per_m = cfg.contact_model.hc_c_s_per_m;
    co.friction = cfg.contact_model.friction;
    co.friction_transition_velocity_m_per_s = cfg.contact_model.transition_velocity_m_per_s;
    try {
      ex->contacts = std::make_unique<ContactModel>(model, objs, pts, co);
    } catch (const std::invalid_argument& e) {
      fail(cfg, "objects", e.what());
    }
  }

  // Controller.
  const ControllerConfig& k = cfg.controller;
  if (k.kind != "none") {
    JointGains gains;
    if (k.omega_n_rad_per_s) {
      gains = uniformGains(na, *k.omega_n_rad_per_s, k.zeta);
    } else {
      if (k.kp.empty() || k.kd.empty())
        fail(cfg, "controller", "give omega_n_rad_per_s (and zeta), or kp and kd");
      for (const auto& n : ex->actuated) {
        gains.kp_per_s2.push_back(perJointValue(cfg, k.kp, "controller.kp", n, ex->actuated, NAN));
        gains.kd_per_s.push_back(perJointValue(cfg, k.kd, "controller.kd", n, ex->actuated, NAN));
        if (std::isnan(gains.kp_per_s2.back()) || std::isnan(gains.kd_per_s.back()))
          fail(cfg, "controller.kp/kd", "no gain for joint '" + n + "'");
      }
    }
    ControllerOptions copt;
    copt.mismatch.mass_scale = k.mass_scale;
    copt.mismatch.length_scale = k.length_scale;
    if (k.effort_limit == "urdf") copt.torque_limit = torqueLimitsFromUrdf(model);
    else {
      copt.torque_limit.assign(na, INFINITY);
      if (k.effort_limit == "values")
        for (int a = 0; a < na; ++a)
          copt.torque_limit[a] = perJointValue(cfg, k.effort_limit_Nm, "controller.effort_limit_Nm", ex->actuated[a],
                                               ex->actuated, INFINITY);
    }
    try {
      if (k.kind == "joint_ct") {
        std::shared_ptr<const JointReference> ref;
        if (k.reference == "exponential") ref = makeJointExponential(ex->q0, ex->qf, k.time_constant_s);
        else if (k.reference == "step") ref = makeJointStep(ex->q0, ex->qf, 0.0);
        else ref = makeJointMinimumJerk(ex->q0, ex->qf, 0.0, k.move_time_s);
        ex->controller = &addJointComputedTorque(model, ref, gains, copt);
      } else {
        ex->cartesian_tip = k.target_link;
        ex->controller = addCartesianController(cfg, *ex, mo, gains, copt);
      }
    } catch (const std::invalid_argument& e) {
      fail(cfg, "controller", e.what());
    }
  }

  model.finalize();
  ex->state = model.makeState();
  setActuatedQ(model, ex->state, ex->q0);
  setActuatedU(model, ex->state, u0);
  model.system().realize(ex->state, SimTK::Stage::Velocity);
  if (ex->contacts) {
    try {
      ex->contacts->checkInitialState(ex->state);
    } catch (const std::invalid_argument& e) {
      fail(cfg, "objects", e.what());
    }
  }
  return ex;
}

}  // namespace

void validateExperiment(const Config& cfg) { build(cfg); }

RunOutcome runExperiment(const Config& cfg, const std::string& out_dir, const RunOptions& options) {
  const auto wall0 = std::chrono::steady_clock::now();
  std::unique_ptr<Experiment> ex = build(cfg);
  HandModel& model = *ex->model;
  const auto& joints = model.joints();
  const int na = model.numActuated();

  // Columns: time; q, q̇ of every moving joint; q_des, τ of actuated ones; tips; contacts.
  std::vector<std::string> header{"time_s"};
  for (int j : ex->moving) header.push_back(joints[j].name + "_q_rad");
  for (int j : ex->moving) header.push_back(joints[j].name + "_qdot_rad_per_s");
  const bool has_ctrl = ex->controller != nullptr;
  if (has_ctrl) {
    for (const auto& n : ex->actuated) header.push_back(n + "_qdes_rad");
    for (const auto& n : ex->actuated) header.push_back(n + "_tau_Nm");
    header.push_back("saturated_dofs");
  }
  for (const auto& t : ex->tips)
    for (const char* ax : {"x", "y", "z"}) header.push_back(fingerOf(t) + "_tip_" + ax + "_m");
  const bool cartesian = !ex->cartesian_tip.empty();
  if (cartesian)
    for (const char* ax : {"x", "y", "z"}) header.push_back(fingerOf(ex->cartesian_tip) + "_tipdes_" + ax + "_m");
  std::vector<std::string> pair_names;
  if (ex->contacts) {
    const int no = ex->contacts->numObjects();
    for (const auto& p : ex->contacts->points())
      for (const auto& o : ex->contacts->objects()) pair_names.push_back(no == 1 ? p.name : p.name + "_" + o.spec.name);
    for (const auto& n : pair_names) {
      header.push_back(n + "_depth_m");
      header.push_back(n + "_fn_N");
    }
  }

  // A previous run's files in out_dir must never pass for this run's results.
  fs::create_directories(out_dir);
  for (const char* stale : {"meta.json", "trajectory.csv", "trajectory.partial.csv", "trajectory.csv.partial"})
    fs::remove(fs::path(out_dir) / stale);
  CsvWriter csv((fs::path(out_dir) / "trajectory.csv").string(), header);
  std::vector<double> q0v(ex->q0.begin(), ex->q0.end()), qfv(ex->qf.begin(), ex->qf.end());
  MetricsAccumulator metrics(cfg.duration_s, has_ctrl ? q0v : std::vector<double>{},
                             has_ctrl ? qfv : std::vector<double>{});
  std::vector<double> row(header.size()), err, qa, tip_err, fn;
  SimTK::Vec3 p_des(NAN);
  // the last sampled state with finite q, u: meta.json's last_good_state if the run fails
  double last_good_t = NAN;
  std::vector<double> last_good_q, last_good_u;
  auto onSample = [&](const SimTK::State& s) {
    bool finite = true;
    for (int j : ex->moving)
      finite = finite && std::isfinite(s.getQ()[joints[j].q_index]) && std::isfinite(s.getU()[joints[j].q_index]);
    if (finite) {
      last_good_t = s.getTime();
      last_good_q.clear();
      last_good_u.clear();
      for (int j : ex->moving) last_good_q.push_back(s.getQ()[joints[j].q_index]);
      for (int j : ex->moving) last_good_u.push_back(s.getU()[joints[j].q_index]);
    }
    size_t c = 0;
    row[c++] = s.getTime();
    for (int j : ex->moving) row[c++] = s.getQ()[joints[j].q_index];
    for (int j : ex->moving) row[c++] = s.getU()[joints[j].q_index];
    err.clear();
    qa.clear();
    bool saturated = false;
    if (has_ctrl) {
      const ControlSample cs = ex->controller->sample(s);
      for (int a = 0; a < na; ++a) row[c++] = cs.q_des.size() == na ? cs.q_des[a] : NAN;
      for (int a = 0; a < na; ++a) row[c++] = cs.tau[a];
      row[c++] = cs.numSaturated();
      saturated = cs.numSaturated() > 0;
      for (int a = 0; a < na; ++a) {
        qa.push_back(cs.q[a]);
        if (cs.q_des.size() == na) err.push_back(cs.q_des[a] - cs.q[a]);
      }
      tip_err.clear();
      for (size_t i = 0; i < cs.p_des_W.size() && i < cs.p_W.size(); ++i) tip_err.push_back((cs.p_des_W[i] - cs.p_W[i]).norm());
      if (cartesian) p_des = cs.p_des_W.empty() ? SimTK::Vec3(NAN) : cs.p_des_W.front();
    }
    for (const auto& t : ex->tips) {
      const SimTK::Vec3 p = stationLocationInWorld(model, s, t, SimTK::Vec3(0));
      for (int i = 0; i < 3; ++i) row[c++] = p[i];
    }
    if (cartesian)
      for (int i = 0; i < 3; ++i) row[c++] = p_des[i];
    fn.clear();
    if (ex->contacts) {
      for (const ContactReport& r : ex->contacts->report(s)) {
        row[c++] = r.penetration_m;
        row[c++] = r.normal_force_N;
        fn.push_back(r.normal_force_N);
      }
    }
    csv.row(row);
    metrics.add(s.getTime(), err, qa, tip_err, fn, saturated);
  };

  SimulationOptions so;
  so.integrator = cfg.integrator.name;
  so.accuracy = cfg.integrator.accuracy;
  so.t_final_s = cfg.duration_s;
  so.sample_dt_s = cfg.sample_interval_s;
  so.max_steps = cfg.integrator.max_steps;
  so.min_step_s = cfg.integrator.min_step_s;
  if (ex->contacts) so.events = ex->contacts->eventFunctions();
  SimulationResult sim;
  try {
    sim = simulate(model, ex->state, so, onSample);
  } catch (const std::invalid_argument& e) {
    fail(cfg, "integrator", e.what());
  }

  RunOutcome out;
  out.ok = sim.status == RunStatus::Ok;
  out.status = out.ok ? "ok" : "failed";
  out.t_end_s = sim.t_end_s;
  out.reason = sim.reason;
  out.metrics = metrics.finish();
  const std::string traj = out.ok ? csv.finish() : csv.abandon();
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  ordered_json meta;
  if (!options.sweep_meta_json.empty()) {
    const ordered_json sm = ordered_json::parse(options.sweep_meta_json);
    meta["run_index"] = sm["run_index"];
    meta["run_id"] = sm["run_id"];
    meta["sweep"] = sm;
  }
  meta["handsim_version"] = HANDSIM_VERSION;
  meta["git_revision"] = HANDSIM_GIT_REV;
  meta["status"] = out.status;
  meta["t_end_s"] = out.t_end_s;
  meta["reason"] = out.reason;
  meta["trajectory"] = fs::path(traj).filename().string();
  meta["trajectory_complete"] = out.ok;
  meta["samples"] = csv.rows();
  if (!out.ok) {
    // q, u by joint name at the last sample written (null if none was finite)
    ordered_json lg;
    if (std::isfinite(last_good_t)) {
      lg["time_s"] = last_good_t;
      ordered_json q, u;
      for (size_t i = 0; i < ex->moving.size(); ++i) {
        q[joints[ex->moving[i]].name] = last_good_q[i];
        u[joints[ex->moving[i]].name] = last_good_u[i];
      }
      lg["q_rad"] = q;
      lg["u_rad_per_s"] = u;
    }
    meta["last_good_state"] = lg;
  }
  ordered_json st;
  st["name"] = cfg.integrator.name;
  st["accuracy"] = cfg.integrator.accuracy;
  st["steps"] = sim.stats.steps;
  st["rhs_evaluations"] = sim.stats.rhs_evaluations;
  st["jacobian_evaluations"] = sim.stats.jacobian_evaluations;
  st["error_test_failures"] = sim.stats.error_test_failures;
  st["convergence_failures"] = sim.stats.convergence_failures;
  st["projections"] = sim.stats.projections;
  st["root_events"] = sim.stats.root_events;
  meta["integrator"] = st;
  ordered_json mj;
  const auto names = metricNames();
  const auto values = metricValues(out.metrics);
  for (size_t i = 0; i < names.size(); ++i) mj[names[i]] = std::isfinite(values[i]) ? ordered_json(values[i]) : ordered_json(nullptr);
  meta["metrics"] = mj;
  if (has_ctrl) {
    ordered_json sat;
    for (int a = 0; a < na; ++a) sat[ex->actuated[a]] = ex->controller->saturationEvents(ex->state)[a];
    meta["saturation_events"] = sat;
  }
  meta["config"] = ordered_json::parse(configToJson(cfg));
  meta["wall_time_s"] = out.wall_time_s;
  writeFileAtomic((fs::path(out_dir) / "meta.json").string(), meta.dump(2) + "\n");
  return out;
}

}  // namespace handsim
