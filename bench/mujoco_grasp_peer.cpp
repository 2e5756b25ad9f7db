// MuJoCo 2.2 peer of handsim's kind-grasp mug example (hand-scale
// speed), side by side with handsim in one program run.
//
// The scene is generated here from handsim's own inputs, not hand-written:
// the URDF (model/urdf_loader.h; bodies, inertias, joint origins/axes/limits,
// damping), the mimic couplings (HandModel: multiplier/offset resolved to the
// root leader) as MuJoCo joint equalities (polycoef = offset, multiplier), the
// fixed object of objects.0 as a world geom (cylinder here), and the contact
// geometry as the SAME small spheres handsim samples on the link boxes
// (experiments/kinds/common.h sampledContactPoints: spacing, radius, faces),
// each a MuJoCo sphere geom that collides only with the object.
//
// Contact law mapping (MuJoCo's soft constraint is not a spring-damper law;
// this is the closest it allows). For a contact row in the quadratic zone
// MuJoCo's solver gives exactly  f R = aref - J a,  with R = (1-d)/d A_d,
// A_d = body_invweight0 (the "diagApprox" of the normal row; the object is
// World: 0), aref = -B v - K d r, and for a negative (direct) solref
// K = -solref[0]/d², B = -solref[1]/d (constant impedance d = solimp[0] =
// solimp[1]). Choosing, per sphere geom (after compile, from its body's
// invweight0),
//     solref = (-Ke (1-d) A_d, -Be (1-d) A_d)
// makes aref / R = Ke δ + Be δ̇ (δ = -r penetration), so MuJoCo's normal force is
//     f = Ke δ + Be δ̇ + m_x δ̈,   m_x = d / ((1-d) A_d),
// handsim's linear law (clamped at 0: MuJoCo never pulls either) plus a virtual
// inertia m_x on the contact normal, which vanishes as d -> 0 (d = --imp,
// default 0.01: m_x ≈ 1 % of the link's mean translational mass at qpos0).
// Friction (elliptic cone, condim 3, mu from handsim's material table): the
// friction rows have K = 0, aref = -B v_t and R_t = R / impratio, so below the
// cone MuJoCo's friction is viscous, f_t = -impratio (Be v_t + m_x a_t), up to
// mu f_n. handsim's regularised Coulomb is viscous with slope mu Fn / v_tr
// (v_tr = 1 mm/s) up to mu Fn: the slopes agree at one normal force only.
// Default impratio = 50 matches them at Fn = 1 N (mu 1 · 1 N / (1e-3 m/s ·
// 20 N s/m)), a choice made before comparing any result; --impratio changes it.
// Joint limits: handsim's MobilityLinearStop k = hand.limit_stiffness (1e3 N m/
// rad) maps the same way onto jnt_solref with the dof's invweight0; its
// dissipation (k d x ẋ, zero at onset) has no MuJoCo form: B = 0 here.
// Couplings: handsim's CoordinateCoupler is a hard constraint; MuJoCo's
// equality is soft, made as stiff as its Euler allows (timeconst 2 dt, d 0.99).
//
// Controller: control/auto_grasp.h re-implemented on mjData (same servo,
// ramp, contact stop with grip torque, leader hold Kp x20 after breakaway,
// re-engagement with hysteresis), evaluated once per step at the step's state
// (in mjcb_control, after collision detection). handsim locates contact onset
// and breakaway as CVODE roots; here they are seen at the first 1 ms step
// after the crossing, and a clutch's eq_active change (mjModel in 2.2) takes
// effect from the next step (the equality rows of this step exist already).
//
// Finding (barrett_grasp_cylinder.yaml): at dt = 1 ms MuJoCo's Euler is
// unstable on the broken-away distal servo: the motor drives the follower in
// motor coordinates, so its damping is kd / m² = 0.45 N m s/rad on a distal
// inertia of ~7.5e-5 kg m² (kd dt / (m² I) ≈ 6 > 2, explicit in velocity);
// the clutch then chatters (7 breakaway/re-engage cycles) and the distal
// angles end ~20° off handsim's. At --dt 1e-4 the run is clean (one breakaway,
// no re-engagement, same stop links, final angles within 0.5°). Both are
// reported; nothing here is tuned to make them agree.
//
// Usage: handsim_mujoco_grasp_peer CONFIG [--reps N] [--handsim] [--handsim-reps N]
//          [--csv FILE] [--imp D] [--impratio R] [--dt S] [--mjcf FILE]
//   --handsim: also time handsim's simulate() on the same config (the kind's
//   build, ExperimentRun, excluded like MuJoCo's compile; samples at the
//   config's sample_interval_s with a no-op callback, so no GWS per sample
//   and no files), report final joint-angle differences and the time ratio.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "contact/friction_table.h"
#include "sim/integrators.h"
#include "control/auto_grasp.h"
#include "experiments/config.h"
#include "experiments/experiment.h"
#include "experiments/kinds/common.h"
#include "experiments/object_config.h"
#include "model/hand_model.h"
#include "model/urdf_loader.h"

