#include "experiments/grasp_driver.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "contact/contact_force.h"
#include "contact/contact_object.h"
#include "contact/friction_table.h"
#include "contact/integrators.h"
#include "contact/link_contact_points.h"
#include "experiments/atomic_file.h"
#include "experiments/yaml_reader.h"
#include "experiments/csv_writer.h"
#include "model/model_error.h"
#include "model/urdf_loader.h"

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace handsim {

namespace {

constexpr double kDeg = M_PI / 180;
constexpr double kMm = 1e-3;

using Reader = YamlReader;

SimTK::Vec3 vec(const Vec3d& v) { return {v[0], v[1], v[2]}; }
SimTK::Rotation rpy(const Vec3d& r) {
  return SimTK::Rotation(SimTK::SpaceRotationSequence, r[0], SimTK::XAxis, r[1], SimTK::YAxis, r[2], SimTK::ZAxis);
}
Eigen::Vector3d eig(const SimTK::Vec3& v) { return {v[0], v[1], v[2]}; }

[[noreturn]] void fail(const GraspConfig& cfg, const std::string& key, const std::string& what) {
  throw ConfigError(cfg.source + ": " + key + ": " + what);
}

// object: a solid (no half_space); `material` names a friction-table entry
// (resolved against the links' materials in build()), no `mu` key.
ObjectSchema graspObjectSchema() {
  ObjectSchema schema = solidObjectSchema();
  schema.defaults.material = "glass";
  schema.defaults.mass_kg = 0.2;
  schema.defaults.mu = ContactMaterial{}.mu_static;  // unused: every contact point carries its pair's mu
  schema.optional_keys = {"name", "fixed", "mass_kg", "material"};
  return schema;
}

}  // namespace

GraspConfig parseGraspConfig(const YAML::Node& root, const std::string& source) {
  GraspConfig c;
  c.source = source;
  Reader r(source);
  r.keys(root, "", {"hand", "materials", "object", "contact_points", "pregrasp", "auto_grasp", "grasp_quality",
                    "duration_s", "sample_interval_s", "integrator"});
  const YAML::Node h = root["hand"];
  if (!h) r.fail(root, "hand", "required");
  r.keys(h, "hand", {"urdf", "base_xyz_mm", "base_rpy_deg", "gravity_m_per_s2", "joint_limits"});
  if (!h["urdf"]) r.fail(h, "hand.urdf", "required: a file path");
  c.hand.urdf = r.file(h["urdf"], "hand.urdf");
  r.vec3(h, "hand", "base_xyz_mm", c.hand.base_xyz_m, kMm);
  r.vec3(h, "hand", "base_rpy_deg", c.hand.base_rpy_rad, kDeg);
  r.vec3(h, "hand", "gravity_m_per_s2", c.hand.gravity_m_per_s2, 1);
  r.boolean(h, "hand", "joint_limits", c.hand.joint_limits);
  if (const YAML::Node m = root["materials"]) {
    r.keys(m, "materials", {"table", "links_default", "links"});
    if (m["table"]) c.friction_table = r.file(m["table"], "materials.table");
    r.str(m, "materials", "links_default", c.link_material);
    if (m["links"]) {
      if (!m["links"].IsMap()) r.fail(m["links"], "materials.links", "expected a mapping link: material");
      for (const auto& kv : m["links"]) {
        const std::string link = kv.first.as<std::string>();
        if (!kv.second.IsScalar()) r.fail(kv.second, "materials.links." + link, "expected a material name");
        c.link_materials[link] = kv.second.Scalar();
      }
    }
  }
  const YAML::Node o = root["object"];
  if (!o) r.fail(root, "object", "required");
  c.object = parseObjectConfig(r, o, "object", graspObjectSchema());
  if (const YAML::Node p = root["contact_points"]) {
    r.keys(p, "contact_points", {"links", "spacing_mm", "sphere_radius_mm", "faces"});
    r.strings(p, "contact_points", "links", c.contact_links);
    r.pos(p, "contact_points", "spacing_mm", c.spacing_m, kMm);
    r.pos(p, "contact_points", "sphere_radius_mm", c.sphere_radius_m, kMm);
    r.strings(p, "contact_points", "faces", c.faces);
  }
  if (const YAML::Node p = root["pregrasp"]) {
    r.keys(p, "pregrasp", {"q_deg"});
    r.perJoint(p, "pregrasp", "q_deg", c.pregrasp_q_rad, kDeg);
  }
  const YAML::Node a = root["auto_grasp"];
  if (!a) r.fail(root, "auto_grasp", "required");
  r.keys(a, "auto_grasp", {"velocity_deg_per_s", "kp_Nm_per_rad", "kd_Nms_per_rad", "torque_limit_Nm", "grip_torque_Nm",
                           "breakaway", "breakaway_torque_Nm", "reverse_at_s", "friction_transition_velocity_mm_per_s"});
  if (!a["velocity_deg_per_s"]) r.fail(a, "auto_grasp.velocity_deg_per_s", "required: joint: closing velocity");
  r.perJoint(a, "auto_grasp", "velocity_deg_per_s", c.velocity_rad_per_s, kDeg);
  r.nonneg(a, "auto_grasp", "kp_Nm_per_rad", c.kp_Nm_per_rad);
  r.nonneg(a, "auto_grasp", "kd_Nms_per_rad", c.kd_Nms_per_rad);
  r.pos(a, "auto_grasp", "torque_limit_Nm", c.torque_limit_Nm);
  r.nonneg(a, "auto_grasp", "grip_torque_Nm", c.grip_torque_Nm);
  r.strings(a, "auto_grasp", "breakaway", c.breakaway_joints);
  r.nonneg(a, "auto_grasp", "breakaway_torque_Nm", c.breakaway_torque_Nm);
  r.pos(a, "auto_grasp", "reverse_at_s", c.reverse_at_s);
  r.pos(a, "auto_grasp", "friction_transition_velocity_mm_per_s", c.friction_transition_velocity_m_per_s, kMm);
  if (const YAML::Node q = root["grasp_quality"]) {
    r.keys(q, "grasp_quality", {"cone_edges"});
    if (q["cone_edges"]) {
      const double e = r.num(q["cone_edges"], "grasp_quality.cone_edges");
      if (e < 3 || e != std::floor(e)) r.fail(q["cone_edges"], "grasp_quality.cone_edges", "must be an integer >= 3");
      c.cone_edges = static_cast<int>(e);
    }
  }
  r.pos(root, "", "duration_s", c.duration_s);
  r.pos(root, "", "sample_interval_s", c.sample_interval_s);
  if (const YAML::Node i = root["integrator"]) {
    r.keys(i, "integrator", {"accuracy"});
    r.pos(i, "integrator", "accuracy", c.accuracy);
  }
  return c;
}

GraspConfig loadGraspConfig(const std::string& path) { return parseGraspConfig(readConfigYaml(path), path); }

namespace {

struct GraspSim {
  std::unique_ptr<HandModel> model;
  std::unique_ptr<ContactModel> contacts;
  AutoGraspController* grasp = nullptr;
  std::vector<std::string> point_link;  // per contact point
  std::vector<double> point_mu;
  std::vector<std::string> motor_names;
  double max_radius_m = 0;                // rho: largest COG-to-surface distance
  Eigen::Vector3d p_OCog{0, 0, 0};        // centre of mass of the object in O
  SimTK::State state;
};

std::unique_ptr<GraspSim> build(const GraspConfig& cfg) {
  auto sim = std::make_unique<GraspSim>();
  HandDescription desc;
  try {
    desc = loadUrdfFile(cfg.hand.urdf);
  } catch (const ModelError& e) {
    fail(cfg, "hand.urdf", e.what());
  }
  FrictionTable table;
  try {
    table = loadFrictionTable(cfg.friction_table.empty() ? defaultFrictionTablePath() : cfg.friction_table);
  } catch (const std::invalid_argument& e) {
    fail(cfg, "materials.table", e.what());
  }
  ModelOptions mo;
  mo.gravity_W = vec(cfg.hand.gravity_m_per_s2);
  mo.X_WRoot = SimTK::Transform(rpy(cfg.hand.base_rpy_rad), vec(cfg.hand.base_xyz_m));
  mo.joint_limit_stops = cfg.hand.joint_limits;
  sim->model = std::make_unique<HandModel>(desc, mo);
  HandModel& model = *sim->model;
  const auto& joints = model.joints();

  // Materials: every link's pair with the object must be in the table.
  for (const auto& [link, mat] : cfg.link_materials)
    if (desc.findLink(link) < 0) fail(cfg, "materials.links." + link, "no link '" + link + "' in " + cfg.hand.urdf);
  auto mu = [&](const std::string& link) {
    auto it = cfg.link_materials.find(link);
    const std::string mat = it == cfg.link_materials.end() ? cfg.link_material : it->second;
    const std::string key = it == cfg.link_materials.end() ? "materials.links_default" : "materials.links." + link;
    if (!table.materials.count(mat))
      fail(cfg, key, "unknown material '" + mat + "' (not in " + table.source + ")");
    if (!table.materials.count(cfg.object.material))
      fail(cfg, "object.material", "unknown material '" + cfg.object.material + "' (not in " + table.source + ")");
    try {
      return frictionCoefficient(table, mat, cfg.object.material);
    } catch (const std::invalid_argument& e) {
      fail(cfg, key, e.what());
    }
  };

  // Contact points on the links' collision primitives.
  std::vector<std::string> links = cfg.contact_links;
  if (links.empty())
    for (const auto& l : desc.links)
      if (!l.collisions.empty()) links.push_back(l.name);
  LinkContactSampling sampling;
  sampling.spacing_m = cfg.spacing_m;
  sampling.box_sphere_radius_m = cfg.sphere_radius_m;
  sampling.box_faces = cfg.faces;
  std::vector<ContactPointSpec> points;
  for (const std::string& l : links) {
    if (desc.findLink(l) < 0) fail(cfg, "contact_points.links", "no link '" + l + "' in " + cfg.hand.urdf);
    std::vector<ContactPointSpec> pl;
    try {
      pl = linkContactPoints(desc, l, sampling);
    } catch (const std::invalid_argument& e) {
      fail(cfg, "contact_points", e.what());
    }
    const double m = mu(l);
    for (ContactPointSpec& p : pl) {
      p.mu_static = p.mu_dynamic = m;
      sim->point_link.push_back(l);
      sim->point_mu.push_back(m);
      points.push_back(p);
    }
  }
  if (points.empty()) fail(cfg, "contact_points.links", "no collision geometry on the listed links");

  const ContactObjectSpec obj = toContactObjectSpec(cfg.object);
  sim->max_radius_m = objectMaxRadius(obj);
  sim->p_OCog = eig(objectCenterOfMass(obj));
  ContactOptions co;
  co.friction_transition_velocity_m_per_s = cfg.friction_transition_velocity_m_per_s;
  try {
    sim->contacts = std::make_unique<ContactModel>(model, std::vector<ContactObjectSpec>{obj}, points, co);
  } catch (const std::invalid_argument& e) {
    fail(cfg, "object", e.what());
  }

  // Auto-grasp: one servo per actuated DOF.
  AutoGraspOptions ao;
  const int na = model.numActuated();
  for (int a = 0; a < na; ++a) sim->motor_names.push_back(joints[model.actuatedJoints()[a]].name);
  auto actuated = [&](const std::string& key, const std::string& name) {
    for (int a = 0; a < na; ++a)
      if (sim->motor_names[a] == name) return a;
    for (const auto& j : joints)
      if (j.name == name && j.coupled) fail(cfg, key + "." + name, "is coupled to '" + joints[j.leader].name + "' (set the leader)");
    fail(cfg, key + "." + name, "no such actuated joint in " + cfg.hand.urdf);
  };
  ao.motors.resize(na);
  for (auto& m : ao.motors) {
    m.kp = cfg.kp_Nm_per_rad;
    m.kd = cfg.kd_Nms_per_rad;
    m.torque_limit = cfg.torque_limit_Nm;
    m.grip_torque = cfg.grip_torque_Nm;
  }
  for (const auto& [name, v] : cfg.velocity_rad_per_s) ao.motors[actuated("auto_grasp.velocity_deg_per_s", name)].velocity = v;
  for (const std::string& f : cfg.breakaway_joints) ao.breakaway.push_back({f, cfg.breakaway_torque_Nm});
  ao.reverse_at_s = cfg.reverse_at_s;
  const ContactModel* cm = sim->contacts.get();
  const GraspSim* sp = sim.get();
  ao.contact_status = [cm, sp, &model](const SimTK::State& s, std::vector<bool>& in_contact) {
    const std::vector<ContactReport> rep = cm->report(s);
    for (size_t i = 0; i < rep.size(); ++i)
      if (rep[i].active) {
        const auto& ls = model.links();
        for (size_t l = 0; l < ls.size(); ++l)
          if (ls[l].name == sp->point_link[i]) in_contact[l] = true;
      }
  };
  try {
    sim->grasp = &addAutoGrasp(model, ao);
  } catch (const std::invalid_argument& e) {
    fail(cfg, "auto_grasp", e.what());
  }

  model.finalize();
  sim->state = model.makeState();
  SimTK::Vector q0(na, 0.0);
  for (const auto& [name, q] : cfg.pregrasp_q_rad) {
    const int a = actuated("pregrasp.q_deg", name);
    const JointInfo& j = joints[model.actuatedJoints()[a]];
    if (j.has_limits && (q < j.lower - 1e-12 || q > j.upper + 1e-12))
      fail(cfg, "pregrasp.q_deg." + name, "outside the joint limits");
    q0[a] = q;
  }
  setActuatedQ(model, sim->state, q0);
  model.system().realize(sim->state, SimTK::Stage::Velocity);
  // the object must start clear of the hand: no contact point inside it, its centre in no link box
  try {
    sim->contacts->checkInitialState(sim->state);
  } catch (const std::invalid_argument& e) {
    fail(cfg, "object.position_mm", std::string("the object overlaps the hand at start: ") + e.what());
  }
  for (const auto& l : desc.links) {
    for (const CollisionShape& c : l.collisions) {
      if (c.kind != CollisionShape::Kind::Box) continue;
      const SimTK::Transform X_WG = model.matter().getMobilizedBody(model.link(l.name).mobod).getBodyTransform(sim->state) *
                                    model.link(l.name).X_BL * c.X_LG;
      const SimTK::Vec3 p_G = ~X_WG * (obj.X_WO * objectCenterOfMass(obj));
      if (std::abs(p_G[0]) < c.box_size_m[0] / 2 && std::abs(p_G[1]) < c.box_size_m[1] / 2 &&
          std::abs(p_G[2]) < c.box_size_m[2] / 2)
        fail(cfg, "object.position_mm", "the object overlaps the hand at start: its centre is inside link '" + l.name + "'");
    }
  }
  return sim;
}

// Active contacts in the object frame: p_O, inward normal n_O = -R_OW n_W.
std::vector<GraspContactReport> graspContacts(const GraspSim& sim, const SimTK::State& s) {
  std::vector<GraspContactReport> out;
  const std::vector<ContactReport> rep = sim.contacts->report(s);
  const SimTK::Transform X_WO = objectPoseInWorld(*sim.model, s, sim.contacts->objects().front());
  for (size_t i = 0; i < rep.size(); ++i) {
    if (!rep[i].active) continue;
    GraspContactReport g;
    g.point = rep[i].point;
    g.link = sim.point_link[i];
    g.p_O = eig(~X_WO * rep[i].p_WContact);
    g.n_O = -eig(~X_WO.R() * rep[i].n_W);
    g.n_O.normalize();
    g.normal_force_N = rep[i].normal_force_N;
    g.mu = sim.point_mu[i];
    out.push_back(g);
  }
  return out;
}

std::vector<GraspContact> toGrasp(const std::vector<GraspContactReport>& cs) {
  std::vector<GraspContact> out;
  for (const auto& c : cs) {
    GraspContact g;
    g.p_O = c.p_O;
    g.n_O = c.n_O;
    g.mu = c.mu;
    out.push_back(g);
  }
  return out;
}

ordered_json polytopeJson(const Polytope3& p, const std::string& what) {
  ordered_json j;
  j["slice"] = what;
  j["empty_reason"] = p.empty_reason;
  ordered_json v = ordered_json::array(), t = ordered_json::array();
  for (const auto& x : p.vertices) v.push_back({x[0], x[1], x[2]});
  for (const auto& x : p.triangles) t.push_back({x[0], x[1], x[2]});
  j["vertices"] = v;
  j["triangles"] = t;
  return j;
}

ordered_json wrenchJson(const Wrench6& w) { return {w[0], w[1], w[2], w[3], w[4], w[5]}; }

}  // namespace

GraspOutcome runGrasp(const GraspConfig& cfg, const std::string& out_dir) {
  const auto wall0 = std::chrono::steady_clock::now();
  std::unique_ptr<GraspSim> sim = build(cfg);
  HandModel& model = *sim->model;
  const auto& joints = model.joints();
  const Eigen::Vector3d p_OCog = sim->p_OCog;

  fs::create_directories(out_dir);
  for (const char* stale : {"meta.json", "trajectory.csv", "grasp.csv", "contacts.csv", "quality.json", "gws_force.json",
                            "gws_torque.json", "trajectory.partial.csv", "grasp.partial.csv"})
    fs::remove(fs::path(out_dir) / stale);
  std::vector<int> moving;
  for (size_t j = 0; j < joints.size(); ++j)
    if (joints[j].type != JointType::Fixed) moving.push_back(static_cast<int>(j));
  std::vector<std::string> th{"time_s"};
  for (int j : moving) th.push_back(joints[j].name + "_q_rad");
  for (int j : moving) th.push_back(joints[j].name + "_qdot_rad_per_s");
  for (const auto& n : sim->motor_names) th.push_back(n + "_qref_rad");
  for (const auto& n : sim->motor_names) th.push_back(n + "_tau_Nm");
  for (const auto& n : sim->motor_names) th.push_back(n + "_stopped");
  for (const auto& f : cfg.breakaway_joints) th.push_back(f + "_engaged");
  CsvWriter traj((fs::path(out_dir) / "trajectory.csv").string(), th);
  CsvWriter grasp((fs::path(out_dir) / "grasp.csv").string(),
                  {"time_s", "num_contacts", "force_closure", "epsilon", "volume", "worst_fx", "worst_fy", "worst_fz",
                   "worst_tx", "worst_ty", "worst_tz", "breakaways"});
  std::ostringstream contacts_csv;
  contacts_csv << "time_s,link,point,px_O_m,py_O_m,pz_O_m,nx_O,ny_O,nz_O,normal_force_N,mu\n";

  GraspOutcome out;
  out.motor_names = sim->motor_names;
  for (const auto& l : model.links()) out.link_names.push_back(l.name);
  std::vector<double> row(th.size());
  auto onSample = [&](const SimTK::State& s) {
    const AutoGraspStatus st = sim->grasp->status(s);
    size_t c = 0;
    row[c++] = s.getTime();
    for (int j : moving) row[c++] = s.getQ()[joints[j].q_index];
    for (int j : moving) row[c++] = s.getU()[joints[j].q_index];
    for (const auto& m : st.motors) row[c++] = m.q_ref;
    for (const auto& m : st.motors) row[c++] = m.tau;
    for (const auto& m : st.motors) row[c++] = m.mode == MotorMode::Stopped ? 1 : 0;
    int breakaways = 0;
    for (const auto& b : st.clutches) {
      row[c++] = b.engaged ? 1 : 0;
      breakaways += b.breakaways;
    }
    traj.row(row);
    const std::vector<GraspContactReport> gc = graspContacts(*sim, s);
    const GwsResult q = evaluateGrasp(toGrasp(gc), p_OCog, sim->max_radius_m, cfg.cone_edges);
    const Wrench6& w = q.worst_direction;
    grasp.row({s.getTime(), static_cast<double>(gc.size()), q.force_closure ? 1.0 : 0.0, q.epsilon, q.volume, w[0], w[1],
               w[2], w[3], w[4], w[5], static_cast<double>(breakaways)});
    for (const auto& k : gc)
      contacts_csv << formatDouble(s.getTime()) << "," << k.link << "," << k.point << "," << formatDouble(k.p_O[0]) << ","
                   << formatDouble(k.p_O[1]) << "," << formatDouble(k.p_O[2]) << "," << formatDouble(k.n_O[0]) << ","
                   << formatDouble(k.n_O[1]) << "," << formatDouble(k.n_O[2]) << "," << formatDouble(k.normal_force_N)
                   << "," << formatDouble(k.mu) << "\n";
    ++out.samples;
  };

  // Event functions: the contact pairs' signed distances, then the auto-grasp's.
  const EventFunctions ce = sim->contacts->eventFunctions();
  const AutoGraspController* ag = sim->grasp;
  const int nce = ce.count, nge = ag->eventCount();
  SimulationOptions so;
  so.integrator = "cvode";
  so.accuracy = cfg.accuracy;
  so.t_final_s = cfg.duration_s;
  so.sample_dt_s = cfg.sample_interval_s;
  so.events.count = nce + nge;
  so.events.eval = [ce, ag, nce](const SimTK::State& s, double* g) {
    ce.eval(s, g);
    ag->evalEvents(s, g + nce);
  };
  so.events.on_start = [ce, ag](SimTK::State& s) {
    ce.on_start(s);
    ag->onStart(s);
  };
  so.events.on_root = [ce, ag, nce](SimTK::State& s, const int* dirs) {
    ce.on_root(s, dirs);
    ag->onRoot(s, dirs + nce);
  };
  so.events.on_end = ce.on_end;
  const SimulationResult res = simulate(model, sim->state, so, onSample);

  out.ok = res.status == RunStatus::Ok;
  out.reason = res.reason;
  out.t_end_s = res.t_end_s;
  const std::string traj_path = out.ok ? traj.finish() : traj.abandon();
  const std::string grasp_path = out.ok ? grasp.finish() : grasp.abandon();
  writeFileAtomic((fs::path(out_dir) / (out.ok ? "contacts.csv" : "contacts.partial.csv")).string(), contacts_csv.str());

  // Final grasp: quality, contacts, GWS slices.
  model.system().realize(sim->state, SimTK::Stage::Velocity);
  out.final_contacts = graspContacts(*sim, sim->state);
  out.final_status = sim->grasp->status(sim->state);
  const GraspWrenchSpace gws = computeL1Gws(toGrasp(out.final_contacts), p_OCog, sim->max_radius_m, cfg.cone_edges);
  out.final_quality = gws.quality;
  ordered_json qj;
  qj["time_s"] = out.t_end_s;
  qj["force_closure"] = gws.quality.force_closure;
  qj["epsilon"] = gws.quality.epsilon;
  qj["min_facet_margin"] = gws.quality.min_facet_margin;
  qj["volume"] = gws.quality.volume;
  qj["worst_case_wrench"] = wrenchJson(gws.quality.worst_direction);
  qj["degenerate_reason"] = gws.quality.degenerate_reason;
  qj["cone_edges"] = cfg.cone_edges;
  qj["max_radius_m"] = sim->max_radius_m;
  qj["cog_O_m"] = {p_OCog[0], p_OCog[1], p_OCog[2]};
  ordered_json cj = ordered_json::array();
  for (const auto& k : out.final_contacts)
    cj.push_back({{"link", k.link}, {"point", k.point}, {"p_O_m", {k.p_O[0], k.p_O[1], k.p_O[2]}},
                  {"n_O", {k.n_O[0], k.n_O[1], k.n_O[2]}}, {"normal_force_N", k.normal_force_N}, {"mu", k.mu}});
  qj["contacts"] = cj;
  ordered_json bj = ordered_json::array();
  for (const auto& b : out.final_status.clutches)
    bj.push_back({{"follower", b.follower}, {"engaged", b.engaged}, {"breakaways", b.breakaways},
                  {"first_breakaway_s", b.first_breakaway_s}, {"reengagements", b.reengagements}});
  qj["breakaway"] = bj;
  ordered_json mj = ordered_json::array();
  for (size_t a = 0; a < out.final_status.motors.size(); ++a) {
    const MotorStatus& m = out.final_status.motors[a];
    mj.push_back({{"joint", out.motor_names[a]}, {"stopped", m.mode == MotorMode::Stopped}, {"stop_time_s", m.stop_time_s},
                  {"stopped_by_link", m.stopped_by_link >= 0 ? out.link_names[m.stopped_by_link] : ""}});
  }
  qj["motors"] = mj;
  writeFileAtomic((fs::path(out_dir) / "quality.json").string(), qj.dump(2) + "\n");
  writeFileAtomic((fs::path(out_dir) / "gws_force.json").string(),
                  polytopeJson(forceSpaceSlice(gws), "force space at zero torque (f per unit normal force)").dump() + "\n");
  writeFileAtomic((fs::path(out_dir) / "gws_torque.json").string(),
                  polytopeJson(torqueSpaceSlice(gws), "torque space at zero force (tau / rho)").dump() + "\n");

  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  ordered_json meta;
  meta["handsim_version"] = HANDSIM_VERSION;
  meta["git_revision"] = HANDSIM_GIT_REV;
  meta["status"] = out.ok ? "ok" : "failed";
  meta["t_end_s"] = out.t_end_s;
  meta["reason"] = out.reason;
  meta["trajectory"] = fs::path(traj_path).filename().string();
  meta["grasp"] = fs::path(grasp_path).filename().string();
  meta["samples"] = out.samples;
  meta["contact_points"] = sim->contacts->numPoints();
  meta["integrator"] = {{"name", "cvode"}, {"accuracy", cfg.accuracy}, {"steps", res.stats.steps},
                        {"root_events", res.stats.root_events}, {"rhs_evaluations", res.stats.rhs_evaluations}};
  meta["config"] = cfg.source;
  meta["wall_time_s"] = out.wall_time_s;
  writeFileAtomic((fs::path(out_dir) / "meta.json").string(), meta.dump(2) + "\n");
  return out;
}

}  // namespace handsim
