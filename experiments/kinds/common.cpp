#include "experiments/kinds/common.h"

#include <cmath>
#include <map>
#include <mutex>
#include <tuple>

#include "contact/link_contact_points.h"
#include "experiments/csv_writer.h"
#include "model/model_error.h"

namespace handsim {

void configFail(const Config& cfg, const std::string& key, const std::string& what) {
  throw ConfigError(locatedMessage(cfg, key, what));
}

std::shared_ptr<const HandDescription> handDescription(const Config& cfg) {
  static std::mutex mu;
  static std::map<std::string, std::shared_ptr<const HandDescription>> cache;
  std::lock_guard<std::mutex> lock(mu);
  const std::string key = cfg.hand.inertia + "|" + cfg.hand.urdf;
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  try {
    UrdfOptions uo;
    uo.inertia = inertiaPolicyFromName(cfg.hand.inertia);
    auto d = std::make_shared<const HandDescription>(loadUrdfFile(cfg.hand.urdf, uo));
    cache[key] = d;
    return d;
  } catch (const ModelError& e) {
    configFail(cfg, "hand.urdf", e.what());
  }
}

SimTK::Vec3 toVec3(const Vec3d& v) { return {v[0], v[1], v[2]}; }

ModelOptions modelOptions(const HandConfig& h) {
  ModelOptions mo;
  mo.gravity_W = toVec3(h.gravity_m_per_s2);
  // URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)
  const SimTK::Rotation R(SimTK::SpaceRotationSequence, h.base_rpy_rad[0], SimTK::XAxis, h.base_rpy_rad[1], SimTK::YAxis,
                          h.base_rpy_rad[2], SimTK::ZAxis);
  mo.X_WRoot = SimTK::Transform(R, toVec3(h.base_xyz_m));
  mo.enforce_mimic = h.coupled;
  mo.joint_limit_stops = h.joint_limits;
  mo.limit_stiffness = h.limit_stiffness_Nm_per_rad;
  return mo;
}

ContactOptions contactOptions(const ContactModelConfig& m) {
  ContactOptions co;
  co.law.kind = normalForceLawFromName(m.law == "hunt_crossley" ? "hunt_crossley" : "linear");
  co.law.clamp_nonnegative = m.law != "linear";
  co.law.hc_exponent = m.hc_exponent;
  co.law.hc_dissipation_s_per_m = m.hc_c_s_per_m;
  co.friction = m.friction;
  co.friction_transition_velocity_m_per_s = m.transition_velocity_m_per_s;
  co.broad_phase = m.broad_phase;
  if (m.hand_hand && m.hand_hand->enabled) {
    const HandHandConfig& h = *m.hand_hand;
    co.hand_hand.enabled = true;
    co.hand_hand.material = {"hand", h.stiffness_N_per_m, h.damping_N_s_per_m, h.mu, h.mu};
    co.hand_hand.min_joints_apart = h.min_joints_apart;
    for (const LinkPairConfig& p : h.exclude) co.hand_hand.excluded.emplace_back(p.link1, p.link2);
  }
  return co;
}

std::vector<std::string> actuatedNames(const HandModel& model) {
  std::vector<std::string> out;
  for (int a : model.actuatedJoints()) out.push_back(model.joints()[a].name);
  return out;
}

int actuatedIndex(const Config& cfg, const HandModel& model, const std::string& key, const std::string& name) {
  const std::vector<std::string> act = actuatedNames(model);
  for (size_t a = 0; a < act.size(); ++a)
    if (act[a] == name) return static_cast<int>(a);
  for (const auto& j : model.joints())
    if (j.name == name && j.coupled)
      configFail(cfg, key + "." + name,
                 "is coupled to '" + model.joints()[j.leader].name + "' (set the leader, or hand.coupled: false)");
  configFail(cfg, key + "." + name, "no such actuated joint in " + cfg.hand.urdf);
}

std::string degText(double rad) { return formatDouble(std::round(rad * 180 / M_PI * 1e6) / 1e6) + "°"; }

void checkJointLimits(const Config& cfg, const HandModel& model, const std::string& key, const std::string& name,
                      double q) {
  const JointInfo& j = model.joints()[model.jointIndex(name)];
  if (j.has_limits && (q < j.lower - 1e-12 || q > j.upper + 1e-12))
    configFail(cfg, key + "." + name,
               degText(q) + " is outside the joint limits [" + degText(j.lower) + ", " + degText(j.upper) + "]");
}

void checkJointUnits(const Config& cfg, const HandModel& model, const std::string& key, const std::string& name,
                     bool prismatic_key) {
  const std::string alt = prismatic_key ? "_deg" : "_mm";
  const JointInfo& j = model.joints()[model.jointIndex(name)];
  if ((j.type == JointType::Prismatic) != prismatic_key)
    configFail(cfg, key + "." + name,
               std::string("is ") + (prismatic_key ? "not prismatic" : "prismatic") + ": give it under the " + alt +
                   " key (" + (prismatic_key ? "degrees" : "millimetres") + ")");
}

void initialActuatedState(const Config& cfg, const HandModel& model, SimTK::Vector& q0, SimTK::Vector& u0) {
  q0 = SimTK::Vector(model.numActuated(), 0.0);
  u0 = SimTK::Vector(model.numActuated(), 0.0);
  // revolute in degrees, prismatic in millimetres (SI inside)
  for (const auto& [key, map, prismatic] :
       {std::tuple{"initial.q_deg", &cfg.initial.q_rad, false}, std::tuple{"initial.q_mm", &cfg.initial.q_m, true}})
    for (const auto& [name, q] : *map) {
      q0[actuatedIndex(cfg, model, key, name)] = q;
      checkJointUnits(cfg, model, key, name, prismatic);
      checkJointLimits(cfg, model, key, name, q);
    }
  for (const auto& [key, map, prismatic] : {std::tuple{"initial.qdot_deg_per_s", &cfg.initial.u_rad_per_s, false},
                                            std::tuple{"initial.qdot_mm_per_s", &cfg.initial.u_m_per_s, true}})
    for (const auto& [name, u] : *map) {
      u0[actuatedIndex(cfg, model, key, name)] = u;
      checkJointUnits(cfg, model, key, name, prismatic);
    }
}

std::vector<ContactPointSpec> sampledContactPoints(const Config& cfg, const HandDescription& desc,
                                                   const std::function<double(const std::string&)>& mu_of,
                                                   std::vector<std::string>* point_links) {
  const ContactSamplingConfig& c = cfg.contact_points;
  std::vector<std::string> links = c.links;
  if (links.empty())
    for (const auto& l : desc.links)
      if (!l.collisions.empty()) links.push_back(l.name);
  LinkContactSampling sampling;
  sampling.spacing_m = c.spacing_m;
  sampling.box_sphere_radius_m = c.sphere_radius_m;
  sampling.box_faces = c.faces;
  std::vector<ContactPointSpec> points;
  for (const std::string& l : links) {
    if (desc.findLink(l) < 0) configFail(cfg, "contact_points.links", "no link '" + l + "' in " + cfg.hand.urdf);
    std::vector<ContactPointSpec> pl;
    try {
      pl = linkContactPoints(desc, l, sampling);
    } catch (const std::invalid_argument& e) {
      configFail(cfg, "contact_points", e.what());
    }
    const double mu = mu_of(l);
    for (ContactPointSpec& p : pl) {
      p.mu_static = p.mu_dynamic = mu;
      if (point_links) point_links->push_back(l);
      points.push_back(p);
    }
  }
  if (points.empty()) configFail(cfg, "contact_points.links", "no collision geometry on the listed links");
  return points;
}

nlohmann::ordered_json numberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

std::vector<GraspContact> activeGraspContacts(const HandModel& model, const SimTK::State& s, const PlacedObject& object,
                                              const std::vector<ContactReport>& rep, const std::vector<double>& point_mu,
                                              std::vector<int>* which) {
  std::vector<GraspContact> out;
  const SimTK::Transform X_WO = objectPoseInWorld(model, s, object);
  for (size_t i = 0; i < rep.size(); ++i) {
    if (!rep[i].active) continue;
    GraspContact g;
    const SimTK::Vec3 p_O = ~X_WO * rep[i].p_WContact, n_O = -(~X_WO.R() * rep[i].n_W);
    g.p_O = {p_O[0], p_O[1], p_O[2]};
    g.n_O = Eigen::Vector3d(n_O[0], n_O[1], n_O[2]).normalized();
    g.mu = point_mu[i];
    out.push_back(g);
    if (which) which->push_back(static_cast<int>(i));
  }
  return out;
}

EventFunctions concatenateEvents(std::vector<EventFunctions> parts) {
  EventFunctions ev;
  std::vector<int> offset;
  for (const EventFunctions& p : parts) {
    if (p.num_monitored > 0) throw std::invalid_argument("concatenateEvents: a part has maximum monitors");
    offset.push_back(ev.count);
    ev.count += p.count;
  }
  ev.eval = [parts, offset](const SimTK::State& s, double* g) {
    for (size_t k = 0; k < parts.size(); ++k)
      if (parts[k].eval) parts[k].eval(s, g + offset[k]);
  };
  ev.on_start = [parts](SimTK::State& s) {
    for (const EventFunctions& p : parts)
      if (p.on_start) p.on_start(s);
  };
  ev.on_root = [parts, offset](SimTK::State& s, const int* dirs) {
    for (size_t k = 0; k < parts.size(); ++k)
      if (parts[k].on_root) parts[k].on_root(s, dirs + offset[k]);
  };
  ev.on_end = [parts](SimTK::State& s) {
    for (const EventFunctions& p : parts)
      if (p.on_end) p.on_end(s);
  };
  return ev;
}

}  // namespace handsim
