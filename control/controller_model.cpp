#include "control/controller_model.h"

#include <cmath>
#include <stdexcept>

namespace handsim {

namespace {
void requireFactor(double f, const std::string& what) {
  if (!(f > 0) || !std::isfinite(f))
    throw std::invalid_argument("model mismatch: " + what + " must be positive and finite, got " + std::to_string(f));
}
}  // namespace

HandDescription perturbDescription(const HandDescription& desc, const ModelMismatch& mismatch) {
  requireFactor(mismatch.mass_scale, "mass_scale");
  requireFactor(mismatch.length_scale, "length_scale");
  for (const auto& [name, f] : mismatch.link_mass_scale) {
    if (desc.findLink(name) < 0)
      throw std::invalid_argument("model mismatch: link_mass_scale names no link '" + name + "' in " + desc.source);
    requireFactor(f, "link_mass_scale['" + name + "']");
  }
  HandDescription out = desc;
  for (LinkSpec& l : out.links) {
    double f = mismatch.mass_scale;
    auto it = mismatch.link_mass_scale.find(l.name);
    if (it != mismatch.link_mass_scale.end()) f *= it->second;
    // m ← f m, I_Com ← f I_Com (a denser body of the same shape)
    l.mass_kg *= f;
    l.I_Com_L *= f;
  }
  for (JointSpec& j : out.joints) j.X_PJ.updP() *= mismatch.length_scale;  // p_PJ ← s p_PJ
  return out;
}

ControllerModel::ControllerModel(const HandModel& plant, const ModelMismatch& mismatch) {
  ModelOptions opt = plant.options();
  opt.joint_limit_stops = false;
  opt.joint_damping = false;
  model_ = std::make_unique<HandModel>(perturbDescription(plant.description(), mismatch), opt);
  model_->finalize();
  state_ = model_->makeState();
}

void ControllerModel::checkPlant(const HandModel& plant) const {
  const auto& pj = plant.joints();
  const auto& cj = model_->joints();
  if (!plant.finalized())
    throw std::invalid_argument("ControllerModel: plant " + plant.description().source + " is not finalized");
  if (pj.size() != cj.size() || plant.system().getDefaultState().getNQ() != state_.getNQ())
    throw std::invalid_argument("ControllerModel: controller model of " + plant.description().source +
                                " has a different topology from the plant");
  for (size_t i = 0; i < pj.size(); ++i)
    if (pj[i].name != cj[i].name || pj[i].q_index != cj[i].q_index)
      throw std::invalid_argument("ControllerModel: joint '" + pj[i].name +
                                  "' has a different q index in the controller model");
}

const SimTK::State& ControllerModel::sync(const SimTK::State& plant_state) const {
  state_.setTime(plant_state.getTime());
  state_.updQ() = plant_state.getQ();
  state_.updU() = plant_state.getU();
  model_->system().realize(state_, SimTK::Stage::Velocity);
  return state_;
}

}  // namespace handsim