namespace {

constexpr double kDeg = M_PI / 180;

std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
std::string vec3(const SimTK::Vec3& v) { return num(v[0]) + " " + num(v[1]) + " " + num(v[2]); }
std::string quat(const SimTK::Rotation& R) {
  const SimTK::Quaternion q = R.convertRotationToQuaternion();
  return num(q[0]) + " " + num(q[1]) + " " + num(q[2]) + " " + num(q[3]);
}
double wallNow_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// ---------------------------------------------------------------- the scene

struct Motor {        // control/auto_grasp.h AutoGraspMotor + its leader
  std::string joint;
  int leader = -1;    // index into model.joints()
  double v = 0, kp = 0, kd = 0, limit = 1, grip = 0;
  double lo = 0, hi = 0;  // motorRange
  int clutch = -1;
};
struct Clutch {
  std::string follower;
  int joint = -1, motor = -1;
  double m = 1, o = 0, torque = 0;
  double f_lo = -INFINITY, f_hi = INFINITY;  // follower's range in motor coordinates
  int eq = -1;                                // MuJoCo equality id
};

struct Scene {
  std::vector<std::string> moving;            // moving joints, desc order (trajectory.csv order)
  std::vector<Motor> motors;
  std::vector<Clutch> clutches;
  std::vector<std::vector<int>> path;         // per link of model.links(): joints before it (index into joints)
  std::vector<std::string> link_names;
  std::map<std::string, int> joint_index;     // model.joints() index by name
  std::vector<handsim::JointInfo> joints;
  std::vector<double> q0;                     // per model joint (moving): initial angle
  double duration_s = 1.5;
  double hysteresis = 1e-4, hold_scale = 20;  // AutoGraspOptions defaults
  double Ke = 0, Be = 0, mu = 1, limit_k = 1e3;
  int n_spheres = 0;
};

// The config's grasp.auto_grasp (resolved record: config units, deg).
double rec(const YAML::Node& n, const char* key, double def) { return n[key] ? n[key].as<double>() : def; }

Scene makeScene(const handsim::Config& cfg, const handsim::HandModel& model) {
  Scene sc;
  sc.joints = model.joints();
  for (size_t j = 0; j < sc.joints.size(); ++j) sc.joint_index[sc.joints[j].name] = static_cast<int>(j);
  for (const auto& j : sc.joints)
    if (j.type != handsim::JointType::Fixed) sc.moving.push_back(j.name);
  for (const auto& l : model.links()) sc.link_names.push_back(l.name);
  const YAML::Node ag = cfg.record["grasp"]["auto_grasp"];
  if (ag["reverse_at_s"] && !ag["reverse_at_s"].IsNull()) throw std::runtime_error("grasp.auto_grasp.reverse_at_s: not supported by this peer");
  if (ag["velocity_mm_per_s"] && ag["velocity_mm_per_s"].size() > 0) throw std::runtime_error("prismatic motors: not supported by this peer");
  // initial q (actuated), followers on their coupling
  SimTK::Vector q0a, u0a;
  handsim::initialActuatedState(cfg, model, q0a, u0a);
  sc.q0.assign(sc.joints.size(), 0);
  for (int a = 0; a < model.numActuated(); ++a) sc.q0[model.actuatedJoints()[a]] = q0a[a];
  for (size_t j = 0; j < sc.joints.size(); ++j)
    if (sc.joints[j].coupled) sc.q0[j] = sc.joints[j].multiplier * sc.q0[sc.joints[j].leader] + sc.joints[j].offset;
  const double close_time = rec(ag, "close_time_s", 1);
  for (int a = 0; a < model.numActuated(); ++a) {
    Motor m;
    m.leader = model.actuatedJoints()[a];
    m.joint = sc.joints[m.leader].name;
    m.kp = rec(ag, "kp_Nm_per_rad", 2);
    m.kd = rec(ag, "kd_Nms_per_rad", 0.05);
    m.limit = rec(ag, "torque_limit_Nm", 1);
    m.grip = rec(ag, "grip_torque_Nm", 0.2);
    std::tie(m.lo, m.hi) = handsim::motorRange(model, a);
    m.v = handsim::defaultClosingVelocity(m.lo, m.hi, q0a[a], close_time);
    if (ag["velocity_deg_per_s"] && ag["velocity_deg_per_s"][m.joint]) m.v = ag["velocity_deg_per_s"][m.joint].as<double>() * kDeg;
    sc.motors.push_back(m);
  }
  if (ag["breakaway"])
    for (const auto& f : ag["breakaway"]) {
      Clutch c;
      c.follower = f.as<std::string>();
      c.joint = sc.joint_index.at(c.follower);
      const handsim::JointInfo& j = sc.joints[c.joint];
      if (!j.coupled) throw std::runtime_error("breakaway follower " + c.follower + " is not coupled");
      c.m = j.multiplier;
      c.o = j.offset;
      c.torque = rec(ag, "breakaway_torque_Nm", 0.3);
      c.motor = sc.joints[j.leader].actuated_index;
      if (j.has_limits) {
        c.f_lo = (j.lower - j.offset) / j.multiplier;
        c.f_hi = (j.upper - j.offset) / j.multiplier;
      }
      sc.motors[c.motor].clutch = static_cast<int>(sc.clutches.size());
      sc.clutches.push_back(c);
    }
  sc.path = handsim::jointsBeforeLinks(model);  // joints before each link, as auto_grasp.cpp
  sc.duration_s = cfg.duration_s;
  sc.Ke = cfg.objects.at(0).stiffness_N_per_m;
  sc.Be = cfg.objects.at(0).damping_N_s_per_m;
  sc.limit_k = cfg.hand.limit_stiffness_Nm_per_rad;
  return sc;
}

// MJCF: bodies from the URDF tree (massless leaf links dropped), hinge joints
// with limits and damping, joint equalities for the couplings, the object,
// one sphere geom per handsim contact point.
std::string graspMjcf(const handsim::Config& cfg, const handsim::HandDescription& desc, const handsim::HandModel& model,
                      const std::vector<handsim::ContactPointSpec>& points, double dt, Scene& sc) {
  const handsim::ModelOptions mo = handsim::modelOptions(cfg.hand);
  std::map<std::string, std::vector<const handsim::ContactPointSpec*>> by_link;
  for (const auto& p : points) by_link[p.link].push_back(&p);
  std::function<std::string(const std::string&)> bodyOf = [&](const std::string& link) -> std::string {
    const handsim::LinkSpec& l = desc.links.at(desc.findLink(link));
    std::string inner;
    if (l.has_inertial && l.mass_kg > 0) {
      const SimTK::Mat33 I = l.I_Com_L.toMat33();
      inner += "<inertial pos='" + vec3(l.p_LCom) + "' mass='" + num(l.mass_kg) + "' fullinertia='" + num(I(0, 0)) + " " +
               num(I(1, 1)) + " " + num(I(2, 2)) + " " + num(I(0, 1)) + " " + num(I(0, 2)) + " " + num(I(1, 2)) + "'/>";
    }
    int k = 0;
    for (const auto* p : by_link[link])
      inner += "<geom name='" + link + "_s" + std::to_string(k++) + "' class='contact' pos='" + vec3(p->p_L) + "' size='" +
               num(p->radius_m) + "'" + (p->mu_static != sc.mu ? " friction='" + num(p->mu_static) + " 0 0'" : std::string()) +
               "/>";
    sc.n_spheres += k;
    for (const auto& j : desc.joints) {
      if (j.parent != link) continue;
      const handsim::LinkSpec& c = desc.links.at(desc.findLink(j.child));
      bool has_children = false;
      for (const auto& j2 : desc.joints) has_children = has_children || j2.parent == j.child;
      if (!(c.has_inertial && c.mass_kg > 0) && !has_children && by_link[j.child].empty()) continue;  // massless tip frame
      std::string b = "<body name='" + j.child + "' pos='" + vec3(j.X_PJ.p()) + "' quat='" + quat(j.X_PJ.R()) + "'>";
      if (j.type == handsim::JointType::Revolute || j.type == handsim::JointType::Continuous) {
        b += "<joint name='" + j.name + "' type='hinge' axis='" + vec3(SimTK::Vec3(j.axis_J)) + "'";
        if (j.has_limits && j.type == handsim::JointType::Revolute && mo.joint_limit_stops)
          b += " limited='true' range='" + num(j.lower) + " " + num(j.upper) + "'";
        if (j.damping > 0) b += " damping='" + num(j.damping) + "'";
        b += "/>";
      } else if (j.type != handsim::JointType::Fixed) {
        throw std::runtime_error("joint " + j.name + ": only revolute/fixed joints in this peer");
      }
      inner += b + bodyOf(j.child) + "</body>";
    }
    return inner;
  };
  const auto& o = cfg.objects.at(0);
  if (!o.fixed) throw std::runtime_error("objects.0: a fixed object only");
  const handsim::ContactObjectSpec os = handsim::toContactObjectSpec(o);
  std::string obj, assets;
  // a convex hull as an inline mesh asset (MuJoCo collides with its convex hull, as handsim)
  auto meshGeom = [&](const std::string& name, const handsim::ConvexMesh& mesh, const SimTK::Transform& X_WP) {
    std::string v;
    for (const SimTK::Vec3& p : mesh.vertices_O) v += (v.empty() ? "" : " ") + vec3(p);
    assets += "<mesh name='" + name + "' vertex='" + v + "'/>";
    obj += "<geom name='" + name + "' type='mesh' mesh='" + name + "' pos='" + vec3(X_WP.p()) + "' quat='" + quat(X_WP.R()) +
           "' contype='1' conaffinity='0' priority='0'/>";
  };
  if (os.shape == handsim::ObjectShape::Union) {
    // a convex decomposition: one mesh geom per part (box parts as boxes)
    for (size_t k = 0; k < os.parts.size(); ++k) {
      const handsim::ContactObjectPart& part = os.parts[k];
      const SimTK::Transform X_WP = os.X_WO * part.X_OP;
      if (part.shape == handsim::ObjectShape::ConvexMesh) {
        meshGeom("object_" + std::to_string(k), *part.mesh, X_WP);
      } else if (part.shape == handsim::ObjectShape::Box) {
        obj += "<geom name='object_" + std::to_string(k) + "' type='box' pos='" + vec3(X_WP.p()) + "' quat='" + quat(X_WP.R()) +
               "' size='" + vec3(part.box_half_extents_m) + "' contype='1' conaffinity='0' priority='0'/>";
      } else {
        throw std::runtime_error("objects.0: union parts: mesh or box only in this peer");
      }
    }
  } else if (os.shape == handsim::ObjectShape::ConvexMesh) {
    meshGeom("object", *os.mesh, os.X_WO);
  } else {
    if (o.shape != "cylinder" && o.shape != "box" && o.shape != "sphere")
      throw std::runtime_error("objects.0: cylinder, box, sphere, mesh or union only");
    obj = "<geom name='object' type='" + o.shape + "' pos='" + vec3(os.X_WO.p()) + "' quat='" + quat(os.X_WO.R()) + "' size='";
    if (o.shape == "cylinder") obj += num(os.radius_m) + " " + num(os.cylinder_half_length_m);
    else if (o.shape == "sphere") obj += num(os.radius_m);
    else obj += vec3(os.box_half_extents_m);
    obj += "' contype='1' conaffinity='0' priority='0'/>";
  }
  std::string eq;
  for (const auto& j : model.joints()) {
    if (!j.coupled) continue;
    eq += "<joint name='eq_" + j.name + "' joint1='" + j.name + "' joint2='" + model.joints()[j.leader].name +
          "' polycoef='" + num(j.offset) + " " + num(j.multiplier) + " 0 0 0' solref='" + num(2 * dt) +
          " 1' solimp='0.99 0.99 0.001 0.5 2'/>";
  }
  const SimTK::Vec3 g = mo.gravity_W;
  // contact spheres: contype 0 / conaffinity 1 -> they touch only the object (contype 1),
  // never each other; priority 1: their solref/solimp/friction are used
  return "<mujoco model='" + desc.name + "_grasp'><compiler angle='radian' inertiafromgeom='false'/>"
         "<option timestep='" + num(dt) + "' integrator='Euler' cone='elliptic' gravity='" + vec3(g) + "'/>"
         // room for up to 2000 contacts (MuJoCo 2.2 drops contacts beyond nconmax; its
         // constraint matrices are njmax² dense, so njmax stays at 3 rows a contact)
         "<size nconmax='" + std::to_string(std::min(2000, std::max(100, static_cast<int>(points.size())))) + "' njmax='" +
         std::to_string(std::min(6000, std::max(500, 3 * static_cast<int>(points.size())))) + "'/>"
         "<default><default class='contact'><geom type='sphere' contype='0' conaffinity='1' condim='3' priority='1' "
         "friction='" + num(sc.mu) + " 0 0' margin='0'/></default></default>"
         "<asset>" + assets + "</asset><worldbody>" + obj + "<body name='" + desc.root_link + "' pos='" + vec3(mo.X_WRoot.p()) + "' quat='" +
         quat(mo.X_WRoot.R()) + "'>" + bodyOf(desc.root_link) + "</body></worldbody><equality>" + eq +
         "</equality></mujoco>";
}

// ---------------------------------------------------------------- the controller on mjData

struct MotorState {
  bool stopped = false;
  double anchor_t = 0, anchor_q = 0, hold_q = 0, stop_t = -1;
  int stopped_by = -1;
};
struct ClutchState {
  bool engaged = true;
  int breakaways = 0, reengagements = 0;
  double first_t = -1, leader_hold = 0;
};

struct Controller {
  const Scene* sc = nullptr;
  mjModel* m = nullptr;                 // eq_active is toggled here (mjModel in MuJoCo 2.2)
  std::vector<int> qadr;                // per model joint: qpos address (-1 fixed)
  std::vector<int> dadr;                // per model joint: dof address
  std::vector<int> geom_link;           // per MuJoCo geom: index into sc->link_names, or -1
  std::vector<MotorState> ms;
  std::vector<ClutchState> cs;

