#include "contact/contact_force.h"

#include "contact/broad_phase.h"

#include <algorithm>
#include <map>
#include <tuple>
#include <cmath>
#include <set>
#include <stdexcept>
#include <utility>

namespace handsim {

struct ResolvedPoint {
  ContactPointSpec spec;
  SimTK::MobilizedBodyIndex mobod;
  SimTK::Vec3 p_BC;  ///< sphere centre (station) in the body frame
};

// The contact points of one body, bounded by one sphere: |p_C − p_B| + r_C <= radius_m.
struct PointGroup {
  SimTK::MobilizedBodyIndex mobod;
  SimTK::Vec3 p_B{0};   ///< centre, body frame
  double radius_m = 0;
  int body_group = -1;  ///< a cell's group of its whole body (Data::body_groups)
};

// A link's collision solid for hand-hand contact, and the points that may touch it.
struct HandSolid {
  PlacedObject placed;            ///< mobod = the link's body, X_BO = X_BL
  ObjectBound bound;
  std::string link;
  std::vector<char> allowed;      ///< per point: far enough in the tree and not excluded
  std::vector<int> points;        ///< the allowed points
  std::vector<int> body_groups;   ///< the body groups holding an allowed point
};

struct ContactModel::Data {
  const HandModel* model = nullptr;
  std::vector<PlacedObject> objects;
  std::vector<ObjectBound> bounds;        ///< per object (contact/broad_phase.h)
  std::vector<PointGroup> body_groups;    ///< the points of each body
  std::vector<PointGroup> groups;         ///< the points of each (body, cell)
  std::vector<int> group_of_point;        ///< per point: its (body, cell) group
  std::vector<std::vector<int>> cells_of_body;   ///< per body group: its cell groups
  std::vector<std::vector<int>> points_of_cell;  ///< per cell group: its points
  std::vector<HandSolid> hand_solids;     ///< hand-hand contact (options.hand_hand)
  std::vector<ContactPointSpec> point_specs;
  std::vector<ResolvedPoint> points;
  ContactOptions options;
  const SimTK::GeneralForceSubsystem* forces = nullptr;
  mutable SimTK::ZIndex z_dissipated;         ///< set in realizeTopology when tracked
  mutable SimTK::ZIndex z_pulling;            ///< set in realizeTopology when the law can pull
  mutable SimTK::DiscreteVariableIndex modes; ///< per-pair ContactMode, set in realizeTopology
};

enum ContactMode : int { kAuto = 0, kOn = 1, kOff = 2 };

namespace {

// Geometry of one pair at Position stage.
struct PairGeometry {
  double signed_distance_m = 0;
  SimTK::UnitVec3 n_W;
  SimTK::Vec3 p_WContact{0};
};

// Objects are indexed in Data::objects order; a pair (point i, object k) is i·K + k.
PairGeometry pairGeometry(const ContactModel::Data& d, const SimTK::State& state, const ResolvedPoint& pt,
                          const PlacedObject& obj, const ObjectBound& bound, const double* part_floors = nullptr) {
  const SimTK::SimbodyMatterSubsystem& matter = d.model->matter();
  const SimTK::Vec3 p_WC = matter.getMobilizedBody(pt.mobod).findStationLocationInGround(state, pt.p_BC);
  const SimTK::Transform X_WO = matter.getMobilizedBody(obj.mobod).getBodyTransform(state) * obj.X_BO;
  const SurfaceQuery q = d.options.broad_phase ? surfaceQueryPruned(obj.spec, bound, ~X_WO * p_WC, part_floors)
                                               : surfaceQuery(obj.spec, ~X_WO * p_WC);
  PairGeometry g;
  // d = sd(centre) - r
  g.signed_distance_m = q.signed_distance_m - pt.spec.radius_m;
  g.n_W = X_WO.R() * q.n_O;
  // deepest point of the hand sphere: C - r n
  g.p_WContact = p_WC - pt.spec.radius_m * SimTK::Vec3(g.n_W);
  return g;
}

// Pairs farther apart than this by their bound report the bound as their switching
// function (positive, so no root), the others their signed distance: a pair cannot go from
// beyond the margin to contact within one integrator step at a hand's speeds, so every
// root's bracket holds exact values at both ends, as without the broad phase.
constexpr double kEventExactMargin_m = 0.01;

// Per (group, object), a lower bound of every pair's signed distance (sphere surface to
// object) in the group: s(p_C) − r_C >= lb(p_B) − radius (the bound is 1-Lipschitz); −∞
// with the broad phase off. Index g·K + k.
// The bounds of one evaluation: per (group, object) lb[g·K + k]; for a union, per part a
// floor of the point's own part bound, floors[(g·K + k)·P + part] (P the most parts).
struct GroupBounds {
  std::vector<double> lb, floors;
  size_t max_parts = 0;
  const double* partFloors(size_t g, size_t k, size_t K) const {
    return max_parts ? floors.data() + (g * K + k) * max_parts : nullptr;
  }
};

GroupBounds groupLowerBounds(const ContactModel::Data& d, const SimTK::State& state) {
  const size_t K = d.objects.size();
  GroupBounds out;
  out.lb.assign(d.groups.size() * K, -INFINITY);
  if (!d.options.broad_phase) return out;
  for (const ObjectBound& b : d.bounds) out.max_parts = std::max(out.max_parts, b.parts.size());
  out.floors.assign(d.groups.size() * K * out.max_parts, -INFINITY);
  const SimTK::SimbodyMatterSubsystem& matter = d.model->matter();
  std::vector<SimTK::Transform> X_OW(K);
  for (size_t k = 0; k < K; ++k)
    X_OW[k] = ~(matter.getMobilizedBody(d.objects[k].mobod).getBodyTransform(state) * d.objects[k].X_BO);
  auto centre_O = [&](const PointGroup& g, size_t k) {
    return X_OW[k] * matter.getMobilizedBody(g.mobod).findStationLocationInGround(state, g.p_B);
  };
  // a body beyond the event margin bounds all its cells; otherwise each cell is bounded,
  // a union part by part (the parts' bounds at the centre less the radius: the floors)
  std::vector<double> body_lb(d.body_groups.size() * K);
  for (size_t b = 0; b < d.body_groups.size(); ++b)
    for (size_t k = 0; k < K; ++k)
      body_lb[b * K + k] = objectLowerBound(d.bounds[k], centre_O(d.body_groups[b], k)) - d.body_groups[b].radius_m;
  for (size_t g = 0; g < d.groups.size(); ++g)
    for (size_t k = 0; k < K; ++k) {
      const double whole = body_lb[static_cast<size_t>(d.groups[g].body_group) * K + k];
      if (whole > kEventExactMargin_m) {
        out.lb[g * K + k] = whole;
        continue;
      }
      const SimTK::Vec3 p_O = centre_O(d.groups[g], k);
      const ObjectBound& ob = d.bounds[k];
      double cell = ob.parts.empty() ? lowerBound(ob.whole, p_O) - d.groups[g].radius_m : INFINITY;
      double* floors = out.floors.data() + (g * K + k) * out.max_parts;
      for (size_t part = 0; part < ob.parts.size(); ++part)
        cell = std::min(cell, floors[part] = lowerBound(ob.parts[part], p_O) - d.groups[g].radius_m);
      out.lb[g * K + k] = std::max(whole, cell);
    }
  return out;
}

// The lower bound of pair (point i, object k), and its union part floors.
double pairLowerBound(const ContactModel::Data& d, const GroupBounds& gb, size_t point, size_t k) {
  return gb.lb[static_cast<size_t>(d.group_of_point[point]) * d.objects.size() + k];
}
const double* pairFloors(const ContactModel::Data& d, const GroupBounds& gb, size_t point, size_t k) {
  return gb.partFloors(static_cast<size_t>(d.group_of_point[point]), k, d.objects.size());
}

struct PairForce {
  PairGeometry geom;
  double delta_dot = 0;
  double Fn = 0;
  SimTK::Vec3 F_t_W{0};
  SimTK::Vec3 v_t_W{0};
  double dissipated_power_W = 0;
};

using ModeVector = std::vector<int>;

const ModeVector& modes(const ContactModel::Data& d, const SimTK::State& state) {
  return SimTK::Value<ModeVector>::downcast(d.forces->getDiscreteVariable(state, d.modes)).get();
}

ModeVector& updModes(const ContactModel::Data& d, SimTK::State& state) {
  return SimTK::Value<ModeVector>::updDowncast(d.forces->updDiscreteVariable(state, d.modes)).upd();
}

// λ of eq. 12: from the sign of δ (Auto) or latched by the event hooks.
bool inContact(int mode, double delta) { return mode == kAuto ? delta > 0 : mode == kOn; }

// hand_hand: the pair's μ is its material's (a point's own μ is for the objects).
PairForce pairForce(const ContactModel::Data& d, const SimTK::State& state, const ResolvedPoint& pt,
                    const PlacedObject& obj, const ObjectBound& bound, int mode, const double* part_floors = nullptr,
                    bool hand_hand = false) {
  PairForce f;
  f.geom = pairGeometry(d, state, pt, obj, bound, part_floors);
  const double delta = -f.geom.signed_distance_m;
  const SimTK::SimbodyMatterSubsystem& matter = d.model->matter();
  const SimTK::MobilizedBody& hand = matter.getMobilizedBody(pt.mobod);
  const SimTK::MobilizedBody& body = matter.getMobilizedBody(obj.mobod);
  // v_rel = v_hand(P) - v_obj(P) at the contact point P
  const SimTK::Vec3 v_rel = hand.findStationVelocityInGround(state, hand.findStationAtGroundPoint(state, f.geom.p_WContact)) -
                            body.findStationVelocityInGround(state, body.findStationAtGroundPoint(state, f.geom.p_WContact));
  const SimTK::Vec3 n = f.geom.n_W;
  // δ̇ = -n · v_rel
  f.delta_dot = -SimTK::dot(n, v_rel);
  if (!inContact(mode, delta)) return f;
  const ContactMaterial& m = obj.spec.material;
  f.Fn = normalForceInContact(d.options.law, m.stiffness_N_per_m, m.damping_N_s_per_m, delta, f.delta_dot);
  // v_t = v_rel - (n · v_rel) n
  f.v_t_W = v_rel - SimTK::dot(n, v_rel) * n;
  if (d.options.friction)
    f.F_t_W = regularizedCoulombFriction(pt.spec.mu_static >= 0 && !hand_hand ? pt.spec.mu_static : m.mu_static,
                                         pt.spec.mu_dynamic >= 0 && !hand_hand ? pt.spec.mu_dynamic : m.mu_dynamic, f.Fn, f.v_t_W,
                                         d.options.friction_transition_velocity_m_per_s);
  // P_diss = (Fn - F_el) δ̇ - F_t · v_t
  const double F_el = d.options.law.kind == NormalForceLawKind::LinearSpringDamper
                         ? m.stiffness_N_per_m * delta
                         : elasticNormalForce(d.options.law, m.stiffness_N_per_m, delta);
  f.dissipated_power_W = (f.Fn - F_el) * f.delta_dot - SimTK::dot(f.F_t_W, f.v_t_W);
  return f;
}

// Calls f(point, solid, part_floors) for every hand-hand pair not proved apart, solid by
// solid, in point order (the brute force's order, so sums are the same bits): with the
// broad phase, a body group or a cell whose bound (the solid's bound at its centre less its
// radius) is positive is skipped, as for the objects; without it every allowed pair.
template <class F>
void forEachNearHandHandPair(const ContactModel::Data& d, const SimTK::State& state, F&& f) {
  const SimTK::SimbodyMatterSubsystem& matter = d.model->matter();
  std::vector<double> floors;                 // per near cell, the solid's part floors
  std::vector<std::pair<int, size_t>> near;   // (point, its cell's slot in floors)
  for (const HandSolid& solid : d.hand_solids) {
    if (!d.options.broad_phase) {
      for (int i : solid.points) f(static_cast<size_t>(i), solid, nullptr);
      continue;
    }
    const SimTK::Transform X_OW = ~(matter.getMobilizedBody(solid.placed.mobod).getBodyTransform(state) * solid.placed.X_BO);
    auto centre_O = [&](const PointGroup& g) { return X_OW * matter.getMobilizedBody(g.mobod).findStationLocationInGround(state, g.p_B); };
    const size_t P = solid.bound.parts.size();
    floors.clear();
    near.clear();
    for (int b : solid.body_groups) {
      const PointGroup& body = d.body_groups[static_cast<size_t>(b)];
      if (objectLowerBound(solid.bound, centre_O(body)) - body.radius_m > 0) continue;
      for (int g : d.cells_of_body[static_cast<size_t>(b)]) {
        const PointGroup& cell = d.groups[static_cast<size_t>(g)];
        const SimTK::Vec3 p_O = centre_O(cell);
        const size_t slot = floors.size();
        double lb = INFINITY;
        for (size_t part = 0; part < P; ++part) {
          floors.push_back(lowerBound(solid.bound.parts[part], p_O) - cell.radius_m);
          lb = std::min(lb, floors.back());
        }
        if (lb > 0) {
          floors.resize(slot);
          continue;
        }
        for (int i : d.points_of_cell[static_cast<size_t>(g)])
          if (solid.allowed[static_cast<size_t>(i)]) near.emplace_back(i, slot);
      }
    }
    std::sort(near.begin(), near.end());
    for (const auto& [i, slot] : near) f(static_cast<size_t>(i), solid, floors.data() + slot);
  }
}

// A hand-hand pair's force (λ from the sign of δ: these pairs are not latched).
PairForce handHandForce(const ContactModel::Data& d, const SimTK::State& state, size_t point, const HandSolid& solid,
                        const double* floors) {
  return pairForce(d, state, d.points[point], solid.placed, solid.bound, kAuto, floors, true);
}

// The report of one pair from its force.
ContactReport reportOf(const PairForce& f, const std::string& point, const std::string& object, bool active) {
  ContactReport r;
  r.point = point;
  r.object = object;
  r.active = active;
  r.penetration_m = -f.geom.signed_distance_m;
  r.penetration_rate_m_per_s = f.delta_dot;
  r.normal_force_N = f.Fn;
  r.tangential_force_W = f.F_t_W;
  // F_hand = Fn n + F_t
  r.F_Hand_W = f.Fn * SimTK::Vec3(f.geom.n_W) + f.F_t_W;
  r.p_WContact = f.geom.p_WContact;
  r.n_W = SimTK::Vec3(f.geom.n_W);
  return r;
}

// Every pair's force as body forces: F_hand = Fn n + F_t on the hand at the
// contact point P and, with the objects, -F_hand on a free object at P.
// Returns the dissipated power and Σ min(Fn, 0).
std::pair<double, double> applyPairForces(const ContactModel::Data& d, const SimTK::State& state, bool on_objects,
                                          SimTK::Vector_<SimTK::SpatialVec>& bodyForces) {
  const SimTK::SimbodyMatterSubsystem& matter = d.model->matter();
  double power = 0, pull_N = 0;
  const ModeVector& mode = modes(d, state);
  const GroupBounds lb = groupLowerBounds(d, state);
  int pair = 0;
  for (size_t i = 0; i < d.points.size(); ++i) {
    const ResolvedPoint& pt = d.points[i];
    for (size_t k = 0; k < d.objects.size(); ++k) {
      const PlacedObject& obj = d.objects[k];
      // a pair apart by its bound has no force (unless latched on): skip it
      if (mode[pair] != kOn && pairLowerBound(d, lb, i, k) > 0) {
        ++pair;
        continue;
      }
      const PairForce f = pairForce(d, state, pt, obj, d.bounds[k], mode[pair++], pairFloors(d, lb, i, k));
      power += f.dissipated_power_W;
      pull_N += std::min(f.Fn, 0.0);
      if (f.Fn == 0 && f.F_t_W == SimTK::Vec3(0)) continue;
      const SimTK::Vec3 F_W = f.Fn * SimTK::Vec3(f.geom.n_W) + f.F_t_W;
      const SimTK::MobilizedBody& hand = matter.getMobilizedBody(pt.mobod);
      hand.applyForceToBodyPoint(state, hand.findStationAtGroundPoint(state, f.geom.p_WContact), F_W, bodyForces);
      if (on_objects && obj.mobod != SimTK::GroundIndex) {
        const SimTK::MobilizedBody& body = matter.getMobilizedBody(obj.mobod);
        body.applyForceToBodyPoint(state, body.findStationAtGroundPoint(state, f.geom.p_WContact), -F_W, bodyForces);
      }
    }
  }
  // hand-hand: F on the point's link, −F on the solid's, both always (both are the hand)
  forEachNearHandHandPair(d, state, [&](size_t i, const HandSolid& solid, const double* floors) {
    const PairForce f = handHandForce(d, state, i, solid, floors);
    power += f.dissipated_power_W;
    pull_N += std::min(f.Fn, 0.0);
    if (f.Fn == 0 && f.F_t_W == SimTK::Vec3(0)) return;
    const SimTK::Vec3 F_W = f.Fn * SimTK::Vec3(f.geom.n_W) + f.F_t_W;
    for (const auto& [mobod, sign] : {std::pair{d.points[i].mobod, 1.0}, std::pair{solid.placed.mobod, -1.0}}) {
      const SimTK::MobilizedBody& body = matter.getMobilizedBody(mobod);
      body.applyForceToBodyPoint(state, body.findStationAtGroundPoint(state, f.geom.p_WContact), sign * F_W, bodyForces);
    }
  });
  return {power, pull_N};
}

class ContactForceImpl : public SimTK::Force::Custom::Implementation {
 public:
  ContactForceImpl(std::shared_ptr<const ContactModel::Data> data, const SimTK::GeneralForceSubsystem& forces)
      : data_(std::move(data)), forces_(forces) {}

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    const ContactModel::Data& d = *data_;
    const auto [power, pull_N] = applyPairForces(d, state, true, bodyForces);
    // ż = P_diss
    if (d.z_dissipated.isValid()) forces_.updZDot(state)[d.z_dissipated] = power;
    // ż = Σ min(Fn, 0)
    if (d.z_pulling.isValid()) forces_.updZDot(state)[d.z_pulling] = pull_N;
  }

  SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override {
    const ContactModel::Data& d = *data_;
    double energy = 0;
    const GroupBounds lb = groupLowerBounds(d, state);
    for (size_t i = 0; i < d.points.size(); ++i)
      for (size_t k = 0; k < d.objects.size(); ++k)
        // apart by its bound: no elastic energy
        if (!(pairLowerBound(d, lb, i, k) > 0))
          energy += elasticEnergy(d.options.law, d.objects[k].spec.material.stiffness_N_per_m,
                                  -pairGeometry(d, state, d.points[i], d.objects[k], d.bounds[k], pairFloors(d, lb, i, k)).signed_distance_m);
    forEachNearHandHandPair(d, state, [&](size_t i, const HandSolid& solid, const double* floors) {
      energy += elasticEnergy(d.options.law, solid.placed.spec.material.stiffness_N_per_m,
                              -pairGeometry(d, state, d.points[i], solid.placed, solid.bound, floors).signed_distance_m);
    });
    return energy;
  }

  void realizeTopology(SimTK::State& state) const override {
    const int npairs = static_cast<int>(data_->points.size() * data_->objects.size());
    data_->modes = forces_.allocateDiscreteVariable(state, SimTK::Stage::Dynamics,
                                                    new SimTK::Value<ModeVector>(ModeVector(npairs, kAuto)));
    if (data_->options.track_dissipated_energy)
      data_->z_dissipated = forces_.allocateZ(state, SimTK::Vector(1, 0.0));
    const NormalForceLaw& law = data_->options.law;
    if (law.kind == NormalForceLawKind::LinearSpringDamper && !law.clamp_nonnegative)
      data_->z_pulling = forces_.allocateZ(state, SimTK::Vector(1, 0.0));
  }

