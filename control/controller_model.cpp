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

void ActuationMap::expand(const SimTK::Vector& x_a, SimTK::Vector& y) const {
  // y = S x_a
  const double* x = vecData(x_a);
  double* out = vecData(y);
  for (int u = 0; u < nu(); ++u) out[u] = act_of_u[u] >= 0 ? mult_of_u[u] * x[act_of_u[u]] : 0.0;
}

void ActuationMap::reduce(const SimTK::Vector& y, SimTK::Vector& x_a) const {
  // x_a = Sᵀ y
  const double* in = vecData(y);
  double* x = vecData(x_a);
  for (int a = 0; a < na(); ++a) x[a] = 0;
  for (int u = 0; u < nu(); ++u)
    if (act_of_u[u] >= 0) x[act_of_u[u]] += mult_of_u[u] * in[u];
}

ControllerModel::ControllerModel(const HandModel& plant, const ModelMismatch& mismatch)
    : plant_(plant), shares_plant_(mismatch.exact()) {
  ModelOptions opt = plant.options();
  opt.enforce_mimic = false;
  opt.joint_limit_stops = false;
  opt.joint_damping = false;
  copy_ = std::make_unique<HandModel>(perturbDescription(plant.description(), mismatch), opt);
  copy_->finalize();
  nq_ = copy_->system().getDefaultState().getNQ();
  nu_ = copy_->system().getDefaultState().getNU();
  // Coupling structure from the plant's joints (valid before its finalize),
  // u indices from the copy (same mobilizers in the same order).
  const auto& pj = plant.joints();
  const auto& cj = copy_->joints();
  if (pj.size() != cj.size())
    throw std::invalid_argument("ControllerModel: controller model of " + plant.description().source +
                                " has a different number of joints");
  map_.act_of_u.assign(nu_, -1);
  map_.mult_of_u.assign(nu_, 0.0);
  map_.offset_of_u.assign(nu_, 0.0);
  for (int ji : plant.actuatedJoints()) {
    map_.names.push_back(pj[ji].name);
    map_.u_of_act.push_back(cj[ji].q_index);
  }
  for (size_t ji = 0; ji < pj.size(); ++ji) {
    if (pj[ji].type == JointType::Fixed) continue;
    const int u = cj[ji].q_index;
    if (pj[ji].actuated_index >= 0) {
      map_.act_of_u[u] = pj[ji].actuated_index;
      map_.mult_of_u[u] = 1;
    } else if (pj[ji].coupled) {
      map_.act_of_u[u] = pj[pj[ji].leader].actuated_index;
      map_.mult_of_u[u] = pj[ji].multiplier;
      map_.offset_of_u[u] = pj[ji].offset;
    }
  }
}

void ControllerModel::checkPlant() const {
  const auto& pj = plant_.joints();
  const auto& cj = copy_->joints();
  if (!plant_.finalized())
    throw std::invalid_argument("ControllerModel: plant " + plant_.description().source + " is not finalized");
  if (plant_.system().getDefaultState().getNQ() != nq_)
    throw std::invalid_argument("ControllerModel: controller model of " + plant_.description().source +
                                " has a different number of q from the plant");
  for (size_t i = 0; i < pj.size(); ++i)
    if (pj[i].name != cj[i].name || pj[i].q_index != cj[i].q_index)
      throw std::invalid_argument("ControllerModel: joint '" + pj[i].name +
                                  "' has a different q index in the controller model");
}

const SimTK::State& ControllerModel::sync(const SimTK::State& plant_state, SimTK::State& model_state) const {
  if (shares_plant_) return plant_state;
  model_state.setTime(plant_state.getTime());
  model_state.updQ() = plant_state.getQ();
  model_state.updU() = plant_state.getU();
  copy_->system().realize(model_state, SimTK::Stage::Velocity);
  return model_state;
}

}  // namespace handsim
