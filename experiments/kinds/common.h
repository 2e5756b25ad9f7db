// Building blocks every kind makes from the shared config sections, in one
// place: the hand model (one URDF parse per file and process), the contact
// options of contact_model, the sampled contact points of contact_points, the
// initial joint state of initial, and ConfigError helpers naming the key.
#pragma once
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "contact/contact_force.h"
#include "contact/contact_object.h"
#include "contact/friction_cone.h"
#include "experiments/config.h"
#include "model/hand_model.h"
#include "model/urdf_loader.h"

namespace handsim {

/// Throws ConfigError "source:line: key: what" (the line of key in the file, when it is there).
[[noreturn]] void configFail(const Config& cfg, const std::string& key, const std::string& what);

/// The parsed URDF of hand.urdf, shared read-only by all runs of a process.
/// Throws ConfigError naming hand.urdf.
std::shared_ptr<const HandDescription> handDescription(const Config& cfg);

/// hand: gravity, base pose X_WRoot (URDF roll-pitch-yaw), couplings, stops.
ModelOptions modelOptions(const HandConfig& hand);

/// contact_model: law (linear eq. 11 | linear_clamped | hunt_crossley), friction.
ContactOptions contactOptions(const ContactModelConfig& m);

SimTK::Vec3 toVec3(const Vec3d& v);

/// Index among the actuated DOFs of the joint `name` given at `key`. Throws
/// ConfigError naming key.name: a coupled joint (names its leader) or no such joint.
int actuatedIndex(const Config& cfg, const HandModel& model, const std::string& key, const std::string& name);

/// Throws ConfigError naming key.name when q is outside the joint's URDF limits.
void checkJointLimits(const Config& cfg, const HandModel& model, const std::string& key, const std::string& name,
                      double q);

/// Throws ConfigError naming key.name when a revolute joint is given under a
/// millimetre key (prismatic_key) or a prismatic one under a degree key.
void checkJointUnits(const Config& cfg, const HandModel& model, const std::string& key, const std::string& name,
                     bool prismatic_key);

/// initial.q_deg / qdot_deg_per_s (revolute) and q_mm / qdot_mm_per_s (prismatic)
/// as actuated q0, u0 (checked names, units and limits).
void initialActuatedState(const Config& cfg, const HandModel& model, SimTK::Vector& q0, SimTK::Vector& u0);

/// contact_points: spheres on the URDF collision primitives of the listed links
/// (every link with geometry when empty), mu set per point by mu_of(link).
/// Throws ConfigError naming contact_points.links.
std::vector<ContactPointSpec> sampledContactPoints(const Config& cfg, const HandDescription& desc,
                                                   const std::function<double(const std::string&)>& mu_of,
                                                   std::vector<std::string>* point_links = nullptr);

/// The active pairs of `rep` (ContactModel::report at `state`) as grasp
/// contacts in the frame O of `object`: p_O, inward normal n_O = -R_OW n_W, mu
/// = point_mu[i]; `which`: their report indices. State realized to Position.
std::vector<GraspContact> activeGraspContacts(const HandModel& model, const SimTK::State& state, const PlacedObject& object,
                                              const std::vector<ContactReport>& rep, const std::vector<double>& point_mu,
                                              std::vector<int>* which = nullptr);

/// The switching functions of a controller with eventCount / evalEvents /
/// onStart / onRoot (control/auto_grasp.h, control/arm_servo.h) as EventFunctions.
template <class C>
EventFunctions controllerEvents(const C* c) {
  EventFunctions ev;
  ev.count = c->eventCount();
  ev.eval = [c](const SimTK::State& s, double* g) { c->evalEvents(s, g); };
  ev.on_start = [c](SimTK::State& s) { c->onStart(s); };
  ev.on_root = [c](SimTK::State& s, const int* dirs) { c->onRoot(s, dirs); };
  return ev;
}

/// One EventFunctions of several, in order: g = (g of parts[0], g of parts[1], ...);
/// on_start, on_root and on_end call each part's (with its slice of dirs). The parts
/// must have no maximum monitors (throws std::invalid_argument otherwise).
EventFunctions concatenateEvents(std::vector<EventFunctions> parts);

/// Names of the actuated joints, in actuated order.
std::vector<std::string> actuatedNames(const HandModel& model);

/// A metric value: the number, or null when it is not finite (JSON has no NaN).
nlohmann::ordered_json numberOrNull(double v);

/// rad as "12.345678°".
std::string degText(double rad);

}  // namespace handsim
