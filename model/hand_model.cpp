#include "model/hand_model.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "model/model_error.h"

namespace handsim {

namespace {

struct Composite {
  double mass = 0;
  SimTK::Vec3 first_moment{0};    // sum m p_BCom
  SimTK::Inertia I_Bo_B{0};       // about the body origin, in B
};

}  // namespace

HandModel::HandModel(const HandDescription& desc, const ModelOptions& options)
    : desc_(desc),
      options_(options),
      matter_(system_),
      forces_(system_),
      gravity_(forces_, matter_, options.gravity_W) {
  const std::string& src = desc_.source;
  if (desc_.links.empty()) throw ModelError(src + ": no links");
  if (!(options_.limit_stiffness >= 0) || !(options_.limit_dissipation >= 0))
    throw ModelError(src + ": limit_stiffness and limit_dissipation must be >= 0");

  // Each link belongs to the body of its nearest non-fixed ancestor (fixed
  // joints weld the child into the parent's body): body link index, X_BL.
  const int nl = static_cast<int>(desc_.links.size());
  std::vector<int> body_of(nl, -1);
  std::vector<SimTK::Transform> X_BL(nl);
  const int root = desc_.findLink(desc_.root_link);
  body_of[root] = root;
  for (const auto& j : desc_.joints) {
    const int p = desc_.findLink(j.parent), c = desc_.findLink(j.child);
    if (j.type == JointType::Fixed) {
      body_of[c] = body_of[p];
      X_BL[c] = X_BL[p] * j.X_PJ;
    } else {
      body_of[c] = c;
    }
  }

  // Composite mass properties per body: m, COM, inertia about B's origin.
  std::vector<Composite> comp(nl);
  for (int i = 0; i < nl; ++i) {
    const LinkSpec& l = desc_.links[i];
    if (!l.has_inertial) continue;
    // p_BCom = X_BL p_LCom;  I_Bo = shift(reexpress(I_Com_L -> B), p_BCom)
    const SimTK::Vec3 p_BCom = X_BL[i] * l.p_LCom;
    const SimTK::Inertia I_Com_B = l.I_Com_L.reexpress(~X_BL[i].R());
    Composite& c = comp[body_of[i]];
    c.mass += l.mass_kg;
    c.first_moment += l.mass_kg * p_BCom;
    c.I_Bo_B += I_Com_B.shiftFromMassCenter(p_BCom, l.mass_kg);
  }
  auto makeBody = [&](int bi) -> SimTK::Body {
    const Composite& c = comp[bi];
    if (c.mass <= 0) return SimTK::Body::Massless();
    return SimTK::Body::Rigid(SimTK::MassProperties(c.mass, c.first_moment / c.mass, c.I_Bo_B));
  };

  // Bodies and mobilizers, parents first.
  std::vector<SimTK::MobilizedBodyIndex> mobod_of_body(nl);
  SimTK::MobilizedBody::Weld rootBody(matter_.Ground(), options_.X_WRoot, makeBody(root),
                                      SimTK::Transform());
  mobod_of_body[root] = rootBody.getMobilizedBodyIndex();
  for (const auto& j : desc_.joints) {
    const int p = desc_.findLink(j.parent), c = desc_.findLink(j.child);
    JointInfo info;
    info.name = j.name;
    info.type = j.type;
    info.parent = j.parent;
    info.child = j.child;
    info.has_limits = j.has_limits;
    info.lower = j.lower;
    info.upper = j.upper;
    info.effort = j.effort;
    info.damping = j.damping;
    if (j.type != JointType::Fixed) {
      // Joint frame in the parent *body* frame; Simbody's Pin turns about z_F,
      // its Slider slides along x_F: align that axis with the URDF axis.
      const SimTK::Transform X_PbJ = X_BL[p] * j.X_PJ;
      const SimTK::CoordinateAxis ax = j.type == JointType::Prismatic ? SimTK::CoordinateAxis(SimTK::XAxis)
                                                                        : SimTK::CoordinateAxis(SimTK::ZAxis);
      const SimTK::Rotation R_JA(j.axis_J, ax);
      const SimTK::Transform X_PF = X_PbJ * SimTK::Transform(R_JA);
      const SimTK::Transform X_BM(R_JA);
      SimTK::MobilizedBody& parent = matter_.updMobilizedBody(mobod_of_body[body_of[p]]);
      if (j.type == JointType::Prismatic) {
        SimTK::MobilizedBody::Slider mb(parent, X_PF, makeBody(c), X_BM);
        mobod_of_body[c] = mb.getMobilizedBodyIndex();
      } else {
        SimTK::MobilizedBody::Pin mb(parent, X_PF, makeBody(c), X_BM);
        mobod_of_body[c] = mb.getMobilizedBodyIndex();
      }
      info.mobod = mobod_of_body[c];
    }
    joints_.push_back(info);
  }
  for (int i = 0; i < nl; ++i) {
    LinkInfo li;
    li.name = desc_.links[i].name;
    li.mobod = mobod_of_body[body_of[i]];
    li.X_BL = X_BL[i];
    li.mass_kg = desc_.links[i].has_inertial ? desc_.links[i].mass_kg : 0;
    links_.push_back(li);
  }

  // Mimic joints: resolve to the root leader, q_f = m q_l + o, as a coupler
  // constraint  q_f - m q_l - o = 0.
  for (size_t ji = 0; ji < joints_.size(); ++ji) {
    const JointSpec& js = desc_.joints[ji];
    if (!js.mimic.present || !options_.enforce_mimic) continue;
    double m = 1, o = 0;
    int cur = static_cast<int>(ji);
    while (desc_.joints[cur].mimic.present) {
      const MimicSpec& ms = desc_.joints[cur].mimic;
      // q_cur = ms.m q_next + ms.o, so q_f = m (ms.m q_next + ms.o) + o
      o = m * ms.offset + o;
      m = m * ms.multiplier;
      cur = desc_.findJoint(ms.leader);
    }
    JointInfo& f = joints_[ji];
    f.coupled = true;
    f.leader = cur;
    f.multiplier = m;
    f.offset = o;
    SimTK::Vector coef(3);
    coef[0] = 1;
    coef[1] = -m;
    coef[2] = -o;
    std::vector<SimTK::MobilizedBodyIndex> bodies{f.mobod, joints_[cur].mobod};
    std::vector<SimTK::MobilizerQIndex> qs{SimTK::MobilizerQIndex(0), SimTK::MobilizerQIndex(0)};
    coupler_of_joint_[static_cast<int>(ji)] = static_cast<int>(couplers_.size());
    couplers_.emplace_back(matter_, new SimTK::Function::Linear(coef), bodies, qs);
  }
  for (size_t ji = 0; ji < joints_.size(); ++ji) {
    JointInfo& ji_ = joints_[ji];
    if (ji_.type == JointType::Fixed || ji_.coupled) continue;
    ji_.actuated_index = static_cast<int>(actuated_.size());
    actuated_.push_back(static_cast<int>(ji));
  }

  // Joint limits as stiff one-sided stops; URDF damping as linear dampers.
  for (const JointInfo& ji : joints_) {
    if (ji.type == JointType::Fixed) continue;
    const SimTK::MobilizedBody& mb = matter_.getMobilizedBody(ji.mobod);
    if (options_.joint_limit_stops && ji.has_limits && options_.limit_stiffness > 0)
      SimTK::Force::MobilityLinearStop(forces_, mb, SimTK::MobilizerQIndex(0), options_.limit_stiffness,
                                       options_.limit_dissipation, ji.lower, ji.upper);
    if (options_.joint_damping && ji.damping > 0)
      SimTK::Force::MobilityLinearDamper(forces_, mb, SimTK::MobilizerUIndex(0), ji.damping);
  }
}

void HandModel::finalize() {
  if (finalized_) return;
  system_.realizeTopology();
  const SimTK::State& s = system_.getDefaultState();
  SimTK::State tmp = s;
  system_.realizeModel(tmp);
  for (JointInfo& ji : joints_)
    if (ji.type != JointType::Fixed)
      ji.q_index = matter_.getMobilizedBody(ji.mobod).getFirstQIndex(tmp);
  finalized_ = true;
}

SimTK::State HandModel::makeState() const {
  if (!finalized_) throw ModelError(desc_.source + ": HandModel::makeState() before finalize()");
  SimTK::State state = system_.getDefaultState();
  setActuatedQ(*this, state, SimTK::Vector(numActuated(), 0.0));
  setActuatedU(*this, state, SimTK::Vector(numActuated(), 0.0));
  system_.realize(state, SimTK::Stage::Position);
  return state;
}

int HandModel::jointIndex(const std::string& name) const {
  for (size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == name) return static_cast<int>(i);
  throw ModelError(desc_.source + ": no joint named '" + name + "'");
}

const SimTK::Constraint::CoordinateCoupler& HandModel::coupler(int joint) const {
  auto it = coupler_of_joint_.find(joint);
  if (it == coupler_of_joint_.end())
    throw ModelError(desc_.source + ": joint " +
                     (joint >= 0 && joint < static_cast<int>(joints_.size()) ? "'" + joints_[joint].name + "'"
                                                                            : std::to_string(joint)) +
                     " has no coupler (not a coupled <mimic> joint, or enforce_mimic = false)");
  return couplers_[it->second];
}

int HandModel::couplerJoint(int k) const {
  for (const auto& [joint, index] : coupler_of_joint_)
    if (index == k) return joint;
  throw ModelError(desc_.source + ": no coupler " + std::to_string(k) + " (the model has " +
                   std::to_string(couplers_.size()) + ")");
}

const LinkInfo& HandModel::link(const std::string& name) const {
  for (const auto& l : links_)
    if (l.name == name) return l;
  throw ModelError(desc_.source + ": no link named '" + name + "'");
}

SimTK::Matrix HandModel::couplingMatrix() const {
  const int nu = matter_.getNumMobilities();
  SimTK::Matrix S(nu, numActuated(), 0.0);
  for (const JointInfo& ji : joints_) {
    if (ji.type == JointType::Fixed) continue;
    if (ji.actuated_index >= 0) S(ji.q_index, ji.actuated_index) = 1;
    else if (ji.coupled) S(ji.q_index, joints_[ji.leader].actuated_index) = ji.multiplier;
  }
  return S;
}

SimTK::Vector HandModel::couplingOffset() const {
  SimTK::Vector c(matter_.getNumMobilities(), 0.0);
  for (const JointInfo& ji : joints_)
    if (ji.coupled) c[ji.q_index] = ji.offset;
  return c;
}

double HandModel::totalMass() const {
  double m = 0;
  for (const auto& l : links_) m += l.mass_kg;
  return m;
}

std::string HandModel::summaryJson() const {
  using nlohmann::ordered_json;
  ordered_json j;
  j["name"] = desc_.name;
  j["source"] = desc_.source;
  j["root_link"] = desc_.root_link;
  int nbodies = 0;
  ordered_json bodies = ordered_json::array();
  for (const auto& l : links_) {
    bool is_body_frame = true;
    for (const auto& ji : joints_)
      if (ji.child == l.name && ji.type == JointType::Fixed) is_body_frame = false;
    ordered_json b;
    b["link"] = l.name;
    b["mass_kg"] = l.mass_kg;
    b["simbody_body"] = int(l.mobod);
    b["welded_to_parent"] = !is_body_frame;
    if (is_body_frame) ++nbodies;
    bodies.push_back(b);
  }
  ordered_json repairs = ordered_json::array();
  for (const InertiaRepair& r : desc_.inertia_repairs)
    repairs.push_back({{"link", r.link},
                       {"old_principal_moments_kg_m2", {r.old_moments_kg_m2[0], r.old_moments_kg_m2[1], r.old_moments_kg_m2[2]}},
                       {"new_principal_moments_kg_m2", {r.new_moments_kg_m2[0], r.new_moments_kg_m2[1], r.new_moments_kg_m2[2]}},
                       {"change_kg_m2", r.change_kg_m2}});
  j["inertia_repairs"] = repairs;
  j["num_bodies"] = nbodies;
  j["links"] = bodies;
  ordered_json joints = ordered_json::array();
  for (const auto& ji : joints_) {
    ordered_json o;
    o["name"] = ji.name;
    o["type"] = jointTypeName(ji.type);
    o["parent"] = ji.parent;
    o["child"] = ji.child;
    if (ji.has_limits) {
      o["lower"] = ji.lower;
      o["upper"] = ji.upper;
    }
    if (ji.effort > 0) o["effort"] = ji.effort;
    if (ji.damping > 0) o["damping"] = ji.damping;
    o["actuated_index"] = ji.actuated_index;
    if (ji.coupled) o["follows"] = joints_[ji.leader].name;
    joints.push_back(o);
  }
  j["num_joints"] = joints_.size();
  j["joints"] = joints;
  j["dofs"] = numActuated();
  ordered_json act = ordered_json::array();
  for (int a : actuated_) act.push_back(joints_[a].name);
  j["actuated"] = act;
  ordered_json cpl = ordered_json::array();
  for (const auto& ji : joints_) {
    if (!ji.coupled) continue;
    cpl.push_back({{"follower", ji.name}, {"leader", joints_[ji.leader].name},
                   {"multiplier", ji.multiplier}, {"offset", ji.offset}});
  }
  j["couplings"] = cpl;
  j["total_mass_kg"] = totalMass();
  return j.dump(2);
}

std::vector<std::vector<int>> jointsBeforeLinks(const HandModel& model) {
  // walk child -> parent up to the root
  const HandDescription& d = model.description();
  std::vector<std::vector<int>> path(model.links().size());
  for (size_t l = 0; l < model.links().size(); ++l) {
    std::string link = model.links()[l].name;
    for (;;) {
      int jp = -1;
      for (size_t k = 0; k < d.joints.size(); ++k)
        if (d.joints[k].child == link) jp = static_cast<int>(k);
      if (jp < 0) break;
      if (model.joints()[jp].type != JointType::Fixed) path[l].push_back(jp);
      link = d.joints[jp].parent;
    }
    std::reverse(path[l].begin(), path[l].end());
  }
  return path;
}

SimTK::Vector getActuatedQ(const HandModel& model, const SimTK::State& state) {
  SimTK::Vector qa(model.numActuated());
  for (int a = 0; a < model.numActuated(); ++a) qa[a] = state.getQ()[model.joints()[model.actuatedJoints()[a]].q_index];
  return qa;
}

SimTK::Vector getActuatedU(const HandModel& model, const SimTK::State& state) {
  SimTK::Vector ua(model.numActuated());
  for (int a = 0; a < model.numActuated(); ++a) ua[a] = state.getU()[model.joints()[model.actuatedJoints()[a]].q_index];
  return ua;
}

void setActuatedQ(const HandModel& model, SimTK::State& state, const SimTK::Vector& qa) {
  if (qa.size() != model.numActuated())
    throw ModelError(model.description().source + ": setActuatedQ expects " +
                     std::to_string(model.numActuated()) + " values, got " + std::to_string(qa.size()));
  // q = S qa + c
  for (const JointInfo& ji : model.joints()) {
    if (ji.type == JointType::Fixed) continue;
    if (ji.actuated_index >= 0) state.updQ()[ji.q_index] = qa[ji.actuated_index];
    else if (ji.coupled)
      state.updQ()[ji.q_index] = ji.multiplier * qa[model.joints()[ji.leader].actuated_index] + ji.offset;
  }
}

void setActuatedU(const HandModel& model, SimTK::State& state, const SimTK::Vector& ua) {
  if (ua.size() != model.numActuated())
    throw ModelError(model.description().source + ": setActuatedU expects " +
                     std::to_string(model.numActuated()) + " values, got " + std::to_string(ua.size()));
  // u = S ua
  for (const JointInfo& ji : model.joints()) {
    if (ji.type == JointType::Fixed) continue;
    if (ji.actuated_index >= 0) state.updU()[ji.q_index] = ua[ji.actuated_index];
    else if (ji.coupled) state.updU()[ji.q_index] = ji.multiplier * ua[model.joints()[ji.leader].actuated_index];
  }
}

SimTK::Vec3 stationLocationInWorld(const HandModel& model, const SimTK::State& state,
                                   const std::string& link, const SimTK::Vec3& p_L) {
  const LinkInfo& li = model.link(link);
  return model.matter().getMobilizedBody(li.mobod).findStationLocationInGround(state, li.X_BL * p_L);
}

}  // namespace handsim
