// The controller's own model of the hand: a HandModel built from a (possibly
// perturbed) copy of the plant's HandDescription, with its own State. Each
// evaluation copies the plant's t, q, u into that State and realizes it to
// Stage::Velocity, so M, C, G come from the controller's belief, not the plant.
//
// Model mismatch (robustness studies): link masses and inertias scaled (globally
// and/or per link), joint-origin translations scaled (link lengths). The
// controller model keeps the plant's topology (same joints, same q order) but
// drops joint stops and dampers: the control laws use only M, C and gravity.
#pragma once
#include <map>
#include <memory>
#include <string>

#include "model/hand_description.h"
#include "model/hand_model.h"
#include "model/simbody.h"

namespace handsim {

struct ModelMismatch {
  double mass_scale = 1;                           ///< every link's mass and inertia × this
  std::map<std::string, double> link_mass_scale;   ///< extra factor per link name (mass and inertia)
  double length_scale = 1;                         ///< every joint origin translation × this
  bool exact() const { return mass_scale == 1 && link_mass_scale.empty() && length_scale == 1; }
};

/// m_L ← m_L s s_L, I_L ← I_L s s_L (COM unchanged); p_PJ ← p_PJ s_len.
/// Throws std::invalid_argument if a factor is not positive and finite or a
/// link_mass_scale key names no link (the message names the key).
HandDescription perturbDescription(const HandDescription& desc, const ModelMismatch& mismatch);

class ControllerModel {
 public:
  /// Builds (and finalizes) the controller's model from plant.description()
  /// perturbed by `mismatch`, with the plant's gravity, root pose and mimic
  /// setting. The plant need not be finalized yet (controllers are added
  /// before plant.finalize()); same description => same q order.
  ControllerModel(const HandModel& plant, const ModelMismatch& mismatch);
  /// Checks the plant (now finalized) has the controller model's joints at the
  /// same q indices. Throws std::invalid_argument naming the joint.
  void checkPlant(const HandModel& plant) const;

  const HandModel& model() const { return *model_; }
  /// Copies the plant state's t, q, u into the controller's State and realizes
  /// it to Stage::Velocity. No allocation. Returns the controller State.
  const SimTK::State& sync(const SimTK::State& plant_state) const;
  /// The controller's State for other scratch uses (e.g. IK Jacobians).
  SimTK::State& scratch() const { return state_; }

 private:
  std::unique_ptr<HandModel> model_;
  mutable SimTK::State state_;
};

}  // namespace handsim