 private:
  std::shared_ptr<const ContactModel::Data> data_;
  const SimTK::GeneralForceSubsystem& forces_;
};

}  // namespace

namespace {

// Groups of points: one per body and cell of this side (body frame), so a large link (a
// palm) is bounded by several small spheres, not one that always reaches the object.
constexpr double kGroupCell_m = 0.02;

// The points grouped by (body, cell of side cell_m; infinite: the whole body): centre the
// mean of their stations, radius the farthest sphere surface from it (rounded up).
std::vector<PointGroup> groupPoints(const std::vector<ResolvedPoint>& points, double cell_m, std::vector<int>& group_of_point) {
  std::vector<PointGroup> groups;
  std::vector<std::vector<size_t>> members;
  std::map<std::tuple<int, long, long, long>, size_t> group_of_cell;
  group_of_point.clear();
  for (size_t i = 0; i < points.size(); ++i) {
    const SimTK::Vec3& p = points[i].p_BC;
    auto cell = [&](int a) { return std::isfinite(cell_m) ? std::lround(std::floor(p[a] / cell_m)) : 0L; };
    const auto key = std::make_tuple(static_cast<int>(points[i].mobod), cell(0), cell(1), cell(2));
    const auto [it, fresh] = group_of_cell.emplace(key, groups.size());
    if (fresh) {
      groups.push_back({points[i].mobod, SimTK::Vec3(0), 0, -1});
      members.emplace_back();
    }
    members[it->second].push_back(i);
    group_of_point.push_back(static_cast<int>(it->second));
  }
  for (size_t g = 0; g < groups.size(); ++g) {
    SimTK::Vec3 c(0);
    for (size_t i : members[g]) c += points[i].p_BC;
    c /= static_cast<double>(members[g].size());
    double r = 0;
    for (size_t i : members[g]) r = std::max(r, (points[i].p_BC - c).norm() + points[i].spec.radius_m);
    groups[g].p_B = c;
    groups[g].radius_m = r * (1 + 1e-9) + 1e-12;  // rounded up: a bound
  }
  return groups;
}

// Data::body_groups, Data::groups (cells) and each cell's body group.
void groupPoints(ContactModel::Data& d) {
  std::vector<int> body_of_point;
  d.body_groups = groupPoints(d.points, INFINITY, body_of_point);
  d.groups = groupPoints(d.points, kGroupCell_m, d.group_of_point);
  for (size_t i = 0; i < d.points.size(); ++i) d.groups[static_cast<size_t>(d.group_of_point[i])].body_group = body_of_point[i];
  d.cells_of_body.assign(d.body_groups.size(), {});
  for (size_t g = 0; g < d.groups.size(); ++g) d.cells_of_body[static_cast<size_t>(d.groups[g].body_group)].push_back(static_cast<int>(g));
  d.points_of_cell.assign(d.groups.size(), {});
  for (size_t i = 0; i < d.points.size(); ++i) d.points_of_cell[static_cast<size_t>(d.group_of_point[i])].push_back(static_cast<int>(i));
}

// Data::hand_solids: every link with collision shapes, with the points that may touch it.
void addHandSolids(const HandModel& model, ContactModel::Data& d) {
  const HandHandOptions& o = d.options.hand_hand;
  if (o.min_joints_apart < 1)
    throw std::invalid_argument("hand-hand contact: min_joints_apart must be >= 1, got " + std::to_string(o.min_joints_apart));
  for (const auto& [a, b] : o.excluded)
    for (const std::string& l : {a, b})
      if (model.description().findLink(l) < 0)
        throw std::invalid_argument("hand-hand contact: excluded pair (" + a + ", " + b + "): no link '" + l + "' in " +
                                    model.description().source);
  std::vector<int> body_of_point;
  groupPoints(d.points, INFINITY, body_of_point);
  for (const LinkSpec& l : model.description().links) {
    if (l.collisions.empty()) continue;
    HandSolid solid;
    solid.link = l.name;
    solid.placed.spec = linkCollisionSolid(model.description(), l.name, o.material);
    validateObject(solid.placed.spec);
    const LinkInfo& info = model.link(l.name);
    solid.placed.mobod = info.mobod;
    solid.placed.X_BO = info.X_BL;
    solid.bound = objectBound(solid.placed.spec);
    solid.allowed.assign(d.points.size(), 0);
    std::set<int> bodies;
    for (size_t i = 0; i < d.points.size(); ++i) {
      const ResolvedPoint& pt = d.points[i];
      if (mobilizersBetween(model.matter(), pt.mobod, info.mobod) < o.min_joints_apart ||
          handHandExcluded(o, pt.spec.link, l.name))
        continue;
      solid.allowed[i] = 1;
      solid.points.push_back(static_cast<int>(i));
      bodies.insert(body_of_point[i]);
    }
    solid.body_groups.assign(bodies.begin(), bodies.end());
    if (!solid.points.empty()) d.hand_solids.push_back(std::move(solid));
  }
}

}  // namespace

