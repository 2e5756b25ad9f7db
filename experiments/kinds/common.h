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

/// Names of the actuated joints, in actuated order.
std::vector<std::string> actuatedNames(const HandModel& model);

/// A metric value: the number, or null when it is not finite (JSON has no NaN).
nlohmann::ordered_json numberOrNull(double v);

/// rad as "12.345678°".
std::string degText(double rad);

}  // namespace handsim
