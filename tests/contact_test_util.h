// Shared setup for the contact tests: the planar finger of [Barrett2013] with
// its closed-form twin (model/planar_*.h), walls, and constant joint torques.
#pragma once
#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "contact/contact_force.h"
#include "model/hand_model.h"
#include "model/planar_dynamics.h"
#include "model/planar_kinematics.h"
#include "model/urdf_loader.h"
#include "tests/planar_finger_inertia.h"

namespace handsim::testing {

inline const HandDescription& planarFinger() {
  static const HandDescription desc = loadUrdfFile(std::string(HANDSIM_SOURCE_DIR) + "/model/hands/planar_finger.urdf");
  return desc;
}

inline const HandDescription& barrettHand() {
  static const HandDescription desc = loadUrdfFile(std::string(HANDSIM_SOURCE_DIR) + "/model/hands/barrett_bh8.urdf");
  return desc;
}

// A two-jaw gripper: jaw A above the base moving -y, jaw B below moving +y, each a
// 40 x 10 x 20 mm box on a prismatic joint; the faces are 30 mm apart at q = 0 (gap
// 0.03 - qA - qB). Jaw A - base - jaw B: the jaws are two mobilizers apart.
inline const char* kTwoJawsUrdf = R"(<robot name="two_jaws">
  <link name="base"><inertial><mass value="0.2"/><inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.01 0.01 0.01"/></geometry></collision></link>
  <link name="jaw_a"><inertial><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.04 0.01 0.02"/></geometry></collision></link>
  <link name="jaw_b"><inertial><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.04 0.01 0.02"/></geometry></collision></link>
  <joint name="ja" type="prismatic"><parent link="base"/><child link="jaw_a"/>
    <origin xyz="0 0.02 0"/><axis xyz="0 -1 0"/><limit lower="-0.05" upper="0.05" effort="100" velocity="1"/></joint>
  <joint name="jb" type="prismatic"><parent link="base"/><child link="jaw_b"/>
    <origin xyz="0 -0.02 0"/><axis xyz="0 1 0"/><limit lower="-0.05" upper="0.05" effort="100" velocity="1"/></joint>
</robot>)";

inline const HandDescription& twoJawGripper() {
  static const HandDescription desc = parseUrdfString(kTwoJawsUrdf, "two_jaws.urdf");
  return desc;
}

inline ModelOptions planarOptions(bool gravity) {
  ModelOptions o;
  if (!gravity) o.gravity_W = SimTK::Vec3(0);
  return o;
}

/// Plane coordinates (x, y) of the planar model are World (x, z).
inline SimTK::Vec3 planeToWorld(const Eigen::Vector2d& p) { return SimTK::Vec3(p[0], 0, p[1]); }

inline ContactMaterial material(double Ke, double Be, double mu = 0) {
  ContactMaterial m;
  m.name = "test";
  m.stiffness_N_per_m = Ke;
  m.damping_N_s_per_m = Be;
  m.mu_static = mu;
  m.mu_dynamic = mu;
  return m;
}

/// Constant mobility force on joint `name` (N m).
inline void addJointTorque(HandModel& model, const std::string& name, double tau_Nm) {
  const JointInfo& ji = model.joints()[model.jointIndex(name)];
  SimTK::Force::MobilityConstantForce(model.forces(), model.matter().getMobilizedBody(ji.mobod),
                                      SimTK::MobilizerUIndex(0), tau_Nm);
}

inline void addJointDamper(HandModel& model, const std::string& name, double c_Nms_per_rad) {
  const JointInfo& ji = model.joints()[model.jointIndex(name)];
  SimTK::Force::MobilityLinearDamper(model.forces(), model.matter().getMobilizedBody(ji.mobod),
                                     SimTK::MobilizerUIndex(0), c_Nms_per_rad);
}

inline void setPlanarState(const HandModel& model, SimTK::State& s, const Eigen::Vector2d& q,
                           const Eigen::Vector2d& u) {
  SimTK::Vector qa(2), ua(2);
  qa[0] = q[0];
  qa[1] = q[1];
  ua[0] = u[0];
  ua[1] = u[1];
  setActuatedQ(model, s, qa);
  setActuatedU(model, s, ua);
  model.system().realize(s, SimTK::Stage::Acceleration);
}

inline Eigen::Vector2d planarQ(const HandModel& model, const SimTK::State& s) {
  const SimTK::Vector q = getActuatedQ(model, s);
  return Eigen::Vector2d(q[0], q[1]);
}

inline Eigen::Vector2d planarU(const HandModel& model, const SimTK::State& s) {
  const SimTK::Vector u = getActuatedU(model, s);
  return Eigen::Vector2d(u[0], u[1]);
}

}  // namespace handsim::testing
