// The controller's model of the hand and the map from actuator commands to
// mobility forces.
//
// Exact model (no mismatch): the control law evaluates M, C, G on the plant's
// own State (already realized to Velocity when Simbody asks for forces): no
// copy, nothing to keep in step. With a model mismatch, the controller owns a
// HandModel built from a perturbed copy of the plant's HandDescription; each
// run owns a State of that copy (makeState(), kept by the controllers in a
// cache entry of the plant's State) and each evaluation copies the plant's
// t, q, u into it and realizes it to Stage::Velocity, so M, C, G come from the
// controller's belief. A ControllerModel holds no per-run data: it is
// immutable once built and may be shared by runs and threads.
//
// The private model is built without coupling constraints, joint stops or
// dampers: the laws use only M, C and gravity (inverse dynamics ignores
// constraints anyway), and the coupling map S is applied explicitly. Its q
// order is the plant's (same joints, same mobilizers): checked by checkPlant().
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "model/hand_description.h"
#include "model/hand_model.h"
#include "model/simbody.h"

namespace handsim {

/// Raw element access for the hot paths (SimTK::Vector's operator[] goes
/// through an out-of-line helper). Vectors here are contiguous.
inline const double* vecData(const SimTK::Vector& v) { return v.getContiguousScalarData(); }
inline double* vecData(SimTK::Vector& v) { return v.updContiguousScalarData(); }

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

/// The plant's actuated coordinates and coupling u = S u_a, as index lists.
struct ActuationMap {
  std::vector<std::string> names;   ///< actuated joint names (DOF order)
  std::vector<int> u_of_act;        ///< u index of each actuated DOF (its leader coordinate)
  std::vector<int> act_of_u;        ///< actuated DOF driving each u, -1 if none
  std::vector<double> mult_of_u;    ///< S(u, act_of_u[u])
  std::vector<double> offset_of_u;  ///< c(u): q = S q_a + c (mimic offsets)
  int na() const { return static_cast<int>(names.size()); }
  int nu() const { return static_cast<int>(act_of_u.size()); }
  /// y = S x (na -> nu);  x = Sᵀ y (nu -> na). No allocation.
  void expand(const SimTK::Vector& x_a, SimTK::Vector& y) const;
  void reduce(const SimTK::Vector& y, SimTK::Vector& x_a) const;
};

class ControllerModel {
 public:
  /// The plant need not be finalized yet (controllers are added before
  /// plant.finalize()). Throws std::invalid_argument on a bad mismatch.
  ControllerModel(const HandModel& plant, const ModelMismatch& mismatch);

  /// True when the law runs on the plant's own State (exact model).
  bool sharesPlant() const { return shares_plant_; }
  /// The model whose M, C, G the law uses (the plant, or the perturbed copy).
  const HandModel& dynamicsModel() const { return shares_plant_ ? plant_ : *copy_; }
  /// The private (unconstrained, possibly perturbed) copy; always built.
  const HandModel& copy() const { return *copy_; }
  const ActuationMap& actuation() const { return map_; }

  /// State to evaluate the law on: the plant state itself (exact model;
  /// `model_state` is not touched), or `model_state` (a State of copy(), from
  /// makeState(), owned by the run) with the plant's t, q, u copied in and
  /// realized to Velocity (no allocation). `plant_state` must be realized to
  /// Velocity.
  const SimTK::State& sync(const SimTK::State& plant_state, SimTK::State& model_state) const;
  /// A new State of copy() (realized to Position; allocates): a run's own
  /// State for sync(), or for other uses of the copy (Jacobians at IK poses).
  SimTK::State makeState() const { return copy_->makeState(); }
  /// Number of q and u of copy() (and of a plant that passes checkPlant()).
  int numQ() const { return nq_; }
  int numU() const { return nu_; }

  /// Checks the (finalized) plant has the copy's joints at the same q
  /// indices. Throws std::invalid_argument naming the joint.
  void checkPlant() const;

 private:
  const HandModel& plant_;
  std::unique_ptr<HandModel> copy_;
  bool shares_plant_ = true;
  ActuationMap map_;
  int nq_ = 0, nu_ = 0;
};

}  // namespace handsim
