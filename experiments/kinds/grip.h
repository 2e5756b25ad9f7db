// Grip-force regulation (control/grip_force.h) as the kinds configure it, declared
// once: the section (grasp.grip_force, arm.grip_force), each motor's finger (the
// contact points on the links it moves), and the internal-force split of the
// active contacts' forces on the object.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "contact/contact_force.h"
#include "contact/contact_object.h"
#include "control/grip_force.h"
#include "experiments/config.h"
#include "experiments/config_schema.h"

namespace handsim {

struct GripForceConfig {
  std::vector<std::string> motors;                    ///< actuated joints, one finger each
  double setpoint_N = 0;                              ///< F_set per finger
  std::map<std::string, double> setpoints_N;          ///< F_set of the listed motors' fingers (the others: setpoint_N)
  double integral_gain_Nm_per_Ns = 1;                 ///< k_i
  double torque_limit_Nm = 1;                         ///< |τ| of the added torque
};

/// motors (required), setpoint_N (required, > 0), setpoints_N {motor: N} (per finger, each one
/// of motors), integral_gain_Nm_per_Ns (1), torque_limit_Nm (1).
Section<GripForceConfig> gripForceSection();

/// Adds the regulator of `g` to `model` (before finalize()): finger f's normal force is the sum
/// over the contact points on the links its motor moves (point_link[i]: the link of point i,
/// point_finger receives each point's finger or -1), its closing direction the sign of
/// closing_velocity[its actuated index]. `contacts` must outlive the model. Throws ConfigError
/// naming `key` (e.g. "grasp.grip_force"): an unknown motor, a motor that does not close, two
/// motors moving the same link, or the regulator's own refusal.
GripForceRegulator& addGripForce(const Config& cfg, const std::string& key, HandModel& model, const GripForceConfig& g,
                                 const ContactModel* contacts, const std::vector<std::string>& point_link,
                                 const std::vector<double>& closing_velocity, std::vector<int>& point_finger);

/// The internal-force split (control/grip_force.h) of the active pairs' forces on `object`
/// about its centre of mass p_OCog (World); G_out: the grasp matrix of those contacts.
InternalForceSplit contactForceSplit(const HandModel& model, const SimTK::State& s, const PlacedObject& object,
                                     const SimTK::Vec3& p_OCog, const std::vector<ContactReport>& rep,
                                     Eigen::MatrixXd* G_out = nullptr);

}  // namespace handsim
