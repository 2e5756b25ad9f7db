#include "control/hand_controller.h"

#include <cmath>
#include <stdexcept>

namespace handsim {

JointGains gainsFromNaturalFrequency(const std::vector<double>& wn_rad_per_s, const std::vector<double>& zeta,
                                     const std::vector<std::string>& names) {
  const size_t n = zeta.size();
  if (wn_rad_per_s.size() != n || (!names.empty() && names.size() != n))
    throw std::invalid_argument("gainsFromNaturalFrequency: " + std::to_string(wn_rad_per_s.size()) +
                                " natural frequencies, " + std::to_string(n) + " damping ratios" +
                                (names.empty() ? "" : ", " + std::to_string(names.size()) + " DOF names"));
  JointGains g;
  for (size_t i = 0; i < n; ++i) {
    const std::string dof = names.empty() ? "DOF " + std::to_string(i) : "'" + names[i] + "'";
    for (auto [val, what] : {std::pair<double, const char*>{wn_rad_per_s[i], "natural frequency"}, {zeta[i], "damping ratio"}})
      if (!std::isfinite(val) || val < 0)
        throw std::invalid_argument(std::string("gainsFromNaturalFrequency: ") + what + " for " + dof +
                                    " must be finite and >= 0, got " + std::to_string(val));
    // Kp = ωn², Kd = 2 ζ ωn
    g.kp_per_s2.push_back(wn_rad_per_s[i] * wn_rad_per_s[i]);
    g.kd_per_s.push_back(2 * zeta[i] * wn_rad_per_s[i]);
  }
  return g;
}

JointGains uniformGains(int n, double wn_rad_per_s, double zeta) {
  return gainsFromNaturalFrequency(std::vector<double>(n, wn_rad_per_s), std::vector<double>(n, zeta));
}

void validateGains(const std::vector<double>& kp, const std::vector<double>& kd,
                   const std::vector<std::string>& names, const std::string& what) {
  const size_t n = names.size();
  if (kp.size() != n || kd.size() != n) {
    std::string list;
    for (const auto& nm : names) list += (list.empty() ? "" : ", ") + nm;
    throw std::invalid_argument(what + ": expected " + std::to_string(n) + " gains (one per DOF: " + list +
                                "), got Kp " + std::to_string(kp.size()) + ", Kd " + std::to_string(kd.size()));
  }
  for (size_t i = 0; i < n; ++i) {
    for (auto [val, gname] : {std::pair<double, const char*>{kp[i], "Kp"}, {kd[i], "Kd"}}) {
      if (!std::isfinite(val) || val < 0)
        throw std::invalid_argument(what + ": " + gname + " for '" + names[i] + "' must be finite and >= 0, got " +
                                    std::to_string(val));
    }
  }
}

std::vector<double> torqueLimitsFromUrdf(const HandModel& model) {
  std::vector<double> lim;
  for (int ji : model.actuatedJoints()) {
    const double e = model.joints()[ji].effort;
    lim.push_back(e > 0 ? e : std::numeric_limits<double>::infinity());
  }
  return lim;
}

int ControlSample::numSaturated() const {
  int n = 0;
  for (bool b : saturated) n += b ? 1 : 0;
  return n;
}

HandController::HandController(const HandModel& plant, const ControllerOptions& options)
    : plant_(plant), cmodel_(plant, options.mismatch), saturate_(options.saturate) {
  names_ = cmodel_.actuation().names;
  act_u_ = cmodel_.actuation().u_of_act;
  limits_ = options.torque_limit.empty() ? torqueLimitsFromUrdf(plant) : options.torque_limit;
  if (static_cast<int>(limits_.size()) != numActuated())
    throw std::invalid_argument("controller: expected " + std::to_string(numActuated()) +
                                " torque limits (one per actuated DOF), got " + std::to_string(limits_.size()));
  for (int a = 0; a < numActuated(); ++a)
    if (!(limits_[a] >= 0))
      throw std::invalid_argument("controller: torque limit for '" + names_[a] + "' must be >= 0 (inf = none), got " +
                                  std::to_string(limits_[a]));
}

void HandController::realizeTopology(SimTK::State& state) const {
  ControllerRunData initial;
  initial.saturation_events.assign(numActuated(), 0);
  if (!cmodel_.sharesPlant()) initial.model_state = cmodel_.makeState();
  run_index_ = allocateRunData(state, initial);
}

void HandController::checkState(const SimTK::State& state) const {
  if (state.getNQ() != cmodel_.numQ() || state.getNU() != cmodel_.numU() || !run_index_.isValid())
    throw std::invalid_argument("controller: plant state of " + plant_.description().source +
                                " does not match the controller model");
}

const std::vector<long>& HandController::saturationEvents(const SimTK::State& state) const {
  checkState(state);
  return baseRunData(state).saturation_events;
}

const SimTK::State& HandController::modelState(const SimTK::State& plant_state) const {
  return cmodel_.sync(plant_state, baseRunData(plant_state).model_state);
}

void HandController::readActuated(const SimTK::State& s, ControlSample& out) const {
  const int na = numActuated();
  ensureSize(out.q, na);
  ensureSize(out.qdot, na);
  const double* q = vecData(s.getQ());
  const double* u = vecData(s.getU());
  double* oq = vecData(out.q);
  double* ou = vecData(out.qdot);
  for (int a = 0; a < na; ++a) {
    oq[a] = q[act_u_[a]];
    ou[a] = u[act_u_[a]];
  }
}

void HandController::saturate(ControlSample& out) const {
  const int na = numActuated();
  ensureSize(out.tau, na);
  if (static_cast<int>(out.saturated.size()) != na) out.saturated.assign(na, false);
  const double* cmd = vecData(out.tau_cmd);
  double* tau = vecData(out.tau);
  for (int a = 0; a < na; ++a) {
    // tau = clamp(tau_cmd, -limit, +limit)
    const double lim = limits_[a], t = cmd[a];
    out.saturated[a] = std::abs(t) > lim;
    tau[a] = (saturate_ && out.saturated[a]) ? std::copysign(lim, t) : t;
  }
}

ControlSample HandController::sample(const SimTK::State& plant_state) const {
  cmodel_.checkPlant();
  checkState(plant_state);
  ControlSample out;
  out.t_s = plant_state.getTime();
  computeCommand(plant_state, out);
  saturate(out);
  return out;
}

void HandController::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>&,
                               SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const {
  checkState(state);
  ControllerRunData& run = baseRunData(state);
  ControlSample& cs = run.sample;
  cs.t_s = state.getTime();
  computeCommand(state, cs);
  saturate(cs);
  // f[u_a] += tau_a (leader coordinates only)
  double* f = vecData(mobilityForces);
  const double* tau = vecData(cs.tau);
  for (int a = 0; a < numActuated(); ++a) {
    f[act_u_[a]] += tau[a];
    if (cs.saturated[a]) ++run.saturation_events[a];
  }
}

}  // namespace handsim