ContactModel::ContactModel(HandModel& model, const std::vector<ContactObjectSpec>& objects,
                           const std::vector<ContactPointSpec>& points, const ContactOptions& options)
    : data_(std::make_shared<Data>()) {
  if (model.finalized()) throw std::invalid_argument("ContactModel: HandModel already finalized");
  validateLaw(options.law);
  if (!(options.friction_transition_velocity_m_per_s > 0))
    throw std::invalid_argument("contact options: friction_transition_velocity_m_per_s must be > 0");
  if (!(options.initial_penetration_tolerance_m >= 0))
    throw std::invalid_argument("contact options: initial_penetration_tolerance_m must be >= 0");
  data_->model = &model;
  data_->forces = &model.forces();
  data_->options = options;
  std::set<std::string> names;
  for (const ContactObjectSpec& o : objects) {
    validateObject(o);
    if (!names.insert(o.name).second)
      throw std::invalid_argument("contact object '" + o.name + "': duplicate name");
  }
  names.clear();
  for (const ContactPointSpec& p : points) {
    if (p.name.empty()) throw std::invalid_argument("contact point on link '" + p.link + "': name must not be empty");
    if (!names.insert(p.name).second)
      throw std::invalid_argument("contact point '" + p.name + "': duplicate name");
    if (!(p.radius_m >= 0))
      throw std::invalid_argument("contact point '" + p.name + "': radius_m must be >= 0, got " +
                                  std::to_string(p.radius_m));
    if (!std::isfinite(p.mu_static) || !std::isfinite(p.mu_dynamic) ||
        (p.mu_static >= 0 && p.mu_dynamic >= 0 && p.mu_static < p.mu_dynamic) ||
        ((p.mu_static >= 0) != (p.mu_dynamic >= 0)))
      throw std::invalid_argument("contact point '" + p.name +
                                  "': mu_static and mu_dynamic must both be >= 0 (mu_static >= mu_dynamic) or "
                                  "both < 0 (the object's material)");
    const LinkInfo& link = model.link(p.link);
    ResolvedPoint rp;
    rp.spec = p;
    rp.mobod = link.mobod;
    // p_BC = X_BL p_L
    rp.p_BC = link.X_BL * p.p_L;
    data_->points.push_back(rp);
    data_->point_specs.push_back(p);
  }
  for (const ContactObjectSpec& o : objects) data_->objects.push_back(placeObject(model, o));
  for (const ContactObjectSpec& o : objects) data_->bounds.push_back(objectBound(o));
  groupPoints(*data_);
  if (options.hand_hand.enabled) addHandSolids(model, *data_);
  SimTK::Force::Custom(model.forces(), new ContactForceImpl(data_, model.forces()));
}

