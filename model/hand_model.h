// A hand built in Simbody from a HandDescription.
//
// Model vs state (as Pinocchio's Model/Data, MuJoCo's mjModel/mjData): a
// HandModel owns the Simbody System; once finalize() has run it is immutable
// and may be shared read-only. Each run (thread) owns its SimTK::State.
// Forces (controllers, contacts) are added between construction and finalize().
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "model/hand_description.h"
#include "model/simbody.h"

namespace handsim {

struct ModelOptions {
  SimTK::Vec3 gravity_W{0, 0, -9.80665};  ///< m/s^2, in World
  SimTK::Transform X_WRoot;               ///< pose of the root link in World (welded)
  bool enforce_mimic = true;              ///< false: mimic joints become independent DOFs
                                          ///< (the Barrett paper's per-joint-torque variant)
  bool joint_limit_stops = true;          ///< Force::MobilityLinearStop at URDF limits
  double limit_stiffness = 1e3;           ///< N m/rad (N/m for prismatic)
  double limit_dissipation = 1.0;         ///< s/rad, Simbody's stop dissipation coefficient
  bool joint_damping = true;              ///< URDF <dynamics damping> as linear dampers
};

/// What a joint became in Simbody.
struct JointInfo {
  std::string name;
  JointType type = JointType::Fixed;
  std::string parent, child;
  SimTK::MobilizedBodyIndex mobod;   ///< mobilizer for this joint (invalid if welded)
  int q_index = -1;                  ///< index into State q (== u index for pin/slider); -1 if fixed
  int actuated_index = -1;           ///< index among the independent coordinates; -1 if coupled/fixed
  bool coupled = false;              ///< follows a leader through a CoordinateCoupler
  int leader = -1;                   ///< index (into joints()) of the root leader when coupled
  double multiplier = 1, offset = 0; ///< q = multiplier * q_leader + offset (resolved to the root leader)
  bool has_limits = false;
  double lower = 0, upper = 0, effort = 0, damping = 0;
};

/// Where a link lives: the Simbody body it was welded into and its frame there.
struct LinkInfo {
  std::string name;
  SimTK::MobilizedBodyIndex mobod;
  SimTK::Transform X_BL;  ///< link frame L in the body frame B
  double mass_kg = 0;     ///< mass of this link alone (after mass_scale)
};

class HandModel {
 public:
  /// Builds bodies, mobilizers, couplings, stops and dampers. Throws ModelError.
  explicit HandModel(const HandDescription& desc, const ModelOptions& options = {});
  HandModel(const HandModel&) = delete;
  HandModel& operator=(const HandModel&) = delete;

  /// Realizes topology: no more forces may be added after this.
  void finalize();
  bool finalized() const { return finalized_; }

  /// Default state: all independent coordinates 0, followers on their coupling,
  /// realized to Stage::Position. Requires finalize().
  SimTK::State makeState() const;

  SimTK::MultibodySystem& system() { return system_; }
  const SimTK::MultibodySystem& system() const { return system_; }
  SimTK::SimbodyMatterSubsystem& matter() { return matter_; }
  const SimTK::SimbodyMatterSubsystem& matter() const { return matter_; }
  SimTK::GeneralForceSubsystem& forces() { return forces_; }
  const SimTK::GeneralForceSubsystem& forces() const { return forces_; }
  const SimTK::Force::Gravity& gravity() const { return gravity_; }

  const HandDescription& description() const { return desc_; }
  const ModelOptions& options() const { return options_; }
  const std::vector<JointInfo>& joints() const { return joints_; }
  const std::vector<LinkInfo>& links() const { return links_; }
  /// Joint indices of the independent (actuated) coordinates, in order.
  const std::vector<int>& actuatedJoints() const { return actuated_; }
  int numActuated() const { return static_cast<int>(actuated_.size()); }
  int numCouplings() const { return static_cast<int>(couplers_.size()); }
  /// The CoordinateCoupler that keeps coupled joint `joint` (index into joints())
  /// on its leader, q = multiplier q_leader + offset; e.g. to release it with
  /// Constraint::disable(state) (BarrettHand breakaway). Throws ModelError naming
  /// the joint if it has no coupler (not coupled, or enforce_mimic = false).
  const SimTK::Constraint::CoordinateCoupler& coupler(int joint) const;
  /// Joint index (into joints()) kept by coupler k, 0 <= k < numCouplings().
  /// Throws ModelError for another k.
  int couplerJoint(int k) const;

  /// Joint / link by name. Throws ModelError naming the unknown name.
  int jointIndex(const std::string& name) const;
  const LinkInfo& link(const std::string& name) const;

  /// Coupling map u = S ua (nu x na): column a has 1 at the leader's u and
  /// `multiplier` at each follower's u. q = S qa + c with c the offsets.
  SimTK::Matrix couplingMatrix() const;
  SimTK::Vector couplingOffset() const;

  /// Sum of all link masses (kg).
  double totalMass() const;

  /// Model summary: bodies, joints, DOFs, couplings, total mass (JSON text).
  std::string summaryJson() const;

 private:
  HandDescription desc_;
  ModelOptions options_;
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  SimTK::Force::Gravity gravity_;
  std::vector<JointInfo> joints_;
  std::vector<LinkInfo> links_;
  std::vector<int> actuated_;
  std::vector<SimTK::Constraint::CoordinateCoupler> couplers_;
  std::map<int, int> coupler_of_joint_;  ///< joint index -> index into couplers_
  bool finalized_ = false;
};

/// For every link (index into model.links()), the moving joints (indices into
/// model.joints()) on its path from the root, root first.
std::vector<std::vector<int>> jointsBeforeLinks(const HandModel& model);

/// Independent coordinates qa (rad or m) of a state.
SimTK::Vector getActuatedQ(const HandModel& model, const SimTK::State& state);
SimTK::Vector getActuatedU(const HandModel& model, const SimTK::State& state);

/// Sets independent coordinates and speeds and puts every follower exactly on
/// its coupling (q = S qa + c, u = S ua). Throws ModelError on a size mismatch.
void setActuatedQ(const HandModel& model, SimTK::State& state, const SimTK::Vector& qa);
void setActuatedU(const HandModel& model, SimTK::State& state, const SimTK::Vector& ua);

/// Position in World of station p_L (in link L's frame); state realized to Position.
SimTK::Vec3 stationLocationInWorld(const HandModel& model, const SimTK::State& state,
                                   const std::string& link, const SimTK::Vec3& p_L);

}  // namespace handsim
