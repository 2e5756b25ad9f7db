#include "contact/grasp_validation.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace handsim {

namespace {

// τ_k = τ_hold,k + kp (q_k* − q_k) − kd q̇_k on each actuated coordinate.
class HoldServo : public SimTK::Force::Custom::Implementation {
 public:
  HoldServo(const HandModel& model, SimTK::Vector q_ref, SimTK::Vector tau, std::vector<double> kp, std::vector<double> kd)
      : model_(model), q_ref_(std::move(q_ref)), tau_(std::move(tau)), kp_(std::move(kp)), kd_(std::move(kd)) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobilityForces) const override {
    const SimTK::Vector q = getActuatedQ(model_, s), u = getActuatedU(model_, s);
    for (int k = 0; k < model_.numActuated(); ++k) {
      const JointInfo& j = model_.joints()[static_cast<size_t>(model_.actuatedJoints()[static_cast<size_t>(k)])];
      const size_t i = static_cast<size_t>(k);
      const double tau = tau_[k] + kp_[i] * (q_ref_[k] - q[k]) - kd_[i] * u[k];
      model_.matter().getMobilizedBody(j.mobod).applyOneMobilityForce(s, SimTK::MobilizerUIndex(0), tau, mobilityForces);
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const HandModel& model_;
  SimTK::Vector q_ref_, tau_;
  std::vector<double> kp_, kd_;
};

void checkOptions(const HandModel& model, const SimTK::Vector& q, const SimTK::Vector& tau, const HoldTestOptions& o) {
  if (q.size() != model.numActuated() || tau.size() != model.numActuated())
    throw std::invalid_argument("grasp validation: q_hand and tau_hold need " + std::to_string(model.numActuated()) +
                                " entries (the actuated joints)");
  for (double v : {o.g_test_m_per_s2, o.hold_s, o.sample_dt_s, o.strict_displacement_m, o.strict_rotation_rad,
                   o.bench_displacement_m, o.bench_rotation_rad})
    if (!(v > 0) || !std::isfinite(v)) throw std::invalid_argument("grasp validation: durations and thresholds must be finite and > 0");
  for (const std::vector<double>* g : {&o.kp, &o.kd}) {
    if (!g->empty() && g->size() != static_cast<size_t>(model.numActuated()))
      throw std::invalid_argument("grasp validation: kp and kd need one gain per actuated joint (or none)");
    for (double x : *g)
      if (!(x >= 0) || !std::isfinite(x)) throw std::invalid_argument("grasp validation: kp and kd must be finite and >= 0");
  }
}

// One continuation from the released state s0 with disturbance k enabled (the others off).
HoldDirection holdOne(const HandModel& model, const ContactModel& contact, const std::vector<SimTK::Force::ConstantForce>& pushes,
                      size_t k, const SimTK::State& s0, const SimTK::Vec3& p_OCom, const HoldTestOptions& o) {
  static const char* kNames[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  HoldDirection r;
  r.name = kNames[k];
  r.d_W[k / 2] = k % 2 ? -1 : 1;
  SimTK::State s = s0;
  for (size_t j = 0; j < pushes.size(); ++j)
    if (j != k) pushes[j].disable(s);
  const SimTK::MobilizedBody& body = model.matter().getMobilizedBody(contact.objects().front().mobod);
  model.system().realize(s, SimTK::Stage::Position);
  const SimTK::Transform X_WO0 = body.getBodyTransform(s);
  const SimTK::Vec3 c0 = X_WO0 * p_OCom;
  SimulationOptions sim = o.sim;
  sim.t_final_s = s.getTime() + o.hold_s;
  sim.sample_dt_s = o.sample_dt_s;
  sim.events = contact.eventFunctions();
  const SimulationResult res = simulate(model, s, sim, [&](const SimTK::State& st) {
    if (o.poll) o.poll();
    const SimTK::Transform X_WO = body.getBodyTransform(st);
    // displacement |c − c0|, rotation angle of R0ᵀ R
    r.final_offset_W = X_WO * p_OCom - c0;
    r.final_displacement_m = r.final_offset_W.norm();
    r.max_displacement_m = std::max(r.max_displacement_m, r.final_displacement_m);
    r.max_rotation_rad = std::max(r.max_rotation_rad, std::abs((~X_WO0.R() * X_WO.R()).convertRotationToAngleAxis()[0]));
  });
  // simulate() turns a callback's exception into a failed run: poll again out here, so a
  // stop request leaves validateGraspHold instead of failing this direction
  if (o.poll) o.poll();
  r.status = res.status == RunStatus::Ok ? "ok" : res.reason;
  model.system().realize(s, SimTK::Stage::Velocity);
  for (const ContactReport& c : contact.report(s)) r.contacts_at_end += c.active;
  const bool ok = res.status == RunStatus::Ok;
  r.pass_strict = ok && r.max_displacement_m < o.strict_displacement_m && r.max_rotation_rad < o.strict_rotation_rad;
  r.pass_bench = ok && r.max_displacement_m < o.bench_displacement_m && r.max_rotation_rad < o.bench_rotation_rad;
  return r;
}

}  // namespace

HoldTestResult validateGraspHold(const HandDescription& desc, const ModelOptions& mo, ContactObjectSpec object,
                             const std::vector<ContactPointSpec>& points, const ContactOptions& contact_options,
                             const SimTK::Vector& q_hand, const SimTK::Vector& tau_hold, const HoldTestOptions& o) {
  if (object.shape == ObjectShape::HalfSpace) throw std::invalid_argument("grasp validation: the object must be a solid");
  if (!(object.mass_kg > 0)) throw std::invalid_argument("grasp validation: the object needs a mass > 0");
  object.free = true;
  HandModel model(desc, mo);
  checkOptions(model, q_hand, tau_hold, o);
  ContactModel contact(model, {object}, points, contact_options);
  const size_t na = static_cast<size_t>(model.numActuated());
  SimTK::Force::Custom(model.forces(), new HoldServo(model, q_hand, tau_hold, o.kp.empty() ? std::vector<double>(na, 3.0) : o.kp,
                                                     o.kd.empty() ? std::vector<double>(na, 0.05) : o.kd));
  const SimTK::MobilizedBody& body = model.matter().getMobilizedBody(contact.objects().front().mobod);
  const SimTK::Vec3 p_OCom = objectCenterOfMass(object);
  // F = m g_test d at the centre of mass, one element per direction
  std::vector<SimTK::Force::ConstantForce> pushes;
  for (int k = 0; k < 6; ++k) {
    SimTK::Vec3 d(0);
    d[k / 2] = k % 2 ? -1 : 1;
    pushes.emplace_back(model.forces(), body, p_OCom, object.mass_kg * o.g_test_m_per_s2 * d);
  }
  model.finalize();
  SimTK::State s0 = model.makeState();
  setActuatedQ(model, s0, q_hand);
  model.gravity().setBodyIsExcluded(s0, body.getMobilizedBodyIndex(), true);
  model.system().realize(s0, SimTK::Stage::Velocity);
  HoldTestResult out;
  for (const ContactReport& c : contact.report(s0)) out.initial_penetration_m = std::max(out.initial_penetration_m, c.penetration_m);
  for (size_t k = 0; k < pushes.size(); ++k) {
    out.directions.push_back(holdOne(model, contact, pushes, k, s0, p_OCom, o));
    const HoldDirection& d = out.directions.back();
    out.directions_passed += d.pass_strict;
    out.max_displacement_m = std::max(out.max_displacement_m, d.max_displacement_m);
    out.max_rotation_rad = std::max(out.max_rotation_rad, d.max_rotation_rad);
  }
  out.success = out.directions_passed == 6;
  return out;
}

}  // namespace handsim