int ContactModel::numPairs() const { return numPoints() * numObjects(); }
int ContactModel::numObjects() const { return static_cast<int>(data_->objects.size()); }
int ContactModel::numPoints() const { return static_cast<int>(data_->points.size()); }
const std::vector<PlacedObject>& ContactModel::objects() const { return data_->objects; }
const std::vector<ContactPointSpec>& ContactModel::points() const { return data_->point_specs; }

std::vector<double> ContactModel::signedDistances(const SimTK::State& state) const {
  std::vector<double> out;
  out.reserve(numPairs());
  for (const ResolvedPoint& pt : data_->points)
    for (size_t k = 0; k < data_->objects.size(); ++k)
      out.push_back(pairGeometry(*data_, state, pt, data_->objects[k], data_->bounds[k]).signed_distance_m);
  return out;
}

std::vector<ContactReport> ContactModel::report(const SimTK::State& state) const {
  std::vector<ContactReport> out;
  out.reserve(numPairs());
  const ModeVector& mode = modes(*data_, state);
  int pair = 0;
  for (const ResolvedPoint& pt : data_->points) {
    for (size_t k = 0; k < data_->objects.size(); ++k) {
      const PlacedObject& obj = data_->objects[k];
      const int m = mode[pair++];
      const PairForce f = pairForce(*data_, state, pt, obj, data_->bounds[k], m);
      out.push_back(reportOf(f, pt.spec.name, obj.spec.name, inContact(m, -f.geom.signed_distance_m)));
    }
  }
  return out;
}

