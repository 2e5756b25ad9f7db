#include "experiments/kinds/grasp.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include "contact/contact_object.h"
#include "contact/friction_table.h"
#include "contact/grasp_wrench_space.h"
#include "contact/grasp_validation.h"
#include "contact/link_contact_points.h"
#include "contact/tactile_pad.h"
#include "control/auto_grasp.h"
#include "control/grip_force.h"
#include "experiments/config_schema.h"
#include "experiments/experiment.h"
#include "experiments/kinds/common.h"
#include "experiments/kinds/grip.h"
#include "experiments/stop_signal.h"
#include "model/units.h"

using nlohmann::ordered_json;

namespace handsim {

namespace {


struct GraspMaterials {
  std::string table;                                  ///< friction table (default contact/materials.yaml)
  std::string links_default = "rubber";
  std::map<std::string, std::string> links;           ///< per link
};

struct AutoGraspConfig {
  std::map<std::string, double> velocity_rad_per_s;   ///< config: velocity_deg_per_s (revolute actuated joints)
  std::map<std::string, double> velocity_m_per_s;     ///< config: velocity_mm_per_s (prismatic actuated joints)
  double close_time_s = 1;                            ///< joints not listed: defaultClosingVelocity over this time
  double kp_Nm_per_rad = 2, kd_Nms_per_rad = 0.05, torque_limit_Nm = 1, grip_torque_Nm = 0.2;  // revolute motors
  double kp_N_per_m = 2000, kd_Ns_per_m = 20, force_limit_N = 40, grip_force_N = 10;            // prismatic motors
  std::vector<std::string> breakaway;                 ///< follower joints with a clutch
  double breakaway_torque_Nm = 0.3;
  std::optional<double> reverse_at_s;
};

// grasp.validate: the success test after the close (contact/grasp_validation.h).
struct ValidateConfig {
  double g_test_m_per_s2 = 9.81;
  double hold_s = 1;
  double sample_interval_s = 0.01;
  double strict_displacement_m = 0.02, strict_rotation_rad = 15 * M_PI / 180;
  double bench_displacement_m = 0.10, bench_rotation_rad = M_PI;
};

// grasp.tactile: a pad on the named faces of the links' box collision shapes.
struct TactileConfig {
  std::vector<std::string> links;     ///< empty: every link with a box collision shape
  std::vector<std::string> faces{"+z"};
  double pitch_m = 0.005;             ///< config: pitch_mm
  double depth_m = 0.001;             ///< config: depth_mm (a contact point this close to the face is on the pad)
  double threshold_N = 0;             ///< a taxel above it counts towards the contact area
};

struct GraspConfig : KindConfig {
  GraspMaterials materials;
  std::optional<ValidateConfig> validate;
  std::optional<TactileConfig> tactile;
  std::string friction = "table";                     ///< table | object
  AutoGraspConfig auto_grasp;
  std::optional<GripForceConfig> grip_force;
  long cone_edges = kDefaultConeEdges;
  bool sample_volume = false;      ///< grasp.csv: the GWS volume at every sample (the full hull) or NaN
  double quality_tolerance = 0;    ///< reuse the last sample's quality while no edge wrench moved more
};

// The last per-sample quality: reused while the same contacts' edge wrenches stay
// within `tolerance` (max norm). eps is 1-Lipschitz in the Hausdorff distance of
// the hulls, which is at most the largest wrench displacement: |Δeps| <= tolerance.
struct QualityCache {
  std::vector<int> contacts;   // report indices of the active contacts
  Wrench6Set wrenches;
  GwsResult quality;
  bool valid = false;
  bool reusable(const std::vector<int>& which, const Wrench6Set& W, double tolerance) const {
    return valid && which == contacts && W.cols() == wrenches.cols() &&
           (W.cols() == 0 || (W - wrenches).cwiseAbs().maxCoeff() <= tolerance);
  }
};

Section<GraspConfig> graspSection() {
  Section<GraspMaterials> m;
  m.file("table", &GraspMaterials::table, false)
      .text("links_default", &GraspMaterials::links_default, "rubber")
      .textMap("links", &GraspMaterials::links);
  using A = AutoGraspConfig;
  Section<A> a;
  a.numberMap("velocity_deg_per_s", &A::velocity_rad_per_s, kDeg)
      .numberMap("velocity_mm_per_s", &A::velocity_m_per_s, 1e-3)
      .num("close_time_s", &A::close_time_s, 1, Check::Positive)
      .num("kp_Nm_per_rad", &A::kp_Nm_per_rad, 2, Check::NonNegative)
      .num("kd_Nms_per_rad", &A::kd_Nms_per_rad, 0.05, Check::NonNegative)
      .num("torque_limit_Nm", &A::torque_limit_Nm, 1, Check::Positive)
      .num("grip_torque_Nm", &A::grip_torque_Nm, 0.2, Check::NonNegative)
      .num("kp_N_per_m", &A::kp_N_per_m, 2000, Check::NonNegative)
      .num("kd_Ns_per_m", &A::kd_Ns_per_m, 20, Check::NonNegative)
      .num("force_limit_N", &A::force_limit_N, 40, Check::Positive)
      .num("grip_force_N", &A::grip_force_N, 10, Check::NonNegative)
      .names("breakaway", &A::breakaway)
      .num("breakaway_torque_Nm", &A::breakaway_torque_Nm, 0.3, Check::NonNegative)
      .optNum("reverse_at_s", &A::reverse_at_s, Check::Positive);
  using V = ValidateConfig;
  Section<V> v;
  v.num("g_test_m_per_s2", &V::g_test_m_per_s2, 9.81, Check::Positive)
      .num("hold_s", &V::hold_s, 1, Check::Positive)
      .num("sample_interval_s", &V::sample_interval_s, 0.01, Check::Positive)
      .num("strict_displacement_mm", &V::strict_displacement_m, 20, Check::Positive, kMm)
      .num("strict_rotation_deg", &V::strict_rotation_rad, 15, Check::Positive, kDeg)
      .num("bench_displacement_mm", &V::bench_displacement_m, 100, Check::Positive, kMm)
      .num("bench_rotation_deg", &V::bench_rotation_rad, 180, Check::Positive, kDeg);
  using T = TactileConfig;
  Section<T> t;
  t.names("links", &T::links)
      .names("faces", &T::faces, {"+z"})
      .num("pitch_mm", &T::pitch_m, 5, Check::Positive, kMm)
      .num("depth_mm", &T::depth_m, 1, Check::Positive, kMm)
      .num("threshold_N", &T::threshold_N, 0, Check::NonNegative);
  Section<GraspConfig> s;
  s.sub("materials", &GraspConfig::materials, m)
      .optSub("validate", &GraspConfig::validate, v)
      .optSub("tactile", &GraspConfig::tactile, t)
      .choice("friction", &GraspConfig::friction, "table", {"table", "object"})
      .sub("auto_grasp", &GraspConfig::auto_grasp, a)
      .optSub("grip_force", &GraspConfig::grip_force, gripForceSection())
      .integer("cone_edges", &GraspConfig::cone_edges, kDefaultConeEdges, 3, 256)
      .flag("sample_volume", &GraspConfig::sample_volume, false)
      .num("quality_tolerance", &GraspConfig::quality_tolerance, 0, Check::NonNegative);
  return s;
}

Eigen::Vector3d eig(const SimTK::Vec3& v) { return {v[0], v[1], v[2]}; }

struct GraspRun : ExperimentRun {
  const GraspConfig* gc = nullptr;
  std::unique_ptr<HandModel> plant;
  std::unique_ptr<ContactModel> contacts;
  AutoGraspController* grasp = nullptr;
  GripForceRegulator* grip = nullptr;      // grasp.grip_force (owned by the plant's force subsystem)
  std::vector<int> point_finger;           // per contact point: index into grip_force.motors, -1: none
  std::vector<std::string> point_link, motors, link_names;
  std::vector<std::string> velocity_from;  // per motor: "config" or "default" (defaultClosingVelocity)
  std::vector<double> velocity;            // per motor: closing velocity (rad/s | m/s)
  std::vector<bool> motor_prismatic;       // per motor: a prismatic leader (m, N) or not (rad, N m)
  std::vector<double> point_mu;
  double max_radius_m = 0;               // rho: largest COG-to-surface distance
  Eigen::Vector3d p_OCog{0, 0, 0};       // centre of mass of the object in O
  SimTK::State s0;
  CsvTable quality, contact_rows;
  QualityCache quality_cache;
  long quality_evaluations = 0;
  std::vector<TactilePad> pads;            // grasp.tactile
  CsvTable tactile_rows;
  // grasp.validate: what the success test rebuilds (a new model with the object free)
  std::shared_ptr<const HandDescription> desc;
  ModelOptions model_options;
  std::vector<ContactPointSpec> points;
  ContactObjectSpec object;
  ContactOptions contact_options;
  SimulationOptions sim_options;