  void reset(const mjData* d) {
    ms.assign(sc->motors.size(), {});
    cs.assign(sc->clutches.size(), {});
    for (size_t a = 0; a < ms.size(); ++a) {
      ms[a].anchor_t = d->time;
      ms[a].anchor_q = d->qpos[qadr[sc->motors[a].leader]];
    }
    for (const Clutch& c : sc->clutches) m->eq_active[c.eq] = 1;
  }
  double qRef(int a, double t, double* v_ref) const {
    const Motor& mo = sc->motors[a];
    if (ms[a].stopped) {
      *v_ref = 0;
      return ms[a].hold_q;
    }
    double lo = mo.lo, hi = mo.hi;
    if (mo.clutch >= 0 && !cs[mo.clutch].engaged) {
      lo = sc->clutches[mo.clutch].f_lo;
      hi = sc->clutches[mo.clutch].f_hi;
    }
    const double q = ms[a].anchor_q + mo.v * (t - ms[a].anchor_t);
    const double qc = std::clamp(q, std::min(lo, ms[a].anchor_q), std::max(hi, ms[a].anchor_q));
    *v_ref = qc == q ? mo.v : 0;
    return qc;
  }
  double motorTorque(const mjData* d, int a, double* q_mot_out) const {
    const Motor& mo = sc->motors[a];
    double q, u;
    if (mo.clutch >= 0 && !cs[mo.clutch].engaged) {
      const Clutch& c = sc->clutches[mo.clutch];
      q = (d->qpos[qadr[c.joint]] - c.o) / c.m;
      u = d->qvel[dadr[c.joint]] / c.m;
    } else {
      q = d->qpos[qadr[mo.leader]];
      u = d->qvel[dadr[mo.leader]];
    }
    double v_ref = 0;
    const double q_ref = qRef(a, d->time, &v_ref);
    if (q_mot_out) *q_mot_out = q;
    return std::clamp(mo.kp * (q_ref - q) + mo.kd * (v_ref - u), -mo.limit, mo.limit);
  }
  // switching (auto_grasp.cpp onRoot: clutches, then contact stops), then torques
  void step(mjData* d) {
    const double t = d->time;
    std::vector<double> q_ref(ms.size());
    for (size_t a = 0; a < ms.size(); ++a) {
      double v;
      q_ref[a] = qRef(static_cast<int>(a), t, &v);
    }
    for (size_t c = 0; c < cs.size(); ++c) {
      const Clutch& cl = sc->clutches[c];
      const int a = cl.motor;
      const double dir = sc->motors[a].v > 0 ? 1 : (sc->motors[a].v < 0 ? -1 : 0);
      if (cs[c].engaged) {
        if (dir > 0 && !ms[a].stopped && cl.torque - dir * motorTorque(d, a, nullptr) < 0) {
          cs[c].engaged = false;
          cs[c].leader_hold = q_ref[a];
          if (cs[c].breakaways++ == 0) cs[c].first_t = t;
          m->eq_active[cl.eq] = 0;
        }
      } else if (d->qpos[qadr[cl.joint]] - (cl.m * d->qpos[qadr[sc->motors[a].leader]] + cl.o) + sc->hysteresis < 0) {
        cs[c].engaged = true;
        ++cs[c].reengagements;
        m->eq_active[cl.eq] = 1;
      }
    }
    // contact stops (latchContacts): a link touches when one of its spheres penetrates
    std::vector<bool> in_contact(sc->link_names.size(), false);
    for (int i = 0; i < d->ncon; ++i) {
      if (d->contact[i].dist >= 0) continue;
      for (int g : {d->contact[i].geom1, d->contact[i].geom2})
        if (geom_link[g] >= 0) in_contact[geom_link[g]] = true;
    }
    for (size_t l = 0; l < in_contact.size(); ++l) {
      if (!in_contact[l]) continue;
      const std::vector<int>& path = sc->path[l];
      for (int j : path) {
        const handsim::JointInfo& ji = sc->joints[j];
        const int a = ji.actuated_index >= 0 ? ji.actuated_index : (ji.coupled ? sc->joints[ji.leader].actuated_index : -1);
        if (a < 0 || ms[a].stopped) continue;
        const int c = sc->motors[a].clutch;
        if (c >= 0 && std::find(path.begin(), path.end(), sc->clutches[c].joint) == path.end()) continue;
        const Motor& mo = sc->motors[a];
        double v = 0, q_mot = 0;
        const double qr = qRef(a, t, &v);
        motorTorque(d, a, &q_mot);
        const double dir = mo.v > 0 ? 1 : (mo.v < 0 ? -1 : 0);
        const double grip_q = mo.kp > 0 ? q_mot + dir * mo.grip / mo.kp : qr;
        ms[a].hold_q = dir >= 0 ? std::max(qr, grip_q) : std::min(qr, grip_q);
        ms[a].stopped = true;
        ms[a].stop_t = t;
        ms[a].stopped_by = static_cast<int>(l);
      }
    }
    // torques (calcForce)
    mju_zero(d->qfrc_applied, m->nv);
    for (size_t a = 0; a < ms.size(); ++a) {
      const Motor& mo = sc->motors[a];
      const double tau = motorTorque(d, static_cast<int>(a), nullptr);
      if (mo.clutch >= 0 && !cs[mo.clutch].engaged) {
        const Clutch& cl = sc->clutches[mo.clutch];
        d->qfrc_applied[dadr[cl.joint]] += tau / cl.m;
        const int la = dadr[mo.leader];
        d->qfrc_applied[la] += std::clamp(sc->hold_scale * mo.kp * (cs[mo.clutch].leader_hold - d->qpos[qadr[mo.leader]]) -
                                              mo.kd * d->qvel[la],
                                          -mo.limit, mo.limit);
      } else {
        d->qfrc_applied[dadr[mo.leader]] += tau;
      }
    }
  }
};

Controller* g_ctrl = nullptr;
void controlCallback(const mjModel*, mjData* d) { g_ctrl->step(d); }

// ---------------------------------------------------------------- one result

struct Result {
  std::string engine;
  double wall_ms = INFINITY;
  int reps = 0;
  long steps = 0;
  std::map<std::string, double> q_deg;          // moving joints
  std::map<std::string, double> breakaway_s;    // follower -> first breakaway time (< 0: never)
  int contacts_end = 0;
  std::string note;
};

Result runMujoco(mjModel* m, Controller& ctrl, const Scene& sc, int reps) {
  Result r;
  r.engine = "mujoco-euler-dt" + num(m->opt.timestep);
  mjData* d = mj_makeData(m);
  const long n = std::lround(sc.duration_s / m->opt.timestep);
  r.steps = n;
  const bool trace = std::getenv("MJ_TRACE") != nullptr;  // debugging: joint angles and contacts every 10 steps
  for (int rep = 0; rep < reps; ++rep) {
    mj_resetData(m, d);
    for (size_t j = 0; j < sc.joints.size(); ++j)
      if (ctrl.qadr[j] >= 0) d->qpos[ctrl.qadr[j]] = sc.q0[j];
    ctrl.reset(d);
    const double w0 = wallNow_s();
    for (long k = 0; k < n; ++k) {
      mj_step(m, d);
      if (trace && rep == 0 && k % 10 == 0) {
        std::fprintf(stderr, "t %.3f q", d->time);
        for (int i = 0; i < m->nq; ++i) std::fprintf(stderr, " %.3f", d->qpos[i] / kDeg);
        std::fprintf(stderr, " u3 %.2f f %.3f %.3f", d->qvel[2], d->qfrc_applied[1], d->qfrc_applied[2]);
        std::fprintf(stderr, " eq %d %d %d %d ncon %d:", m->eq_active[0], m->eq_active[1], m->eq_active[2], m->eq_active[3], d->ncon);
        for (int i = 0; i < d->ncon; ++i)
          std::fprintf(stderr, " %s(%.2e)", mj_id2name(m, mjOBJ_GEOM, d->contact[i].geom2), d->contact[i].dist);
        std::fprintf(stderr, "\n");
      }
    }
    r.wall_ms = std::min(r.wall_ms, 1e3 * (wallNow_s() - w0));
    ++r.reps;
  }
  // final state: contacts of the final configuration (without running the controller once more)
  mjcb_control = nullptr;
  mj_forward(m, d);
  mjcb_control = controlCallback;
  for (size_t j = 0; j < sc.joints.size(); ++j)
    if (ctrl.qadr[j] >= 0) r.q_deg[sc.joints[j].name] = d->qpos[ctrl.qadr[j]] / kDeg;
  for (size_t c = 0; c < sc.clutches.size(); ++c) {
    r.breakaway_s[sc.clutches[c].follower] = ctrl.cs[c].first_t;
    r.note += sc.clutches[c].follower + " breakaways=" + std::to_string(ctrl.cs[c].breakaways) +
              " reengagements=" + std::to_string(ctrl.cs[c].reengagements) + " ";
  }
  for (int i = 0; i < d->ncon; ++i) r.contacts_end += d->contact[i].dist < 0;
  int warnings = 0;
  for (int w = 0; w < mjNWARNING; ++w) warnings += d->warning[w].number;
  bool finite = true;
  for (int i = 0; i < m->nq; ++i) finite = finite && std::isfinite(d->qpos[i]);
  r.note += std::string(finite ? "" : "NaN ") + (warnings ? "warnings=" + std::to_string(warnings) : "");
  std::string stops;
  for (size_t a = 0; a < ctrl.ms.size(); ++a)
    if (ctrl.ms[a].stopped)
      stops += sc.motors[a].joint + "@" + num(std::round(ctrl.ms[a].stop_t * 1e4) / 1e4) + "s(" +
               sc.link_names[ctrl.ms[a].stopped_by] + ") ";
  std::cerr << "mujoco motor stops: " << stops << "\n";
  mj_deleteData(d);
  return r;
}

// handsim: the kind's build (excluded from the time), then simulate() as the runner calls it.
Result runHandsim(const handsim::Config& cfg, int reps) {
  Result r;
  r.engine = "handsim-" + cfg.integrator.name;
  std::unique_ptr<handsim::ExperimentRun> run;
  handsim::SimulationResult sim;
  for (int rep = 0; rep < reps; ++rep) {
    run = cfg.experiment->build(cfg);
    handsim::SimulationOptions so;
    so.integrator = handsim::integratorFromName(cfg.integrator.name);
    so.accuracy = cfg.integrator.accuracy;
    so.t_final_s = run->finalTime(cfg);
    so.sample_dt_s = cfg.sample_interval_s;
    so.max_steps = cfg.integrator.max_steps;
    so.min_step_s = cfg.integrator.min_step_s;
    so.events = run->events();
    const double w0 = wallNow_s();
    sim = handsim::simulate(run->model(), run->state(), so, [](const SimTK::State&) {});
    r.wall_ms = std::min(r.wall_ms, 1e3 * (wallNow_s() - w0));
    ++r.reps;
  }
  r.steps = sim.stats.steps;
  const handsim::HandModel& model = run->model();
  SimTK::State& s = run->state();
  model.system().realize(s, SimTK::Stage::Velocity);
  for (const auto& j : model.joints())
    if (j.type != handsim::JointType::Fixed) r.q_deg[j.name] = s.getQ()[j.q_index] / kDeg;
  handsim::RunResults res;
  run->finish(&s, res);
  for (const auto& [name, text] : res.files) {
    if (name != "quality.json") continue;
    const auto q = nlohmann::json::parse(text);
    r.contacts_end = static_cast<int>(q["contacts"].size());
    for (const auto& b : q["breakaway"]) {
      r.breakaway_s[b["follower"].get<std::string>()] = b["first_breakaway_s"].is_null() ? -1.0 : b["first_breakaway_s"].get<double>();
      r.note += b["follower"].get<std::string>() + " breakaways=" + std::to_string(b["breakaways"].get<int>()) +
                " reengagements=" + std::to_string(b["reengagements"].get<int>()) + " ";
    }
    std::string stops;
    for (const auto& mo : q["motors"])
      if (mo["stopped"].get<bool>())
        stops += mo["joint"].get<std::string>() + "@" + num(std::round(mo["stop_time_s"].get<double>() * 1e4) / 1e4) + "s(" +
                 mo["stopped_by_link"].get<std::string>() + ") ";
    std::cerr << "handsim motor stops: " << stops << "\n";
  }
  r.note += (sim.status == handsim::RunStatus::Ok ? "" : "failed: " + sim.reason) + "steps=" + std::to_string(sim.stats.steps) +
           " rhs=" + std::to_string(sim.stats.rhs_evaluations) + " roots=" + std::to_string(sim.stats.root_events);
  return r;
}

std::string csvHeader(const Scene& sc) {
  std::string h = "engine,wall_ms_best,repeats,steps";
  for (const auto& j : sc.moving) h += "," + j + "_deg";
  for (const auto& c : sc.clutches) h += "," + c.follower + "_breakaway_s";
  return h + ",contacts_end,note";
}
std::string csvRow(const Scene& sc, const Result& r) {
  std::ostringstream o;
  o.precision(8);
  o << r.engine << "," << r.wall_ms << "," << r.reps << "," << r.steps;
  for (const auto& j : sc.moving) o << "," << r.q_deg.at(j);
  for (const auto& c : sc.clutches) {
    o << ",";
    if (r.breakaway_s.at(c.follower) >= 0) o << r.breakaway_s.at(c.follower);
  }
  o << "," << r.contacts_end << ",\"" << r.note << "\"";
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: " << argv[0]
              << " CONFIG [--reps N] [--handsim] [--handsim-reps N] [--csv FILE] [--imp D] [--impratio R] [--dt S] "
                 "[--mjcf FILE]\n";
    return 2;
  }
  const std::string config_path = argv[1];
  int reps = 5, hs_reps = 3;
  bool with_handsim = false;
  double imp = 0.01, impratio = 50, dt = 1e-3;
  std::string csv_path, mjcf_path;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + ": value missing");
      return argv[++i];
    };
    if (a == "--reps") reps = std::stoi(next());
    else if (a == "--handsim") with_handsim = true;
    else if (a == "--handsim-reps") hs_reps = std::stoi(next());
    else if (a == "--csv") csv_path = next();
    else if (a == "--imp") imp = std::stod(next());
    else if (a == "--impratio") impratio = std::stod(next());
    else if (a == "--dt") dt = std::stod(next());
    else if (a == "--mjcf") mjcf_path = next();
    else {
      std::cerr << "unknown option " << a << "\n";
      return 2;
    }
  }
  if (!(imp >= mjMINIMP && imp <= mjMAXIMP)) {
    std::cerr << "--imp must be in [" << mjMINIMP << ", " << mjMAXIMP << "]\n";
    return 2;
  }

  const handsim::Config cfg = handsim::loadConfig(config_path);
  if (cfg.kind != "grasp") {
    std::cerr << config_path << ": kind grasp expected\n";
    return 2;
  }
  const auto desc = handsim::handDescription(cfg);
  handsim::HandModel model(*desc, handsim::modelOptions(cfg.hand));  // joint metadata only (couplings, actuated order)
  Scene sc = makeScene(cfg, model);
  // mu: the friction table for the links' material and the object's (grasp.friction: table) or the object's mu
  const YAML::Node gr = cfg.record["grasp"];
  const std::string friction_mode = gr["friction"] ? gr["friction"].as<std::string>() : "table";
  std::map<std::string, std::string> link_mat;
  if (gr["materials"] && gr["materials"]["links"])
    for (const auto& kv : gr["materials"]["links"]) link_mat[kv.first.as<std::string>()] = kv.second.as<std::string>();
  const std::string links_default =
      gr["materials"] && gr["materials"]["links_default"] ? gr["materials"]["links_default"].as<std::string>() : "rubber";
  const std::string table_path = gr["materials"] && gr["materials"]["table"] && !gr["materials"]["table"].as<std::string>().empty()
                                     ? gr["materials"]["table"].as<std::string>()
                                     : handsim::defaultFrictionTablePath();
  const handsim::FrictionTable table = handsim::loadFrictionTable(table_path);
  auto mu_of = [&](const std::string& link) {
    if (friction_mode == "object") return cfg.objects[0].mu;
    const auto it = link_mat.find(link);
    return handsim::frictionCoefficient(table, it == link_mat.end() ? links_default : it->second, cfg.objects[0].material);
  };
  const std::vector<handsim::ContactPointSpec> points = handsim::sampledContactPoints(cfg, *desc, mu_of);
  // the spheres' friction: the first sphere's mu as the class default, the others per geom
  // (priority 1: a sphere's own friction is used against the object)
  sc.mu = points.at(0).mu_static;

  const std::string xml = graspMjcf(cfg, *desc, model, points, dt, sc);
  const std::string xml_file = mjcf_path.empty() ? "/tmp/handsim_mujoco_grasp_peer.mjcf.xml" : mjcf_path;
  std::ofstream(xml_file) << xml << "\n";
  char err[1000] = "";
  mjModel* m = mj_loadXML(xml_file.c_str(), nullptr, err, sizeof err);
  if (!m) {
    std::cerr << "mj_loadXML: " << err << "\n";
    return 1;
  }
  m->opt.impratio = impratio;
  // contact and limit parameters from the compiled inverse weights (header comment)
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_priority[g] != 1) continue;
    const double A = m->body_invweight0[2 * m->geom_bodyid[g]];
    m->geom_solref[mjNREF * g] = -sc.Ke * (1 - imp) * A;
    m->geom_solref[mjNREF * g + 1] = -sc.Be * (1 - imp) * A;
    const double si[mjNIMP] = {imp, imp, 0.001, 0.5, 2};
    mju_copy(m->geom_solimp + mjNIMP * g, si, mjNIMP);
  }
  for (int j = 0; j < m->njnt; ++j) {
    if (!m->jnt_limited[j]) continue;
    const double A = m->dof_invweight0[m->jnt_dofadr[j]];
    m->jnt_solref[mjNREF * j] = -sc.limit_k * (1 - imp) * A;
    m->jnt_solref[mjNREF * j + 1] = 0;  // 0 damping: solref[1] <= 0 is the direct form, B = 0
    const double si[mjNIMP] = {imp, imp, 0.001, 0.5, 2};
    mju_copy(m->jnt_solimp + mjNIMP * j, si, mjNIMP);
  }

  Controller ctrl;
  ctrl.sc = &sc;
  ctrl.m = m;
  for (const auto& j : sc.joints) {
    const int id = j.type == handsim::JointType::Fixed ? -1 : mj_name2id(m, mjOBJ_JOINT, j.name.c_str());
    ctrl.qadr.push_back(id < 0 ? -1 : m->jnt_qposadr[id]);
    ctrl.dadr.push_back(id < 0 ? -1 : m->jnt_dofadr[id]);
  }
  for (Clutch& c : sc.clutches) c.eq = mj_name2id(m, mjOBJ_EQUALITY, ("eq_" + c.follower).c_str());
  ctrl.geom_link.assign(m->ngeom, -1);
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_priority[g] != 1) continue;
    const std::string body = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]);
    for (size_t l = 0; l < sc.link_names.size(); ++l)
      if (sc.link_names[l] == body) ctrl.geom_link[g] = static_cast<int>(l);
  }
  g_ctrl = &ctrl;
  mjcb_control = controlCallback;
  std::cerr << "mujoco " << mj_versionString() << ": nq " << m->nq << ", " << sc.n_spheres << " contact spheres, neq " << m->neq
            << "; contact solimp d = " << imp << ", impratio = " << impratio << ", dt = " << dt << " s, "
            << std::lround(sc.duration_s / dt) << " steps; MJCF " << xml_file << "\n";

  std::vector<Result> results{runMujoco(m, ctrl, sc, reps)};
  if (with_handsim) results.push_back(runHandsim(cfg, hs_reps));

  std::ostringstream out;
  out << csvHeader(sc) << "\n";
  for (const auto& r : results) out << csvRow(sc, r) << "\n";
  std::cout << out.str();
  if (!csv_path.empty()) std::ofstream(csv_path) << out.str();
  if (results.size() == 2) {
    const Result &mj = results[0], &hs = results[1];
    std::printf("wall time (best of N, excl. model build/compile): handsim %.2f ms, mujoco %.2f ms, ratio handsim/mujoco = %.2f\n",
                hs.wall_ms, mj.wall_ms, hs.wall_ms / mj.wall_ms);
    std::printf("final joint angle difference mujoco - handsim (deg):");
    for (const auto& j : sc.moving) std::printf(" %s %+.3f", j.c_str(), mj.q_deg.at(j) - hs.q_deg.at(j));
    std::printf("\nbreakaway (s, first; '-' never):");
    for (const auto& c : sc.clutches) {
      auto t = [](double x) { return x >= 0 ? num(std::round(x * 1e4) / 1e4) : std::string("-"); };
      std::printf(" %s mujoco %s handsim %s;", c.follower.c_str(), t(mj.breakaway_s.at(c.follower)).c_str(),
                  t(hs.breakaway_s.at(c.follower)).c_str());
    }
    std::printf("\ncontacts at the end: mujoco %d, handsim %d\n", mj.contacts_end, hs.contacts_end);
  }
  mjcb_control = nullptr;
  mj_deleteModel(m);
  return 0;
}