std::vector<ContactReport> ContactModel::handHandReport(const SimTK::State& state) const {
  std::vector<ContactReport> out;
  forEachNearHandHandPair(*data_, state, [&](size_t i, const HandSolid& solid, const double* floors) {
    const PairForce f = handHandForce(*data_, state, i, solid, floors);
    if (!(f.geom.signed_distance_m < 0)) return;
    out.push_back(reportOf(f, data_->points[i].spec.name, solid.placed.spec.name, true));
  });
  return out;
}

int ContactModel::numHandHandPairs() const {
  size_t n = 0;
  for (const HandSolid& s : data_->hand_solids) n += s.points.size();
  return static_cast<int>(n);
}

std::vector<double> ContactModel::normalForces(const SimTK::State& state) const {
  std::vector<double> out;
  out.reserve(numPairs());
  const ModeVector& mode = modes(*data_, state);
  const GroupBounds lb = groupLowerBounds(*data_, state);
  int pair = 0;
  for (size_t i = 0; i < data_->points.size(); ++i)
    for (size_t k = 0; k < data_->objects.size(); ++k, ++pair)
      out.push_back(mode[pair] != kOn && pairLowerBound(*data_, lb, i, k) > 0
                        ? 0.0
                        : pairForce(*data_, state, data_->points[i], data_->objects[k], data_->bounds[k], mode[pair], pairFloors(*data_, lb, i, k)).Fn);
  return out;
}