  const HandModel& model() const override { return *plant; }
  SimTK::State& state() override { return s0; }
  EventFunctions events() const override;
  std::vector<std::string> columns() const override;
  void sample(const SimTK::State& s, double* row) override;
  void finish(const SimTK::State* final_state, RunResults& out) override;
  /// grasp.validate: the six continuations from the final state; validation.csv, metrics.
  void validate(const SimTK::State& s, RunResults& out) const;
  /// grasp.tactile: each pad's summary into row[0..4 pads), its taxels into tactile_rows.
  void sampleTactile(const SimTK::State& s, const std::vector<ContactReport>& rep, double* row);
  /// The active contacts of `rep` (contacts->report(s)) in the object frame; `which`: their report indices.
  std::vector<GraspContact> activeContacts(const SimTK::State& s, const std::vector<ContactReport>& rep,
                                           std::vector<int>* which = nullptr) const;
};

// mu of each link with the object: the material table, or the object's own mu.
std::function<double(const std::string&)> frictionOf(const Config& cfg, const HandDescription& desc) {
  const GraspConfig& g = cfg.ownAs<GraspConfig>();
  if (g.friction == "object") return [](const std::string&) { return -1.0; };
  FrictionTable table;
  try {
    table = loadFrictionTable(g.materials.table.empty() ? defaultFrictionTablePath() : g.materials.table);
  } catch (const std::invalid_argument& e) {
    configFail(cfg, "grasp.materials.table", e.what());
  }
  for (const auto& [link, mat] : g.materials.links)
    if (desc.findLink(link) < 0) configFail(cfg, "grasp.materials.links." + link, "no link '" + link + "' in " + cfg.hand.urdf);
  const std::string object_material = cfg.objects.front().material;
  if (!table.materials.count(object_material))
    configFail(cfg, "objects.0.material", "unknown material '" + object_material + "' (not in " + table.source + ")");
  return [table, g, object_material, &cfg](const std::string& link) {
    auto it = g.materials.links.find(link);
    const std::string mat = it == g.materials.links.end() ? g.materials.links_default : it->second;
    const std::string key = it == g.materials.links.end() ? "grasp.materials.links_default" : "grasp.materials.links." + link;
    if (!table.materials.count(mat)) configFail(cfg, key, "unknown material '" + mat + "' (not in " + table.source + ")");
    try {
      return frictionCoefficient(table, mat, object_material);
    } catch (const std::invalid_argument& e) {
      configFail(cfg, key, e.what());
    }
  };
}

// Each motor's closing velocity: the config's (deg/s revolute, mm/s prismatic) or GraspIt!'s default.
AutoGraspOptions autoGraspOptions(const Config& cfg, GraspRun& run, const SimTK::Vector& q0) {
  const AutoGraspConfig& a = cfg.ownAs<GraspConfig>().auto_grasp;
  AutoGraspOptions ao;
  ao.motors.resize(run.motors.size());
  run.velocity_from.assign(run.motors.size(), "default");
  for (size_t k = 0; k < ao.motors.size(); ++k) {
    AutoGraspMotor& m = ao.motors[k];
    const bool prismatic = run.motor_prismatic[k];
    m.kp = prismatic ? a.kp_N_per_m : a.kp_Nm_per_rad;
    m.kd = prismatic ? a.kd_Ns_per_m : a.kd_Nms_per_rad;
    m.torque_limit = prismatic ? a.force_limit_N : a.torque_limit_Nm;
    m.grip_torque = prismatic ? a.grip_force_N : a.grip_torque_Nm;
    const std::pair<double, double> range = motorRange(*run.plant, static_cast<int>(k));
    m.velocity = defaultClosingVelocity(range.first, range.second, q0[static_cast<int>(k)], a.close_time_s);
  }
  for (const auto& [key, map, prismatic] : {std::tuple{"grasp.auto_grasp.velocity_deg_per_s", &a.velocity_rad_per_s, false},
                                            std::tuple{"grasp.auto_grasp.velocity_mm_per_s", &a.velocity_m_per_s, true}})
    for (const auto& [name, v] : *map) {
      const int k = actuatedIndex(cfg, *run.plant, key, name);
      checkJointUnits(cfg, *run.plant, key, name, prismatic);
      ao.motors[k].velocity = v;
      run.velocity_from[k] = "config";
    }
  for (const std::string& f : a.breakaway) ao.breakaway.push_back({f, a.breakaway_torque_Nm});
  ao.reverse_at_s = a.reverse_at_s ? *a.reverse_at_s : INFINITY;
  const GraspRun* rp = &run;
  ao.contact_status = [rp](const SimTK::State& s, std::vector<bool>& in_contact) {
    const std::vector<ContactReport> rep = rp->contacts->report(s);
    for (size_t i = 0; i < rep.size(); ++i)
      if (rep[i].active)
        for (size_t l = 0; l < rp->link_names.size(); ++l)
          if (rp->link_names[l] == rp->point_link[i]) in_contact[l] = true;
  };
  for (const AutoGraspMotor& m : ao.motors) run.velocity.push_back(m.velocity);
  return ao;
}

// grasp.grip_force (experiments/kinds/grip.h)
void addGripForce(const Config& cfg, GraspRun& run) {
  run.grip = &addGripForce(cfg, "grasp.grip_force", *run.plant, *run.gc->grip_force, run.contacts.get(), run.point_link,
                           run.velocity, run.point_finger);
}

// The internal-force split of the active contacts (experiments/kinds/grip.h).
InternalForceSplit contactForceSplit(const GraspRun& run, const SimTK::State& s, const std::vector<ContactReport>& rep,
                                     Eigen::MatrixXd* G_out = nullptr) {
  return contactForceSplit(*run.plant, s, run.contacts->objects().front(), SimTK::Vec3(run.p_OCog[0], run.p_OCog[1], run.p_OCog[2]),
                           rep, G_out);
}

// The object must start clear of the hand: no contact point inside it, its centre in no link box or mesh hull.
void checkClearAtStart(const Config& cfg, const HandDescription& desc, const GraspRun& run, const ContactObjectSpec& obj) {
  try {
    run.contacts->checkInitialState(run.s0);
  } catch (const std::invalid_argument& e) {
    configFail(cfg, "objects.0.position_mm", std::string("the object overlaps the hand at start: ") + e.what());
  }
  for (const auto& l : desc.links)
    for (const CollisionShape& c : l.collisions) {
      if (c.kind != CollisionShape::Kind::Box && c.kind != CollisionShape::Kind::Mesh) continue;
      const LinkInfo& li = run.plant->link(l.name);
      const SimTK::Transform X_WG = run.plant->matter().getMobilizedBody(li.mobod).getBodyTransform(run.s0) * li.X_BL * c.X_LG;
      const SimTK::Vec3 p_G = ~X_WG * (obj.X_WO * objectCenterOfMass(obj));
      bool inside = false;
      if (c.kind == CollisionShape::Kind::Box) {
        inside = std::abs(p_G[0]) < c.box_size_m[0] / 2 && std::abs(p_G[1]) < c.box_size_m[1] / 2 &&
                 std::abs(p_G[2]) < c.box_size_m[2] / 2;
      } else {
        // inside the hull iff max_i (n_i·p - d_i) < 0; a mesh that cannot be read carries no contact points: skipped
        try {
          inside = meshPlaneDistance(linkCollisionHull(c, l.name), p_G) < 0;
        } catch (const std::invalid_argument&) {
          inside = false;
        }
      }
      if (inside)
        configFail(cfg, "objects.0.position_mm", "the object overlaps the hand at start: its centre is inside link '" + l.name + "'");
    }
}

// grasp.tactile: one pad per named face of every box collision shape of the links: the
// face's rectangle (corner, edge axes u, v in the link frame: the face's two other axes in
// x, y, z order), named <link>/<shape>/<face>.
void addPads(const Config& cfg, const HandDescription& desc, GraspRun& run) {
  const TactileConfig& t = *run.gc->tactile;
  for (const std::string& f : t.faces)
    if (f.size() != 2 || (f[0] != '+' && f[0] != '-') || f[1] < 'x' || f[1] > 'z')
      configFail(cfg, "grasp.tactile.faces", "'" + f + "' is not a face: +x, -x, +y, -y, +z or -z");
  for (const std::string& l : t.links)
    if (desc.findLink(l) < 0) configFail(cfg, "grasp.tactile.links", "no link '" + l + "' in " + cfg.hand.urdf);
  for (const LinkSpec& l : desc.links) {
    if (!t.links.empty() && std::find(t.links.begin(), t.links.end(), l.name) == t.links.end()) continue;
    for (size_t k = 0; k < l.collisions.size(); ++k) {
      const CollisionShape& c = l.collisions[k];
      if (c.kind != CollisionShape::Kind::Box) continue;
      for (const std::string& f : t.faces) {
        const int ax = f[1] - 'x', a = (ax + 1) % 3, b = (ax + 2) % 3, u = std::min(a, b), v = std::max(a, b);
        const SimTK::Vec3 h = c.box_size_m / 2;
        // corner in G: ±h_ax on the face's axis, −h on the two others
        SimTK::Vec3 corner_G = -h, e_u(0), e_v(0);
        corner_G[ax] = f[0] == '+' ? h[ax] : -h[ax];
        e_u[u] = 1;
        e_v[v] = 1;
        TactilePad p;
        p.name = l.name + "/" + std::to_string(k) + "/" + f;
        p.link = l.name;
        p.o_L = c.X_LG * corner_G;
        p.u_L = SimTK::UnitVec3(c.X_LG.R() * e_u);
        p.v_L = SimTK::UnitVec3(c.X_LG.R() * e_v);
        p.size_u_m = c.box_size_m[u];
        p.size_v_m = c.box_size_m[v];
        p.pitch_m = t.pitch_m;
        p.depth_m = t.depth_m;
        try {
          validatePad(p);
        } catch (const std::invalid_argument& e) {
          configFail(cfg, "grasp.tactile", e.what());
        }
        run.pads.push_back(p);
      }
    }
  }
  if (run.pads.empty()) configFail(cfg, "grasp.tactile", "no box face of the listed links carries a pad");
  run.tactile_rows.header = {"time_s", "pad", "i_u", "i_v", "fn_N", "shear_u_N", "shear_v_N"};
}

std::unique_ptr<GraspRun> buildRun(const Config& cfg) {
  auto run = std::make_unique<GraspRun>();
  run->gc = &cfg.ownAs<GraspConfig>();
  if (cfg.objects.size() != 1) configFail(cfg, "objects", "kind grasp: exactly one object expected");
  if (cfg.objects[0].shape == "half_space") configFail(cfg, "objects.0.shape", "kind grasp: a solid (box, sphere, cylinder, mesh, union)");
  if (cfg.integrator.name != "cvode")
    configFail(cfg, "integrator.name", "kind grasp needs root finding (contact onset, breakaway): use cvode");
  const auto desc = handDescription(cfg);
  run->plant = std::make_unique<HandModel>(*desc, modelOptions(cfg.hand));
  HandModel& model = *run->plant;
  run->motors = actuatedNames(model);
  for (int j : model.actuatedJoints()) run->motor_prismatic.push_back(model.joints()[j].type == JointType::Prismatic);
  for (const auto& l : model.links()) run->link_names.push_back(l.name);
  std::vector<ContactPointSpec> points = sampledContactPoints(cfg, *desc, frictionOf(cfg, *desc), &run->point_link);
  for (const auto& p : points) run->point_mu.push_back(p.mu_static >= 0 ? p.mu_static : cfg.objects[0].mu);
  const ContactObjectSpec obj = toContactObjectSpec(cfg.objects[0]);
  if (run->gc->validate && !(obj.mass_kg > 0 && cfg.objects[0].mass_kg > 0))
    configFail(cfg, "objects.0.mass_kg", "grasp.validate releases the object: give its mass (> 0)");
  run->max_radius_m = objectMaxRadius(obj);
  run->p_OCog = eig(objectCenterOfMass(obj));
  SimTK::Vector q0, u0;
  initialActuatedState(cfg, model, q0, u0);
  try {
    run->contacts = std::make_unique<ContactModel>(model, std::vector<ContactObjectSpec>{obj}, points,
                                                   contactOptions(cfg.contact_model));
    run->grasp = &addAutoGrasp(model, autoGraspOptions(cfg, *run, q0));
  } catch (const std::invalid_argument& e) {
    configFail(cfg, run->grasp ? "grasp.auto_grasp" : "objects.0", e.what());
  }
  if (run->gc->grip_force) addGripForce(cfg, *run);
  if (run->gc->validate) {
    run->desc = desc;
    run->model_options = modelOptions(cfg.hand);
    run->points = points;
    run->object = obj;
    run->contact_options = contactOptions(cfg.contact_model);
    run->sim_options.accuracy = cfg.integrator.accuracy;
    run->sim_options.abs_tolerance_scale = cfg.integrator.abs_tolerance_scale;
    run->sim_options.min_step_s = cfg.integrator.min_step_s;
    run->sim_options.max_steps = cfg.integrator.max_steps;
  }
  model.finalize();
  run->s0 = model.makeState();
  setActuatedQ(model, run->s0, q0);
  setActuatedU(model, run->s0, u0);
  model.system().realize(run->s0, SimTK::Stage::Velocity);
  checkClearAtStart(cfg, *desc, *run, obj);
  if (run->gc->tactile) addPads(cfg, *desc, *run);
  run->quality.header = {"time_s", "num_contacts", "force_closure", "epsilon", "volume", "worst_fx", "worst_fy",
                         "worst_fz", "worst_tx", "worst_ty", "worst_tz", "breakaways", "quality_recomputed"};
  run->contact_rows.header = {"time_s", "link", "point", "px_O_m", "py_O_m", "pz_O_m", "nx_O", "ny_O", "nz_O", "fn_N", "mu"};
  return run;
}

EventFunctions GraspRun::events() const {
  // the contact pairs' signed distances, then the auto-grasp's
  return concatenateEvents({contacts->eventFunctions(), controllerEvents(grasp)});
}

std::vector<std::string> GraspRun::columns() const {
  std::vector<std::string> h;
  // motor coordinates in rad and N m (revolute) or m and N (prismatic)
  for (size_t a = 0; a < motors.size(); ++a) h.push_back(motors[a] + (motor_prismatic[a] ? "_qref_m" : "_qref_rad"));
  for (size_t a = 0; a < motors.size(); ++a) h.push_back(motors[a] + (motor_prismatic[a] ? "_force_N" : "_tau_Nm"));
  for (const auto& n : motors) h.push_back(n + "_stopped");
  for (const auto& f : gc->auto_grasp.breakaway) h.push_back(f + "_engaged");
  if (grip) {
    for (const auto& m : gc->grip_force->motors) h.push_back(m + "_grip_fn_N");
    for (const auto& m : gc->grip_force->motors) h.push_back(m + "_grip_tau_Nm");
    h.push_back("internal_force_N");   // |f_int|: the contact forces in the null space of G
    h.push_back("balancing_force_N");  // |f_b| = |G⁺ G f|: the part that makes the net wrench
  }
  // per tactile pad: total normal force, centre of pressure in the pad's (u, v), contact area
  for (const TactilePad& p : pads)
    for (const char* k : {"_fn_N", "_cop_u_mm", "_cop_v_mm", "_area_mm2"}) h.push_back(p.name + k);
  return h;
}

// Active contacts in the object frame (activeGraspContacts).
std::vector<GraspContact> GraspRun::activeContacts(const SimTK::State& s, const std::vector<ContactReport>& rep,
                                                   std::vector<int>* which) const {
  return activeGraspContacts(*plant, s, contacts->objects().front(), rep, point_mu, which);
}

void GraspRun::sample(const SimTK::State& s, double* row) {
  const AutoGraspStatus st = grasp->status(s);
  size_t c = 0;
  for (const auto& m : st.motors) row[c++] = m.q_ref;
  for (const auto& m : st.motors) row[c++] = m.tau;
  for (const auto& m : st.motors) row[c++] = m.mode == MotorMode::Stopped ? 1 : 0;
  int breakaways = 0;
  for (const auto& b : st.clutches) {
    row[c++] = b.engaged ? 1 : 0;
    breakaways += b.breakaways;
  }
  std::vector<int> which;
  const std::vector<ContactReport> rep = contacts->report(s);
  const std::vector<GraspContact> gcs = activeContacts(s, rep, &which);
  if (grip) {
    for (double F : grip->normalForces(s)) row[c++] = F;
    for (double tau : grip->torques(s)) row[c++] = tau;
    const InternalForceSplit split = contactForceSplit(*this, s, rep);
    row[c++] = split.f_internal_N.norm();
    row[c++] = split.f_balancing_N.norm();
  }
  if (!pads.empty()) sampleTactile(s, rep, row + c);
  // the quality of this sample's contacts, or the last one while they stay within tolerance
  const Wrench6Set W = graspEdgeWrenches(gcs, p_OCog, max_radius_m, static_cast<int>(gc->cone_edges));
  const bool recompute = !quality_cache.reusable(which, W, gc->quality_tolerance);
  if (recompute) {
    quality_cache = {which, W, computeGwsQuality(W, GwsMeasures{gc->sample_volume}), true};
    ++quality_evaluations;
  }
  const GwsResult& q = quality_cache.quality;
  const Wrench6& w = q.worst_direction;
  quality.row({s.getTime(), static_cast<double>(gcs.size()), q.force_closure ? 1.0 : 0.0, q.epsilon, q.volume, w[0], w[1],
               w[2], w[3], w[4], w[5], static_cast<double>(breakaways), recompute ? 1.0 : 0.0});
  for (size_t k = 0; k < gcs.size(); ++k) {
    const int i = which[k];
    contact_rows.rowText({formatDouble(s.getTime()), point_link[i], rep[i].point, formatDouble(gcs[k].p_O[0]),
                          formatDouble(gcs[k].p_O[1]), formatDouble(gcs[k].p_O[2]), formatDouble(gcs[k].n_O[0]),
                          formatDouble(gcs[k].n_O[1]), formatDouble(gcs[k].n_O[2]), formatDouble(rep[i].normal_force_N),
                          formatDouble(gcs[k].mu)});
  }
}

// A GWS slice; `fixed`: the torque (force slice) or force (torque slice) it is taken at.
ordered_json polytopeJson(const Polytope3& p, const std::string& what, const Eigen::Vector3d& fixed = Eigen::Vector3d::Zero()) {
  ordered_json j;
  j["slice"] = what;
  j["fixed"] = {fixed[0], fixed[1], fixed[2]};
  j["empty_reason"] = p.empty_reason;
  ordered_json v = ordered_json::array(), t = ordered_json::array();
  for (const auto& x : p.vertices) v.push_back({x[0], x[1], x[2]});
  for (const auto& x : p.triangles) t.push_back({x[0], x[1], x[2]});
  j["vertices"] = v;
  j["triangles"] = t;
  return j;
}

// auto-grasp times: < 0 means "never happened"
ordered_json timeOrNull(double t_s) { return t_s >= 0 && std::isfinite(t_s) ? ordered_json(t_s) : ordered_json(nullptr); }

// Why the final grasp is, or is not, force closure, in one line for the user.
std::string graspVerdict(const GwsResult& q, const ordered_json& contacts, const std::set<std::string>& links) {
  std::string on;
  for (const auto& l : links) on += (on.empty() ? "" : ", ") + l;
  const std::string n = std::to_string(contacts.size()) + " contacts";
  if (q.force_closure)
    return "force closure: " + n + " on " + on + ", epsilon = " + formatDouble(q.epsilon) + ", volume = " + formatDouble(q.volume);
  if (contacts.empty())
    return "not force closure: the hand closed without touching the object (check objects.0.position_mm, the "
           "closing velocities and grasp.auto_grasp.close_time_s against duration_s)";
  if (q.affine_rank < 6)
    return "not force closure: the " + n + " on " + on + " span only " + std::to_string(q.affine_rank) +
           " of the 6 wrench dimensions (" + q.degenerate_reason + "); the object can move freely in the rest";
  const Wrench6& w = q.worst_direction;
  std::string wt;
  for (int i = 0; i < 6; ++i) wt += (i ? ", " : "") + formatDouble(std::round(w[i] * 1e3) / 1e3);
  return "not force closure: the " + n + " on " + on + " cannot resist the wrench direction (" + wt +
         ") (force, torque / rho in the object frame; the origin lies " + formatDouble(-q.min_facet_margin) +
         " outside the grasp wrench space): a contact opposing it is missing";
}

// quality.json: the final grasp, its contacts, clutches and motors.
ordered_json qualityJson(const GraspRun& run, const SimTK::State& s, const GwsResult& q) {
  std::vector<int> which;
  const std::vector<ContactReport> rep = run.contacts->report(s);
  const std::vector<GraspContact> gcs = run.activeContacts(s, rep, &which);
  const AutoGraspStatus st = run.grasp->status(s);
  ordered_json qj;
  qj["time_s"] = s.getTime();
  qj["force_closure"] = q.force_closure;
  qj["epsilon"] = q.epsilon;
  qj["min_facet_margin"] = q.min_facet_margin;
  qj["volume"] = q.volume;
  const Wrench6& w = q.worst_direction;
  // the nearest facet's unit normal w: the wrench direction the grasp applies worst
  // (at most epsilon along it); the disturbance it resists worst is -w
  qj["worst_case_wrench"] = {w[0], w[1], w[2], w[3], w[4], w[5]};
  qj["worst_disturbance"] = {-w[0], -w[1], -w[2], -w[3], -w[4], -w[5]};
  qj["degenerate_reason"] = q.degenerate_reason;
  qj["cone_edges"] = run.gc->cone_edges;
  qj["max_radius_m"] = run.max_radius_m;
  qj["cog_O_m"] = {run.p_OCog[0], run.p_OCog[1], run.p_OCog[2]};
  ordered_json cj = ordered_json::array();
  for (size_t k = 0; k < gcs.size(); ++k) {
    const auto& g = gcs[k];
    cj.push_back({{"link", run.point_link[which[k]]}, {"point", rep[which[k]].point}, {"p_O_m", {g.p_O[0], g.p_O[1], g.p_O[2]}},
                  {"n_O", {g.n_O[0], g.n_O[1], g.n_O[2]}}, {"fn_N", rep[which[k]].normal_force_N}, {"mu", g.mu}});
  }
  qj["contacts"] = cj;
  ordered_json bj = ordered_json::array();
  for (const auto& b : st.clutches)
    bj.push_back({{"follower", b.follower}, {"engaged", b.engaged}, {"breakaways", b.breakaways},
                  {"first_breakaway_s", timeOrNull(b.first_breakaway_s)}, {"reengagements", b.reengagements}});
  qj["breakaway"] = bj;
  ordered_json mj = ordered_json::array();
  for (size_t a = 0; a < st.motors.size(); ++a) {
    const MotorStatus& m = st.motors[a];
    mj.push_back({{"joint", run.motors[a]}, {"stopped", m.mode == MotorMode::Stopped}, {"stop_time_s", timeOrNull(m.stop_time_s)},
                  {"stopped_by_link", m.stopped_by_link >= 0 ? run.link_names[m.stopped_by_link] : ""},
                  {"closing_velocity", run.velocity[a]}, {"closing_velocity_from", run.velocity_from[a]}});
  }
  qj["motors"] = mj;
  return qj;
}

void GraspRun::sampleTactile(const SimTK::State& s, const std::vector<ContactReport>& rep, double* row) {
  const double threshold_N = gc->tactile->threshold_N;
  for (const TactilePad& p : pads) {
    const LinkInfo& li = plant->link(p.link);
    const SimTK::Transform X_WL = plant->matter().getMobilizedBody(li.mobod).getBodyTransform(s) * li.X_BL;
    const TactileReading r = readPad(p, X_WL, rep, point_link, threshold_N);
    *row++ = r.total_fn_N;
    *row++ = r.cop_uv_m[0] / kMm;
    *row++ = r.cop_uv_m[1] / kMm;
    *row++ = r.contact_area_m2 / (kMm * kMm);
    for (int i = 0; i < r.n_u; ++i)
      for (int j = 0; j < r.n_v; ++j) {
        const size_t t = static_cast<size_t>(i * r.n_v + j);
        if (r.fn_N[t] == 0 && r.shear_N[t] == SimTK::Vec2(0)) continue;
        tactile_rows.rowText({formatDouble(s.getTime()), p.name, std::to_string(i), std::to_string(j), formatDouble(r.fn_N[t]),
                              formatDouble(r.shear_N[t][0]), formatDouble(r.shear_N[t][1])});
      }
  }
}

// grasp.validate: from the closed grasp, the object released and pushed along ±x, ±y, ±z
// (contact/grasp_validation.h); each motor holds its final torque with its servo gains.
void GraspRun::validate(const SimTK::State& s, RunResults& out) const {
  const ValidateConfig& v = *gc->validate;
  const AutoGraspConfig& a = gc->auto_grasp;
  const AutoGraspStatus st = grasp->status(s);
  HoldTestOptions o;
  o.g_test_m_per_s2 = v.g_test_m_per_s2;
  o.hold_s = v.hold_s;
  o.sample_dt_s = v.sample_interval_s;
  o.strict_displacement_m = v.strict_displacement_m;
  o.strict_rotation_rad = v.strict_rotation_rad;
  o.bench_displacement_m = v.bench_displacement_m;
  o.bench_rotation_rad = v.bench_rotation_rad;
  o.sim = sim_options;
  // a stop signal ends the test at the next sample (meta.json: interrupted), not after six holds
  o.poll = [] { throwIfStopRequested("in grasp.validate"); };
  SimTK::Vector tau(static_cast<int>(motors.size()));
  for (size_t k = 0; k < motors.size(); ++k) {
    tau[static_cast<int>(k)] = st.motors[k].tau;
    o.kp.push_back(motor_prismatic[k] ? a.kp_N_per_m : a.kp_Nm_per_rad);
    o.kd.push_back(motor_prismatic[k] ? a.kd_Ns_per_m : a.kd_Nms_per_rad);
  }
  const HoldTestResult r = validateGraspHold(*desc, model_options, object, points, contact_options, getActuatedQ(*plant, s), tau, o);
  CsvTable t;
  t.header = {"direction", "max_displacement_mm", "max_rotation_deg", "final_displacement_mm", "contacts_at_end",
              "pass_strict", "pass_bench"};
  int bench = 0;
  for (const HoldDirection& d : r.directions) {
    t.rowText({d.name, formatDouble(d.max_displacement_m / kMm), formatDouble(d.max_rotation_rad / kDeg),
                      formatDouble(d.final_displacement_m / kMm), std::to_string(d.contacts_at_end),
                      d.pass_strict ? "1" : "0", d.pass_bench ? "1" : "0"});
    bench += d.pass_bench;
    if (d.status != "ok") out.warnings.push_back("grasp.validate " + d.name + ": " + d.status);
  }
  out.files.emplace_back("validation.csv", t.text());
  out.metrics["success"] = r.success ? 1 : 0;
  out.metrics["directions_passed"] = r.directions_passed;
  out.metrics["directions_passed_bench"] = bench;
  out.metrics["max_displacement_mm"] = r.max_displacement_m / kMm;
  out.metrics["max_rotation_deg"] = r.max_rotation_rad / kDeg;
  out.metrics["initial_penetration_mm"] = r.initial_penetration_m / kMm;
}

void GraspRun::finish(const SimTK::State* final_state, RunResults& out) {
  out.files.emplace_back("grasp.csv", quality.text());
  out.files.emplace_back("contacts.csv", contact_rows.text());
  if (!pads.empty()) out.files.emplace_back("tactile.csv", tactile_rows.text());
  out.meta["quality_evaluations"] = quality_evaluations;  // samples whose GWS was computed (not reused)
  if (!final_state) return;  // diverged: no final grasp to evaluate
  const SimTK::State& s = *final_state;
  const GraspWrenchSpace gws = computeL1Gws(activeContacts(s, contacts->report(s)), p_OCog, max_radius_m, static_cast<int>(gc->cone_edges));
  const GwsResult& q = gws.quality;
  const ordered_json qj = qualityJson(*this, s, q);
  std::set<std::string> links;
  for (const auto& c : qj["contacts"]) links.insert(c["link"].get<std::string>());
  int breakaways = 0;
  double first = INFINITY;
  for (const auto& b : grasp->status(s).clutches) {
    breakaways += b.breakaways;
    if (b.breakaways > 0) first = std::min(first, b.first_breakaway_s);
  }
  out.metrics = {{"force_closure", q.force_closure ? 1 : 0}, {"epsilon", q.epsilon}, {"volume", q.volume},
                 {"min_facet_margin", numberOrNull(q.min_facet_margin)}, {"num_contacts", qj["contacts"].size()},
                 {"links_in_contact", links.size()}, {"breakaways", breakaways}, {"first_breakaway_s", numberOrNull(first)}};
  out.meta["contact_points"] = contacts->numPoints();
  if (gc->validate) validate(s, out);
  if (contacts->numHandHandPairs() > 0) {
    // hand-hand contact at the end: pairs in contact, the deepest, the total normal force
    double deepest_m = 0, fn_N = 0;
    const std::vector<ContactReport> hh = contacts->handHandReport(s);
    for (const ContactReport& r : hh) deepest_m = std::max(deepest_m, r.penetration_m), fn_N += r.normal_force_N;
    out.metrics["hand_hand_contacts"] = hh.size();
    out.metrics["hand_hand_max_penetration_mm"] = deepest_m / kMm;
    out.metrics["hand_hand_fn_N"] = fn_N;
    out.meta["hand_hand_pairs"] = contacts->numHandHandPairs();
  }
  if (grip) {
    // grip force: each finger's final normal force and the internal-force split of the contact forces
    const std::vector<double> F = grip->normalForces(s), tau = grip->torques(s);
    Eigen::MatrixXd G;
    const InternalForceSplit split = contactForceSplit(*this, s, contacts->report(s), &G);
    double worst = 0;
    ordered_json fj = ordered_json::array();
    for (size_t f = 0; f < F.size(); ++f) {
      worst = std::max(worst, std::abs(F[f] - grip->setpoint(static_cast<int>(f))));
      fj.push_back({{"motor", gc->grip_force->motors[f]}, {"fn_N", F[f]}, {"tau_Nm", tau[f]}});
    }
    out.metrics["grip_fn_max_error_N"] = worst;
    out.metrics["internal_force_N"] = split.f_internal_N.norm();
    out.metrics["balancing_force_N"] = split.f_balancing_N.norm();
    out.metrics["contact_net_force_N"] = split.wrench.head<3>().norm();
    ordered_json gj;
    gj["setpoint_N"] = gc->grip_force->setpoint_N;
    gj["fingers"] = fj;
    gj["contact_wrench_W"] = {split.wrench[0], split.wrench[1], split.wrench[2], split.wrench[3], split.wrench[4], split.wrench[5]};
    gj["internal_force_N"] = split.f_internal_N.norm();
    gj["balancing_force_N"] = split.f_balancing_N.norm();
    gj["internal_wrench_residual"] = (G * split.f_internal_N).norm();
    out.files.emplace_back("grip_force.json", gj.dump(2) + "\n");
  }
  out.verdict = graspVerdict(q, qj["contacts"], links);
  out.files.emplace_back("quality.json", qj.dump(2) + "\n");
  out.files.emplace_back("gws_force.json",
                         polytopeJson(forceSpaceSlice(gws), "force space at zero torque (f per unit normal force)").dump() + "\n");
  out.files.emplace_back("gws_torque.json", polytopeJson(torqueSpaceSlice(gws), "torque space at zero force (tau / rho)").dump() + "\n");
  // GraspIt!'s worst-case slices: through the boundary wrench epsilon * w, at its torque / its force
  const Wrench6 w_eps = q.epsilon * q.worst_direction;
  out.files.emplace_back("gws_force_worst.json",
                         polytopeJson(forceSpaceSlice(gws, w_eps.tail<3>()), "force space at the worst-case torque (epsilon * w_tau)",
                                      w_eps.tail<3>())
                             .dump() + "\n");
  out.files.emplace_back("gws_torque_worst.json",
                         polytopeJson(torqueSpaceSlice(gws, w_eps.head<3>()), "torque space at the worst-case force (epsilon * w_f)",
                                      w_eps.head<3>())
                             .dump() + "\n");
}

class GraspKind : public ExperimentKind {
 public:
  std::string name() const override { return "grasp"; }
  std::vector<std::string> sharedSections() const override {
    return {"hand", "initial", "objects", "contact_points", "contact_model", "integrator", "duration_s",
            "sample_interval_s", "output"};
  }
  std::shared_ptr<const KindConfig> parseOwn(const ConfigReader& r, const YAML::Node& section,
                                             YAML::Node& record) const override {
    if (!section) r.fail(YAML::Node(), "grasp", "required section for kind 'grasp' (grasp.auto_grasp)");
    auto c = std::make_shared<GraspConfig>();
    record = graspSection().parse(r, section, "grasp", *c);
    return c;
  }
  std::vector<std::string> extraFiles() const override {
    return {"grasp.csv", "contacts.csv", "quality.json", "gws_force.json", "gws_torque.json", "gws_force_worst.json",
            "gws_torque_worst.json", "grip_force.json"};
  }
  std::unique_ptr<ExperimentRun> build(const Config& cfg) const override { return buildRun(cfg); }
  std::vector<std::string> plotCommand(const std::string& dir) const override { return {"gws_figures.py", dir}; }
};

}  // namespace

const ExperimentKind& graspKind() {
  static const GraspKind kind;
  return kind;
}

}  // namespace handsim
