#include "experiments/kinds/grip.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "experiments/kinds/common.h"

namespace handsim {

namespace {

// Links moved by joint j: its child link and every link below it.
std::set<std::string> linksBelow(const HandModel& model, int j) {
  std::set<std::string> below{model.joints()[j].child};
  for (bool grew = true; grew;) {
    grew = false;
    for (const JointInfo& ji : model.joints())
      if (below.count(ji.parent) && below.insert(ji.child).second) grew = true;
  }
  return below;
}

Eigen::Vector3d eig(const SimTK::Vec3& v) { return {v[0], v[1], v[2]}; }

}  // namespace

Section<GripForceConfig> gripForceSection() {
  using G = GripForceConfig;
  Section<G> grip;
  grip.names("motors", &G::motors)
      .num("setpoint_N", &G::setpoint_N, 0, Check::NonNegative)
      .numberMap("setpoints_N", &G::setpoints_N)
      .num("integral_gain_Nm_per_Ns", &G::integral_gain_Nm_per_Ns, 1, Check::Positive)
      .num("torque_limit_Nm", &G::torque_limit_Nm, 1, Check::Positive);
  grip.validate([](const ConfigReader& r, const YAML::Node& n, const std::string& p, G& g) {
    if (g.motors.empty()) r.fail(n, p + ".motors", "required: the finger motors (actuated joints) whose grip force is regulated");
    if (!(g.setpoint_N > 0)) r.fail(n["setpoint_N"] ? n["setpoint_N"] : n, p + ".setpoint_N", "required: the grip force per finger, > 0 N");
    for (const auto& [motor, f] : g.setpoints_N) {
      if (std::find(g.motors.begin(), g.motors.end(), motor) == g.motors.end())
        r.fail(n["setpoints_N"], p + ".setpoints_N." + motor, "not one of " + p + ".motors");
      if (!(f > 0)) r.fail(n["setpoints_N"], p + ".setpoints_N." + motor, "must be > 0 N");
    }
  });
  return grip;
}

GripForceRegulator& addGripForce(const Config& cfg, const std::string& key, HandModel& model, const GripForceConfig& g,
                                 const ContactModel* contacts, const std::vector<std::string>& point_link,
                                 const std::vector<double>& closing_velocity, std::vector<int>& point_finger) {
  GripForceOptions o;
  o.setpoint_N = g.setpoint_N;
  o.integral_gain_Nm_per_Ns = g.integral_gain_Nm_per_Ns;
  o.torque_limit_Nm = g.torque_limit_Nm;
  point_finger.assign(point_link.size(), -1);
  const std::string mkey = key + ".motors";
  for (size_t f = 0; f < g.motors.size(); ++f) {
    const int k = actuatedIndex(cfg, model, mkey, g.motors[f]);
    if (closing_velocity[k] == 0)
      configFail(cfg, mkey, "motor '" + g.motors[f] + "' does not close (closing velocity 0): no grip direction");
    const auto own = g.setpoints_N.find(g.motors[f]);
    o.fingers.push_back({g.motors[f], closing_velocity[k] > 0 ? 1.0 : -1.0, own == g.setpoints_N.end() ? NAN : own->second});
    const std::set<std::string> links = linksBelow(model, model.actuatedJoints()[k]);
    for (size_t i = 0; i < point_link.size(); ++i) {
      if (!links.count(point_link[i])) continue;
      if (point_finger[i] >= 0)
        configFail(cfg, mkey, "motors '" + g.motors[point_finger[i]] + "' and '" + g.motors[f] + "' move the same link '" +
                                  point_link[i] + "' (one motor per finger)");
      point_finger[i] = static_cast<int>(f);
    }
  }
  const std::vector<int>* pf = &point_finger;
  o.normal_forces = [contacts, pf](const SimTK::State& s, std::vector<double>& F) {
    std::fill(F.begin(), F.end(), 0.0);
    const std::vector<double> fn = contacts->normalForces(s);
    for (size_t i = 0; i < fn.size() && i < pf->size(); ++i)
      if ((*pf)[i] >= 0) F[(*pf)[i]] += fn[i];
  };
  try {
    return addGripForceRegulator(model, o);
  } catch (const std::invalid_argument& e) {
    configFail(cfg, key, e.what());
  }
}

InternalForceSplit contactForceSplit(const HandModel& model, const SimTK::State& s, const PlacedObject& object,
                                     const SimTK::Vec3& p_OCog, const std::vector<ContactReport>& rep, Eigen::MatrixXd* G_out) {
  const SimTK::Vec3 p_WCog = objectPoseInWorld(model, s, object) * p_OCog;
  std::vector<Eigen::Vector3d> p_W;
  std::vector<double> f;
  for (const ContactReport& r : rep) {
    if (!r.active) continue;
    p_W.push_back(eig(r.p_WContact));
    for (int c = 0; c < 3; ++c) f.push_back(-r.F_Hand_W[c]);  // the force on the object
  }
  const Eigen::MatrixXd G = graspMatrix(p_W, eig(p_WCog));
  if (G_out) *G_out = G;
  return splitContactForces(G, Eigen::Map<const Eigen::VectorXd>(f.data(), f.size()));
}

}  // namespace handsim