void ContactModel::checkInitialState(const SimTK::State& state) const {
  const std::vector<double> d = signedDistances(state);
  for (int i = 0; i < numPairs(); ++i) {
    if (-d[i] > data_->options.initial_penetration_tolerance_m) {
      const ResolvedPoint& pt = data_->points[i / numObjects()];
      const PlacedObject& obj = data_->objects[i % numObjects()];
      throw std::invalid_argument("contact object '" + obj.spec.name + "' starts inside the hand: contact point '" +
                                  pt.spec.name + "' (link '" + pt.spec.link + "') penetrates " +
                                  std::to_string(-d[i]) + " m at t0 (tolerance " +
                                  std::to_string(data_->options.initial_penetration_tolerance_m) + " m)");
    }
  }
  forEachNearHandHandPair(*data_, state, [&](size_t i, const HandSolid& solid, const double* floors) {
    const double depth_m = -pairGeometry(*data_, state, data_->points[i], solid.placed, solid.bound, floors).signed_distance_m;
    if (depth_m > data_->options.initial_penetration_tolerance_m)
      throw std::invalid_argument("hand-hand contact: contact point '" + data_->points[i].spec.name + "' (link '" +
                                  data_->points[i].spec.link + "') penetrates link '" + solid.link + "' by " +
                                  std::to_string(depth_m) + " m at t0 (tolerance " +
                                  std::to_string(data_->options.initial_penetration_tolerance_m) +
                                  " m): start the links apart or exclude the pair (contact_model.hand_hand.exclude)");
  });
}

double ContactModel::dissipatedEnergy(const SimTK::State& state) const {
  if (!data_->z_dissipated.isValid()) return 0;
  return data_->model->forces().getZ(state)[data_->z_dissipated];
}

SimTK::Vector ContactModel::handGeneralizedForces(const SimTK::State& state) const {
  const SimTK::SimbodyMatterSubsystem& matter = data_->model->matter();
  SimTK::Vector_<SimTK::SpatialVec> F_GB(matter.getNumBodies(), SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
  applyPairForces(*data_, state, false, F_GB);
  // f = Jᵀ F (Simbody's system Jacobian transpose over the body forces)
  SimTK::Vector f;
  matter.multiplyBySystemJacobianTranspose(state, F_GB, f);
  return f;
}

double ContactModel::pullingImpulse(const SimTK::State& state) const {
  if (!data_->z_pulling.isValid()) return 0;
  return data_->model->forces().getZ(state)[data_->z_pulling];
}

double ContactModel::elasticEnergy(const SimTK::State& state) const {
  double energy = 0;
  const std::vector<double> d = signedDistances(state);
  for (int i = 0; i < numPairs(); ++i)
    energy += handsim::elasticEnergy(data_->options.law,
                                     data_->objects[i % numObjects()].spec.material.stiffness_N_per_m, -d[i]);
  return energy;
}

namespace {

// g_i: every pair's signed distance, or its bound when apart by more than the margin.
void eventValues(const ContactModel::Data& d, const SimTK::State& state, double* g) {
  const GroupBounds lb = groupLowerBounds(d, state);
  int pair = 0;
  for (size_t i = 0; i < d.points.size(); ++i)
    for (size_t k = 0; k < d.objects.size(); ++k, ++pair) {
      const double bound = pairLowerBound(d, lb, i, k);
      g[pair] = bound > kEventExactMargin_m
                    ? bound
                    : pairGeometry(d, state, d.points[i], d.objects[k], d.bounds[k], pairFloors(d, lb, i, k)).signed_distance_m;
    }
}

}  // namespace

EventFunctions ContactModel::eventFunctions() const {
  EventFunctions ev;
  ev.count = numPairs();
  std::shared_ptr<const Data> data = data_;
  ev.eval = [data](const SimTK::State& state, double* g) { eventValues(*data, state, g); };
  // latch λ from the sign of δ
  ev.on_start = [data](SimTK::State& state) {
    std::vector<double> g(data->points.size() * data->objects.size());
    eventValues(*data, state, g.data());
    ModeVector& mode = updModes(*data, state);
    for (size_t k = 0; k < g.size(); ++k) mode[k] = g[k] < 0 ? kOn : kOff;
  };
  // onset when the signed distance falls through 0, release when it rises
  ev.on_root = [data](SimTK::State& state, const int* dirs) {
    ModeVector& mode = updModes(*data, state);
    for (size_t k = 0; k < mode.size(); ++k)
      if (dirs[k] != 0) mode[k] = dirs[k] < 0 ? kOn : kOff;
  };
  ev.on_end = [data](SimTK::State& state) {
    ModeVector& mode = updModes(*data, state);
    std::fill(mode.begin(), mode.end(), static_cast<int>(kAuto));
  };
  return ev;
}

EventFunctions ContactModel::eventFunctionsWithForceMonitor(
    std::function<void(double t_s, int pair, double fn_N)> on_force) const {
  EventFunctions ev = eventFunctions();
  ev.num_monitored = numPairs();
  const ContactModel self = *this;  // shares data_
  ev.monitored = [self](const SimTK::State& s, double* v) {
    const std::vector<double> fn = self.normalForces(s);
    std::copy(fn.begin(), fn.end(), v);
  };
  ev.on_extremum = [self, on_force](const SimTK::State& s, const int* dirs) {
    const std::vector<double> fn = self.normalForces(s);
    for (size_t j = 0; j < fn.size(); ++j)
      if (dirs[j] != 0) on_force(s.getTime(), static_cast<int>(j), fn[j]);
  };
  return ev;
}

ContactPointSpec fingertipPoint(const std::string& link, double radius_m) {
  ContactPointSpec p;
  p.name = link;
  p.link = link;
  p.radius_m = radius_m;
  return p;
}

}  // namespace handsim
