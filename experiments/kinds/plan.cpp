#include "experiments/kinds/plan.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <random>
#include <tuple>

#include "contact/broad_phase.h"
#include "contact/grasp_energy.h"
#include "contact/link_contact_points.h"
#include "control/simulated_annealing.h"
#include "experiments/atomic_file.h"
#include "experiments/config_schema.h"
#include "experiments/experiment.h"
#include "experiments/kinds/common.h"
#include "experiments/object_config.h"
#include "experiments/runner.h"
#include "experiments/terminal_progress.h"
#include "experiments/stop_signal.h"
#include "model/units.h"

using nlohmann::ordered_json;

namespace handsim {

namespace {

// closing: joint step (revolute, prismatic), and the distance at which a virtual contact touches / counts as a contact
constexpr double kCloseStep_rad = 0.25 * kDeg;
constexpr double kCloseStep_m = 0.25e-3;
constexpr double kTouch_m = 0.5e-3;
// Every annealing step is a row of plan.csv (~100 bytes in memory while the plan runs):
// the bound keeps a plan's trace within a few GB.
constexpr long kMaxAnnealSteps = 20000000;
constexpr double kContact_m = 1e-3;
// legality: a link's sampled point deeper than this inside the object or another link's box is an
// interpenetration (0: any depth; the dynamics refuses a pre-grasp with a contact point inside)
constexpr double kLegalDepth_m = 0;


int linkIndex(const HandModel& model, const std::string& name) {
  for (size_t i = 0; i < model.links().size(); ++i)
    if (model.links()[i].name == name) return static_cast<int>(i);
  return -1;
}

struct EigengraspConfig {
  std::string name;
  std::map<std::string, double> direction;  ///< actuated joint -> coefficient (rad or m per unit amplitude)
  double lo = -1, hi = 1;                   ///< amplitude bounds
};

struct ExecuteConfig {
  long grasps = 0;      ///< the top-ranked planned grasps run in the dynamics (kind grasp)
  std::string config;   ///< a kind grasp config: its hand base, contact points, auto-grasp, integrator
  /// X_OtrueObelieved: where the plan believes the object, in the true object's frame
  /// (a pose-estimation error, kind pipeline): the hand is placed relative to the belief
  Vec3d pose_error_position_m{0, 0, 0}, pose_error_rpy_rad{0, 0, 0};
};

struct PlanConfig : KindConfig {
  long seed = 1, steps = 70000, restarts = 1, keep_best = 20;
  double distinct_distance = 0.2;
  double T0 = 10, c = 0.54, d = 3;
  Vec3d position_lo_m{-0.25, -0.25, -0.25}, position_hi_m{0.25, 0.25, 0.35};
  double position_jump_m = 0.15;
  std::vector<EigengraspConfig> eigengrasps;
  std::optional<double> mu;                 ///< virtual contacts' friction (default objects.0.mu)
  long cone_edges = kDefaultConeEdges;
  std::string energy = "potential_quality"; ///< potential_quality | contact
  /// the hand's approach direction (palm normal) in the hand frame H; empty: +z_H
  std::vector<double> approach_direction;
  ExecuteConfig execute;
};

Section<PlanConfig> planSection() {
  Section<ExecuteConfig> x;
  x.integer("grasps", &ExecuteConfig::grasps, 0, 0, 10000)
      .file("config", &ExecuteConfig::config, false)
      .vec3("pose_error_position_mm", &ExecuteConfig::pose_error_position_m, {0, 0, 0}, kMm)
      .vec3("pose_error_rpy_deg", &ExecuteConfig::pose_error_rpy_rad, {0, 0, 0}, kDeg);
  Section<EigengraspConfig> e;
  e.text("name", &EigengraspConfig::name)
      .numberMap("direction", &EigengraspConfig::direction)
      .num("lo", &EigengraspConfig::lo, -1)
      .num("hi", &EigengraspConfig::hi, 1);
  Section<PlanConfig> s;
  s.integer("seed", &PlanConfig::seed, 1, 0)
      .integer("steps", &PlanConfig::steps, 70000, 0, kMaxAnnealSteps)
      .integer("restarts", &PlanConfig::restarts, 1, 1, 1000)
      .integer("keep_best", &PlanConfig::keep_best, 20, 1, 10000)
      .num("distinct_distance", &PlanConfig::distinct_distance, 0.2, Check::NonNegative)
      .num("T0", &PlanConfig::T0, 10, Check::Positive)
      .num("c", &PlanConfig::c, 0.54, Check::NonNegative)
      .num("d", &PlanConfig::d, 3, Check::Positive)
      .vec3("position_lo_mm", &PlanConfig::position_lo_m, {-250, -250, -250}, kMm)
      .vec3("position_hi_mm", &PlanConfig::position_hi_m, {250, 250, 350}, kMm)
      .num("position_jump_mm", &PlanConfig::position_jump_m, 150, Check::Positive, kMm)
      .list("eigengrasps", &PlanConfig::eigengrasps, e)
      .optNum("mu", &PlanConfig::mu, Check::NonNegative)
      .integer("cone_edges", &PlanConfig::cone_edges, kDefaultConeEdges, 3, 256)
      .choice("energy", &PlanConfig::energy, "potential_quality", {"potential_quality", "contact"})
      .numbers("approach_direction", &PlanConfig::approach_direction, {}, 1, 3)
      .sub("execute", &PlanConfig::execute, x);
  return s;
}

// A point on a link's box face: surface point p_L and outward face normal n_L (link frame).
struct FacePoint {
  int link = -1;   // index into model.links()
  SimTK::Vec3 p_L{0};
  SimTK::UnitVec3 n_L{0, 0, 1};
};

// The face points of `links`: linkContactPoints' spheres on box faces and mesh
// facets, each moved out to its face along the face's outward normal n_L.
std::vector<FacePoint> facePoints(const Config& cfg, const HandDescription& desc, const HandModel& model,
                                  const std::vector<std::string>& links, const std::vector<std::string>& faces,
                                  bool skip_other_shapes) {
  LinkContactSampling sampling;
  sampling.spacing_m = cfg.contact_points.spacing_m;
  sampling.box_sphere_radius_m = cfg.contact_points.sphere_radius_m;
  sampling.box_faces = faces;
  std::vector<FacePoint> out;
  for (const std::string& l : links) {
    std::vector<ContactPointSpec> pts;
    try {
      pts = linkContactPoints(desc, l, sampling);
    } catch (const std::invalid_argument& e) {
      configFail(cfg, "contact_points", e.what());
    }
    for (const ContactPointSpec& p : pts) {
      // spheres and cylinders have no face normal
      if (p.n_L.norm() == 0) {
        if (skip_other_shapes) continue;
        configFail(cfg, "contact_points.links", "kind plan: virtual contacts need box faces or mesh facets; link '" + l +
                                                    "' has point '" + p.name + "'");
      }
      FacePoint fp;
      fp.link = linkIndex(model, l);
      fp.n_L = SimTK::UnitVec3(p.n_L);
      fp.p_L = p.p_L + p.radius_m * p.n_L;
      out.push_back(fp);
    }
  }
  return out;
}

// A link's collision box: its pose X_LG in the link frame and half edge lengths.
struct LinkBox {
  int link = -1;  // index into model.links()
  SimTK::Transform X_LG;
  SimTK::Vec3 half_m{0};
};

// Every box of the hand, and for each link the boxes its points must stay out of:
// those of links two or more moving joints away (GraspIt! lets a link overlap its
// neighbours across one joint; links welded by fixed joints count as one).
void handBoxes(const HandDescription& desc, const HandModel& model, std::vector<LinkBox>& boxes,
               std::vector<std::vector<int>>& checked_boxes) {
  const int n = static_cast<int>(model.links().size());
  // each link's parent link and the moving joints from the root to it
  std::vector<int> parent(n, -1), moving_depth(n, 0);
  for (const JointSpec& j : desc.joints) {  // parents before children
    const int c = linkIndex(model, j.child), p = linkIndex(model, j.parent);
    parent[c] = p;
    moving_depth[c] = moving_depth[p] + (j.type == JointType::Fixed ? 0 : 1);
  }
  auto movingJointsBetween = [&](int a, int b) {
    std::vector<int> up_a;  // a and its ancestors
    for (int x = a; x >= 0; x = parent[x]) up_a.push_back(x);
    int common = b;         // the deepest common ancestor
    while (std::find(up_a.begin(), up_a.end(), common) == up_a.end()) common = parent[common];
    return moving_depth[a] + moving_depth[b] - 2 * moving_depth[common];
  };
  for (const LinkSpec& l : desc.links)
    for (const CollisionShape& c : l.collisions)
      if (c.kind == CollisionShape::Kind::Box) boxes.push_back({linkIndex(model, l.name), c.X_LG, c.box_size_m / 2});
  checked_boxes.assign(n, {});
  for (int a = 0; a < n; ++a)
    for (size_t k = 0; k < boxes.size(); ++k)
      if (movingJointsBetween(a, boxes[k].link) >= 2) checked_boxes[a].push_back(static_cast<int>(k));
}

// Search state x = (tx, ty, tz, θ, φ, α, a_1 ... a_k): the hand frame H in the
// object frame O, X_OH = (R(u, α), t), u = (sin θ cos φ, sin θ sin φ, cos θ).
SimTK::Transform handPoseInObject(const std::vector<double>& x) {
  const SimTK::Vec3 u(std::sin(x[3]) * std::cos(x[4]), std::sin(x[3]) * std::sin(x[4]), std::cos(x[3]));
  return SimTK::Transform(SimTK::Rotation(x[5], SimTK::UnitVec3(u)), SimTK::Vec3(x[0], x[1], x[2]));
}

// The sampled points of one link (indices into a FacePoint list, ascending) and a sphere
// holding them in the link frame: centre c_L, radius r_m (widened by a rounding margin).
struct PointGroup {
  int link = -1;
  std::vector<int> points;
  SimTK::Vec3 c_L{0};
  double r_m = 0;
};

std::vector<PointGroup> groupByLink(const std::vector<FacePoint>& pts, int links) {
  std::vector<int> group_of(static_cast<size_t>(links), -1);
  std::vector<PointGroup> groups;
  for (size_t i = 0; i < pts.size(); ++i) {
    int& g = group_of[static_cast<size_t>(pts[i].link)];
    if (g < 0) {
      g = static_cast<int>(groups.size());
      groups.push_back({pts[i].link, {}, SimTK::Vec3(0), 0});
    }
    groups[static_cast<size_t>(g)].points.push_back(static_cast<int>(i));
  }
  for (PointGroup& g : groups) {
    SimTK::Vec3 lo(INFINITY), hi(-INFINITY);
    for (int i : g.points)
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], pts[i].p_L[a]), hi[a] = std::max(hi[a], pts[i].p_L[a]);
    g.c_L = 0.5 * (lo + hi);
    for (int i : g.points) g.r_m = std::max(g.r_m, (pts[i].p_L - g.c_L).norm());
    g.r_m = g.r_m * (1 + 1e-12) + 1e-12;
  }
  return groups;
}

// Margin of the pruning tests (m): far above the rounding of a pose applied to a point
// a metre away (~1e-15 m), far below any distance the planner compares.
constexpr double kPruneSlack_m = 1e-9;

struct PlanRun : ExperimentRun {
  const PlanConfig* pc = nullptr;
  std::unique_ptr<HandModel> plant;
  SimTK::State s0, scratch;
  ContactObjectSpec object;
  Eigen::Vector3d p_OCog{0, 0, 0};
  SimTK::Vec3 cog_O{0};
  double max_radius_m = 0, mu = 0.5;
  std::vector<FacePoint> virtual_points, legality_points;
  std::vector<PointGroup> virtual_groups, legality_groups;
  std::vector<SimTK::Transform> X_HL_cache;  // per link: X_HL at the posture of setPosture
  SimTK::Vec3 back_H{0, 0, -1};              // the pre-grasp's retreat direction: -approach
  std::vector<LinkBox> boxes;
  std::vector<std::vector<int>> checked_boxes;  // per link: the boxes its points must stay out of
  std::vector<std::vector<int>> joints_before_link;
  SimTK::Vector q_base;                 // actuated q at zero amplitude (initial.q_deg)
  std::vector<SimTK::Vector> directions;  // per eigengrasp, over the actuated joints
  SearchSpace space;
  long evaluations = 0, illegal = 0;
  const Config* cfg = nullptr;
  YAML::Node execute_tree;              // plan.execute.config as read
  bool validating = false;              // it has grasp.validate: each execution runs the success test
  SimTK::Transform X_WH_execute;        // its hand base pose
  std::vector<ContactPointSpec> execute_points;  // its contact points

  const HandModel& model() const override { return *plant; }
  SimTK::State& state() override { return s0; }
  double finalTime(const Config&) override { return s0.getTime(); }  // no dynamics: one sample
  std::vector<std::string> columns() const override { return {}; }
  void sample(const SimTK::State&, double*) override {}
  void finish(const SimTK::State* final_state, RunResults& out) override;

  // actuated q of the amplitudes x[6..], clamped into the joint limits
  SimTK::Vector posture(const std::vector<double>& x) const {
    SimTK::Vector q = q_base;
    for (size_t k = 0; k < directions.size(); ++k) q += x[6 + k] * directions[k];
    for (int a = 0; a < q.size(); ++a) {
      const JointInfo& j = plant->joints()[plant->actuatedJoints()[a]];
      q[a] = std::clamp(q[a], j.lower, j.upper);
    }
    return q;
  }
  // the points in O at posture q and pose X_OH (scratch realized to Position)
  std::vector<VirtualContact> inObject(const std::vector<FacePoint>& pts, const SimTK::Transform& X_OH) const {
    std::vector<VirtualContact> vc;
    vc.reserve(pts.size());
    for (const FacePoint& f : pts) vc.push_back(inObject(f, X_OH));
    return vc;
  }
  VirtualContact inObject(const FacePoint& f, const SimTK::Transform& X_OH) const {
    const SimTK::Transform& X_HL = X_HL_cache[static_cast<size_t>(f.link)];
    return {X_OH * (X_HL * f.p_L), SimTK::UnitVec3(X_OH.R() * (X_HL.R() * f.n_L))};
  }
  void setPosture(const SimTK::Vector& q) {
    setActuatedQ(*plant, scratch, q);
    plant->system().realize(scratch, SimTK::Stage::Position);
    // every link's pose in H, once per posture (what inObject read per point before)
    X_HL_cache.resize(plant->links().size());
    for (size_t l = 0; l < plant->links().size(); ++l) {
      const LinkInfo& li = plant->links()[l];
      X_HL_cache[l] = plant->matter().getMobilizedBody(li.mobod).getBodyTransform(scratch) * li.X_BL;
    }
  }

  // --- pruning (the same answers as the reference paths below, which test every point) ---
  // the object's convex solids' bounds: a union's parts, or the object's own
  std::vector<const SolidBound*> solids;
  mutable std::vector<double> floors_scratch;
  mutable std::vector<SimTK::Vec3> points_scratch;
  mutable std::vector<SimTK::Transform> X_HG_scratch;
  // floors[k] <= lowerBound(solid k, p) for every point p of group g (centre c_O in O)
  void groupFloors(const PointGroup& g, const SimTK::Vec3& c_O, std::vector<double>& floors) const {
    floors.resize(solids.size());
    for (size_t k = 0; k < solids.size(); ++k) floors[k] = lowerBound(*solids[k], c_O) - g.r_m * (1 + 1e-12) - kPruneSlack_m;
  }
  // false only if surfaceQuery(object, p_O).signed_distance_m > threshold for certain
  bool mayBeWithin(const SimTK::Vec3& p_O, const std::vector<double>& floors, double threshold) const {
    for (size_t k = 0; k < solids.size(); ++k)
      if (floors[k] <= threshold && lowerBound(*solids[k], p_O) <= threshold) return true;
    return false;
  }
  static bool anyAtMost(const std::vector<double>& floors, double threshold) {
    return std::any_of(floors.begin(), floors.end(), [threshold](double f) { return f <= threshold; });
  }
  // surfaceQuery(object, p_O), the same bits (a union's parts evaluated from the group's floors)
  SurfaceQuery exactQuery(const SimTK::Vec3& p_O, const std::vector<double>& floors) const {
    if (object.shape == ObjectShape::Union && object.bound && object.bound->parts.size() == floors.size())
      return surfaceQueryPruned(object, *object.bound, p_O, floors.data());
    return surfaceQuery(object, p_O);
  }
  // the points of group g in H (X_HL p_L, as inObject)
  const std::vector<SimTK::Vec3>& groupInH(const PointGroup& g, const std::vector<FacePoint>& pts) const {
    points_scratch.resize(g.points.size());
    const SimTK::Transform& X_HL = X_HL_cache[static_cast<size_t>(g.link)];
    for (size_t i = 0; i < g.points.size(); ++i) points_scratch[i] = X_HL * pts[static_cast<size_t>(g.points[i])].p_L;
    return points_scratch;
  }

  // no link point inside another link's box (farther than one moving joint) or the object.
  // moved (per link, optional): the links that moved since a posture known legal at the
  // same X_OH; pairs of two unmoved links, and unmoved links against the object, are skipped.
  bool legal(const SimTK::Transform& X_OH, const std::vector<char>* moved = nullptr) const {
    std::vector<SimTK::Transform>& X_HG = X_HG_scratch;
    X_HG.resize(boxes.size());
    for (size_t k = 0; k < boxes.size(); ++k) {
      const LinkInfo& li = plant->links()[boxes[k].link];
      X_HG[k] = plant->matter().getMobilizedBody(li.mobod).getBodyTransform(scratch) * li.X_BL * boxes[k].X_LG;
    }
    for (const PointGroup& g : legality_groups) {
      const bool g_moved = !moved || (*moved)[static_cast<size_t>(g.link)];
      const SimTK::Vec3 c_H = X_HL_cache[static_cast<size_t>(g.link)] * g.c_L;
      bool have_points = false;
      for (int k : checked_boxes[static_cast<size_t>(g.link)]) {
        if (!g_moved && !(*moved)[static_cast<size_t>(boxes[k].link)]) continue;
        // a point strictly inside has |p_G,i| < h_i - depth and |p_G - c_G| <= r
        const SimTK::Vec3 c_G = ~X_HG[k] * c_H;
        const SimTK::Vec3& h = boxes[k].half_m;
        bool may = true;
        for (int i = 0; i < 3 && may; ++i) may = std::abs(c_G[i]) < h[i] - kLegalDepth_m + g.r_m + kPruneSlack_m;
        if (!may) continue;
        if (!have_points) groupInH(g, legality_points), have_points = true;
        for (const SimTK::Vec3& p_H : points_scratch) {
          const SimTK::Vec3 p_G = ~X_HG[k] * p_H;
          if (std::abs(p_G[0]) < h[0] - kLegalDepth_m && std::abs(p_G[1]) < h[1] - kLegalDepth_m &&
              std::abs(p_G[2]) < h[2] - kLegalDepth_m)
            return false;
        }
      }
    }
    for (const PointGroup& g : legality_groups) {
      if (moved && !(*moved)[static_cast<size_t>(g.link)]) continue;
      groupFloors(g, X_OH * (X_HL_cache[static_cast<size_t>(g.link)] * g.c_L), floors_scratch);
      if (!anyAtMost(floors_scratch, -kLegalDepth_m + kPruneSlack_m)) continue;
      for (const SimTK::Vec3& p_H : groupInH(g, legality_points)) {
        const SimTK::Vec3 p_O = X_OH * p_H;
        if (mayBeWithin(p_O, floors_scratch, -kLegalDepth_m + kPruneSlack_m) &&
            exactQuery(p_O, floors_scratch).signed_distance_m < -kLegalDepth_m)
          return false;
      }
    }
    return true;
  }
  // whether a virtual contact of `groups` is within threshold_m of the object
  bool anyWithin(const std::vector<PointGroup>& groups, const SimTK::Transform& X_OH, double threshold_m) const {
    for (const PointGroup& g : groups) {
      groupFloors(g, X_OH * (X_HL_cache[static_cast<size_t>(g.link)] * g.c_L), floors_scratch);
      if (!anyAtMost(floors_scratch, threshold_m + kPruneSlack_m)) continue;
      for (int i : g.points) {
        const SimTK::Vec3 p_O = inObject(virtual_points[static_cast<size_t>(i)], X_OH).p_O;
        if (mayBeWithin(p_O, floors_scratch, threshold_m + kPruneSlack_m) &&
            exactQuery(p_O, floors_scratch).signed_distance_m <= threshold_m)
          return true;
      }
    }
    return false;
  }
  // the virtual contacts within threshold_m of the object, in virtual_points order, with their queries
  void contactsWithin(const SimTK::Transform& X_OH, double threshold_m, std::vector<int>& index,
                      std::vector<VirtualContact>& vc, std::vector<SurfaceQuery>& sq) const {
    std::vector<std::tuple<int, VirtualContact, SurfaceQuery>> found;
    for (const PointGroup& g : virtual_groups) {
      groupFloors(g, X_OH * (X_HL_cache[static_cast<size_t>(g.link)] * g.c_L), floors_scratch);
      if (!anyAtMost(floors_scratch, threshold_m + kPruneSlack_m)) continue;
      for (int i : g.points) {
        const VirtualContact v = inObject(virtual_points[static_cast<size_t>(i)], X_OH);
        if (!mayBeWithin(v.p_O, floors_scratch, threshold_m + kPruneSlack_m)) continue;
        const SurfaceQuery q = exactQuery(v.p_O, floors_scratch);
        if (q.signed_distance_m <= threshold_m) found.emplace_back(i, v, q);
      }
    }
    std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return std::get<0>(a) < std::get<0>(b); });
    index.clear(), vc.clear(), sq.clear();
    for (const auto& [i, v, q] : found) index.push_back(i), vc.push_back(v), sq.push_back(q);
  }

  // --- reference paths: every point, every box, every query (the kind before pruning) ---
  bool legalReference(const SimTK::Transform& X_OH) const {
    std::vector<SimTK::Transform> X_HG(boxes.size());
    for (size_t k = 0; k < boxes.size(); ++k) {
      const LinkInfo& li = plant->links()[boxes[k].link];
      X_HG[k] = plant->matter().getMobilizedBody(li.mobod).getBodyTransform(scratch) * li.X_BL * boxes[k].X_LG;
    }
    const std::vector<VirtualContact> in_H = inObject(legality_points, SimTK::Transform());
    for (size_t i = 0; i < in_H.size(); ++i)
      for (int k : checked_boxes[legality_points[i].link]) {
        const SimTK::Vec3 p_G = ~X_HG[k] * in_H[i].p_O;
        const SimTK::Vec3& h = boxes[k].half_m;
        if (std::abs(p_G[0]) < h[0] - kLegalDepth_m && std::abs(p_G[1]) < h[1] - kLegalDepth_m &&
            std::abs(p_G[2]) < h[2] - kLegalDepth_m)
          return false;
      }
    for (const VirtualContact& v : in_H)
      if (surfaceQueryExhaustive(object, X_OH * v.p_O).signed_distance_m < -kLegalDepth_m) return false;
    return true;
  }
  double energyReference(const std::vector<double>& x);
  double energyOf(const std::vector<double>& x);
};

PotentialQualityOptions qualityOptions(const PlanRun& run) {
  PotentialQualityOptions o;
  o.mu = run.mu;
  o.num_edges = static_cast<int>(run.pc->cone_edges);
  return o;
}

double PlanRun::energyOf(const std::vector<double>& x) {
  ++evaluations;
  setPosture(posture(x));
  const SimTK::Transform X_OH = handPoseInObject(x);
  if (!legal(X_OH)) {
    ++illegal;
    return std::numeric_limits<double>::infinity();
  }
  if (pc->energy == "contact") return contactEnergy_mm(object, inObject(virtual_points, X_OH));
  // a contact beyond kPotentialQualityRange_mm has scale 0 and adds nothing: only the nearer ones
  std::vector<int> index;
  std::vector<VirtualContact> vc;
  std::vector<SurfaceQuery> sq;
  contactsWithin(X_OH, 1e-3 * kPotentialQualityRange_mm + kPruneSlack_m, index, vc, sq);
  std::vector<VirtualContactMeasure> m;
  m.reserve(vc.size());
  for (size_t i = 0; i < vc.size(); ++i) m.push_back(measureVirtualContact(sq[i], vc[i]));
  PotentialQualityOptions o = qualityOptions(*this);
  o.energy_only = true;
  return potentialQualityEnergy(vc, m, cog_O, max_radius_m, o).energy;
}

double PlanRun::energyReference(const std::vector<double>& x) {
  setPosture(posture(x));
  const SimTK::Transform X_OH = handPoseInObject(x);
  if (!legalReference(X_OH)) return std::numeric_limits<double>::infinity();
  const std::vector<VirtualContact> vc = inObject(virtual_points, X_OH);
  ContactObjectSpec brute = object;
  brute.bound.reset();  // surfaceQuery = surfaceQueryExhaustive
  if (pc->energy == "contact") return contactEnergy_mm(brute, vc);
  return potentialQualityEnergy(brute, vc, qualityOptions(*this)).energy;
}

void buildSearchSpace(const Config& cfg, PlanRun& run) {
  const PlanConfig& pc = *run.pc;
  const char* axes[3] = {"tx_m", "ty_m", "tz_m"};
  for (int i = 0; i < 3; ++i) {
    if (!(pc.position_lo_m[i] < pc.position_hi_m[i]))
      configFail(cfg, "plan.position_lo_mm", "must be below plan.position_hi_mm on every axis");
    run.space.variables.push_back({axes[i], pc.position_lo_m[i], pc.position_hi_m[i], pc.position_jump_m, false});
  }
  // axis-angle ranges and jumps of GraspIt!'s planner (the search state)
  run.space.variables.push_back({"axis_theta_rad", 0, M_PI, M_PI / 5, false});
  run.space.variables.push_back({"axis_phi_rad", -M_PI, M_PI, M_PI / 2, true});
  run.space.variables.push_back({"angle_rad", 0, M_PI, M_PI / 2, false});
  const std::vector<std::string> names = actuatedNames(*run.plant);
  for (size_t k = 0; k < pc.eigengrasps.size(); ++k) {
    const EigengraspConfig& e = pc.eigengrasps[k];
    const std::string key = "plan.eigengrasps." + std::to_string(k);
    if (!(e.lo < e.hi)) configFail(cfg, key + ".lo", "must be below hi");
    SimTK::Vector dir(static_cast<int>(names.size()), 0.0);
    for (const auto& [joint, coef] : e.direction) dir[actuatedIndex(cfg, *run.plant, key + ".direction", joint)] = coef;
    // a zero direction moves nothing: its amplitude would be a search variable with no effect
    if (!(dir.normRMS() > 0) || !std::isfinite(dir.normRMS()))
      configFail(cfg, key + ".direction", "must have a finite non-zero coefficient (a zero eigengrasp moves no joint)");
    run.directions.push_back(dir);
    run.space.variables.push_back({e.name + "_amplitude", e.lo, e.hi, 0.25 * (e.hi - e.lo), false});
  }
  if (pc.eigengrasps.empty()) configFail(cfg, "plan.eigengrasps", "give at least one (e.g. a closing direction)");
  if (static_cast<double>(pc.steps) * static_cast<double>(pc.restarts) > kMaxAnnealSteps)
    configFail(cfg, "plan.steps", std::to_string(pc.steps) + " steps x " + std::to_string(pc.restarts) + " restarts: at most " +
                                      std::to_string(kMaxAnnealSteps) + " annealing steps in all (each is a row of the trace)");
}

// plan.execute: a kind grasp config of the same hand, read and checked before anything runs.
void checkExecuteConfig(const Config& cfg, PlanRun& run) {
  run.cfg = &cfg;
  const ExecuteConfig& x = run.pc->execute;
  if (x.grasps == 0) return;
  if (x.config.empty()) configFail(cfg, "plan.execute.config", "required when plan.execute.grasps > 0: a kind grasp config");
  Config ec;
  try {
    ec = loadConfig(x.config);
  } catch (const ConfigError& e) {
    configFail(cfg, "plan.execute.config", std::string("cannot use it: ") + e.what());
  }
  if (ec.kind != "grasp") configFail(cfg, "plan.execute.config", x.config + " is kind '" + ec.kind + "', expected kind grasp");
  namespace fs = std::filesystem;
  if (fs::weakly_canonical(ec.hand.urdf) != fs::weakly_canonical(cfg.hand.urdf))
    configFail(cfg, "plan.execute.config", x.config + ": its hand.urdf " + ec.hand.urdf + " is not this plan's " + cfg.hand.urdf);
  run.execute_tree = readConfigYaml(x.config);
  run.validating = run.execute_tree["grasp"] && run.execute_tree["grasp"]["validate"].IsDefined();
  run.X_WH_execute = modelOptions(ec.hand).X_WRoot;
  run.execute_points = sampledContactPoints(ec, *handDescription(ec), [](const std::string&) { return -1.0; });
}

std::unique_ptr<PlanRun> buildRun(const Config& cfg) {
  auto run = std::make_unique<PlanRun>();
  run->pc = &cfg.ownAs<PlanConfig>();
  if (cfg.objects.size() != 1) configFail(cfg, "objects", "kind plan: exactly one object expected");
  if (cfg.objects[0].shape == "half_space") configFail(cfg, "objects.0.shape", "kind plan: a solid (box, sphere, cylinder, mesh, union)");
  const auto desc = handDescription(cfg);
  ModelOptions mo = modelOptions(cfg.hand);
  mo.X_WRoot = SimTK::Transform();  // the planner places the hand: its frame H is World here
  run->plant = std::make_unique<HandModel>(*desc, mo);
  HandModel& model = *run->plant;
  run->object = toContactObjectSpec(cfg.objects[0]);
  // the planner's distance queries evaluate only the parts and facets that can be nearest
  run->object.bound = std::make_shared<const ObjectBound>(objectBound(run->object));
  run->p_OCog = Eigen::Vector3d(objectCenterOfMass(run->object)[0], objectCenterOfMass(run->object)[1],
                                objectCenterOfMass(run->object)[2]);
  run->max_radius_m = objectMaxRadius(run->object);
  run->cog_O = objectCenterOfMass(run->object);
  if (run->object.bound->parts.empty()) run->solids.push_back(&run->object.bound->whole);
  for (const SolidBound& b : run->object.bound->parts) run->solids.push_back(&b);
  if (!run->pc->approach_direction.empty()) {
    const std::vector<double>& a = run->pc->approach_direction;
    const SimTK::Vec3 a_H(a[0], a[1], a[2]);
    if (!(a_H.norm() > 0) || !std::isfinite(a_H.norm()))
      configFail(cfg, "plan.approach_direction", "must be a finite non-zero vector (the hand frame's approach direction)");
    run->back_H = -a_H / a_H.norm();
  }
  run->mu = run->pc->mu ? *run->pc->mu : cfg.objects[0].mu;
  std::vector<std::string> links = cfg.contact_points.links, all;
  for (const auto& l : desc->links)
    if (!l.collisions.empty()) all.push_back(l.name);
  if (links.empty()) links = all;
  run->virtual_points = facePoints(cfg, *desc, model, links, cfg.contact_points.faces, false);
  run->legality_points = facePoints(cfg, *desc, model, all, {"all"}, true);
  run->virtual_groups = groupByLink(run->virtual_points, static_cast<int>(model.links().size()));
  run->legality_groups = groupByLink(run->legality_points, static_cast<int>(model.links().size()));
  handBoxes(*desc, model, run->boxes, run->checked_boxes);
  model.finalize();
  run->s0 = model.makeState();
  SimTK::Vector u0;
  initialActuatedState(cfg, model, run->q_base, u0);
  setActuatedQ(model, run->s0, run->q_base);
  model.system().realize(run->s0, SimTK::Stage::Velocity);
  run->scratch = run->s0;
  run->joints_before_link = jointsBeforeLinks(model);
  buildSearchSpace(cfg, *run);
  checkExecuteConfig(cfg, *run);
  return run;
}

// Fast kinematic closing (GraspIt!'s auto-grasp without dynamics): every joint of
// the last eigengrasp steps along its coefficient's sign until a virtual contact on
// a link after it is within kTouch_m of the object, a link would penetrate, or its
// limit; then the virtual contacts within kContact_m are the grasp's contacts.
struct ClosedGrasp {
  SimTK::Vector q;
  std::vector<GraspContact> contacts;
  GwsResult quality;
};

// reference: every point, box and query at every step (the kind before pruning; tests)
ClosedGrasp closeHand(PlanRun& run, const std::vector<double>& x, bool reference = false) {
  const SimTK::Transform X_OH = handPoseInObject(x);
  ClosedGrasp g;
  g.q = run.posture(x);
  const SimTK::Vector& dir = run.directions.back();
  const HandModel& model = *run.plant;
  std::vector<bool> moving(g.q.size());
  for (int a = 0; a < g.q.size(); ++a) moving[a] = dir[a] != 0;
  // the joints actuated joint a drives: itself and its <mimic> followers
  std::vector<std::vector<int>> driven(g.q.size());
  for (int a = 0; a < g.q.size(); ++a) {
    const int j = model.actuatedJoints()[a];
    driven[a].push_back(j);
    for (size_t k = 0; k < model.joints().size(); ++k)
      if (model.joints()[k].coupled && model.joints()[k].leader == j) driven[a].push_back(static_cast<int>(k));
  }
  // the links after a joint that a drives (those a moves), and the virtual contacts on them
  std::vector<std::vector<char>> moved_by(g.q.size(), std::vector<char>(model.links().size(), 0));
  for (int a = 0; a < g.q.size(); ++a)
    for (size_t l = 0; l < model.links().size(); ++l) {
      const auto& path = run.joints_before_link[l];
      moved_by[a][l] = std::any_of(driven[a].begin(), driven[a].end(),
                                   [&](int j) { return std::find(path.begin(), path.end(), j) != path.end(); });
    }
  std::vector<std::vector<FacePoint>> points_of(g.q.size());
  std::vector<std::vector<PointGroup>> groups_of(g.q.size());
  for (int a = 0; a < g.q.size(); ++a) {
    for (const FacePoint& f : run.virtual_points)
      if (moved_by[a][static_cast<size_t>(f.link)]) points_of[a].push_back(f);
    for (const PointGroup& pg : run.virtual_groups)
      if (moved_by[a][static_cast<size_t>(pg.link)]) groups_of[a].push_back(pg);
  }
  auto touching = [&](int a) {  // one of them is at the object
    if (!reference) return run.anyWithin(groups_of[a], X_OH, kTouch_m);
    for (const VirtualContact& v : run.inObject(points_of[a], X_OH))
      if (surfaceQueryExhaustive(run.object, v.p_O).signed_distance_m <= kTouch_m) return true;
    return false;
  };
  // the start is legal (a kept state of finite energy): each step then changes only the
  // links joint a moves, so only their pairs and their points against the object can
  // become illegal (the others' poses are the same bits as at the last legal posture)
  run.setPosture(g.q);
  const bool incremental = !reference && run.legal(X_OH);
  for (int it = 0; it < 4000 && std::any_of(moving.begin(), moving.end(), [](bool m) { return m; }); ++it) {
    for (int a = 0; a < g.q.size(); ++a) {
      if (!moving[a]) continue;
      const JointInfo& jt = model.joints()[model.actuatedJoints()[a]];
      const double step = jt.type == JointType::Prismatic ? kCloseStep_m : kCloseStep_rad;
      const double next = g.q[a] + (dir[a] > 0 ? step : -step);
      if (next > jt.upper || next < jt.lower) { moving[a] = false; continue; }
      const double prev = g.q[a];
      g.q[a] = next;
      run.setPosture(g.q);
      const bool ok = reference ? run.legalReference(X_OH) : run.legal(X_OH, incremental ? &moved_by[a] : nullptr);
      if (!ok) { g.q[a] = prev; moving[a] = false; continue; }
      if (touching(a)) moving[a] = false;
    }
  }
  run.setPosture(g.q);
  std::vector<int> index;
  std::vector<VirtualContact> vc;
  std::vector<SurfaceQuery> sq;
  if (reference) {
    vc = run.inObject(run.virtual_points, X_OH);
    for (const VirtualContact& v : vc) sq.push_back(surfaceQueryExhaustive(run.object, v.p_O));
  } else {
    run.contactsWithin(X_OH, kContact_m, index, vc, sq);
  }
  for (size_t i = 0; i < vc.size(); ++i) {
    if (sq[i].signed_distance_m > kContact_m) continue;
    GraspContact c;
    c.p_O = Eigen::Vector3d(vc[i].p_O[0], vc[i].p_O[1], vc[i].p_O[2]);
    c.n_O = -Eigen::Vector3d(sq[i].n_O[0], sq[i].n_O[1], sq[i].n_O[2]);  // inward
    c.mu = run.mu;
    g.contacts.push_back(c);
  }
  GwsMeasures m;
  m.volume = true;
  g.quality = evaluateGrasp(g.contacts, run.p_OCog, run.max_radius_m, static_cast<int>(run.pc->cone_edges), m);
  return g;
}

// A planned grasp run in the dynamics (kind grasp): its outcome, or why it could not run.
struct Execution {
  std::string status = "not_executed", reason;  // ok | failed | not_run (the config was refused) | not_executed
  double epsilon = NAN, contacts = NAN;
  double retreat_m = 0;  // the pre-grasp backed off against the approach direction (clearPreGrasp)
  bool force_closure = false;
  double validated = NAN;  // grasp.validate of the execute config: 1 all six directions held, 0 not; NaN: not run
  bool held() const { return status == "ok" && force_closure; }
};

// The deepest start penetration of the execute config's contact spheres at
// posture q and hand pose X_OH: max over spheres of r - sd(centre), m.
double startPenetration_m(PlanRun& run, const SimTK::Vector& q, const SimTK::Transform& X_OH) {
  run.setPosture(q);
  double deepest_m = -INFINITY;
  for (const ContactPointSpec& p : run.execute_points) {
    const LinkInfo& li = run.plant->link(p.link);
    const SimTK::Transform X_HL = run.plant->matter().getMobilizedBody(li.mobod).getBodyTransform(run.scratch) * li.X_BL;
    deepest_m = std::max(deepest_m, p.radius_m - surfaceQuery(run.object, X_OH * (X_HL * p.p_L)).signed_distance_m);
  }
  return deepest_m;
}

// The legality test samples the links more coarsely than the execute config's
// contact points: a pre-grasp where one of those starts inside the object is
// backed off against the hand's approach direction (plan.approach_direction in H,
// default +z_H: the BarrettHand's palm normal; LEAP's is +x_H), to at most kMaxRetreat_m.
constexpr double kMaxRetreat_m = 5e-3, kRetreatMargin_m = 1e-4;
SimTK::Transform clearPreGrasp(PlanRun& run, const SimTK::Vector& q, SimTK::Transform X_OH, double& retreat_m) {
  retreat_m = 0;
  for (double d = startPenetration_m(run, q, X_OH); d > 0 && retreat_m < kMaxRetreat_m; d = startPenetration_m(run, q, X_OH)) {
    const double step = std::min(d + kRetreatMargin_m, kMaxRetreat_m - retreat_m);
    X_OH = X_OH * SimTK::Transform(step * run.back_H);
    retreat_m += step;
  }
  return X_OH;
}

// Runs the pre-grasp x with plan.execute.config into dir: this plan's object at
// X_WO = X_WH X_OH^-1 (X_WH the execute config's hand base; X_OH backed off by
// clearPreGrasp), initial = posture(x); the auto-grasp then closes the hand.
Execution executeGrasp(PlanRun& run, const std::vector<double>& x, const std::string& dir) {
  YAML::Node tree = YAML::Clone(run.execute_tree);
  YAML::Node obj = YAML::Clone(run.cfg->record["objects"][0]);
  Execution e;
  // object pose in World: position (mm) and URDF roll-pitch-yaw (deg)
  // the hand placed relative to the believed object: X_OtrueH = X_OtrueObelieved X_OH
  const ExecuteConfig& xc = run.pc->execute;
  const SimTK::Transform X_OH_true = poseOf(xc.pose_error_position_m, xc.pose_error_rpy_rad) * handPoseInObject(x);
  const SimTK::Transform X_OH = clearPreGrasp(run, run.posture(x), X_OH_true, e.retreat_m);
  const SimTK::Transform X_WO = run.X_WH_execute * ~X_OH;
  const Vec3d rpy_rad = rpyOf(X_WO.R());
  for (int i = 0; i < 3; ++i) {
    obj["position_mm"][i] = X_WO.p()[i] / kMm;
    obj["rpy_deg"][i] = rpy_rad[i] / kDeg;
  }
  tree["objects"] = YAML::Node(YAML::NodeType::Sequence);
  tree["objects"].push_back(obj);
  // the pre-grasp posture: degrees (revolute) or millimetres (prismatic)
  YAML::Node initial(YAML::NodeType::Map);
  const SimTK::Vector q = run.posture(x);
  const std::vector<std::string> names = actuatedNames(*run.plant);
  for (int a = 0; a < q.size(); ++a) {
    const bool prismatic = run.plant->joints()[run.plant->actuatedJoints()[a]].type == JointType::Prismatic;
    initial[prismatic ? "q_mm" : "q_deg"][names[a]] = q[a] / (prismatic ? kMm : kDeg);
  }
  tree["initial"] = initial;
  try {
    const RunOutcome o = runExperiment(parseConfig(tree, run.pc->execute.config), dir);
    e.status = o.status;
    e.reason = o.reason;
    e.force_closure = o.metric("force_closure") == 1;
    e.epsilon = o.metric("epsilon");
    e.contacts = o.metric("num_contacts");
    e.validated = o.metric("success");
  } catch (const ConfigError& err) {
    e.status = "not_run";
    e.reason = err.what();
  }
  return e;
}

using RankedGrasp = std::pair<const AnnealedState*, ClosedGrasp>;

// Restarts r = 0 .. R-1 of the annealing from the middle of every range, restart r
// seeded seed + r; their per-step trace into `trace`, their best states pooled.
std::vector<AnnealedState> annealRestarts(PlanRun& run, CsvTable& trace) {
  const PlanConfig& pc = *run.pc;
  std::vector<double> x0;
  for (const SearchVariable& v : run.space.variables) x0.push_back(0.5 * (v.lo + v.hi));
  AnnealOptions ao;
  ao.T0 = pc.T0;
  ao.c = pc.c;
  ao.d = pc.d;
  ao.steps = pc.steps;
  ao.keep_best = static_cast<int>(pc.keep_best);
  ao.distinct_distance = pc.distinct_distance;
  trace.header = {"restart", "step", "temperature", "candidate_energy", "energy", "accepted"};
  std::vector<AnnealedState> pool;
  TerminalProgress progress("plan: annealing");
  double evaluations = 0;
  const double all_steps = static_cast<double>(pc.steps) * static_cast<double>(pc.restarts);
  for (long r = 0; r < pc.restarts; ++r) {
    ao.seed = static_cast<std::uint64_t>(pc.seed + r);
    // a stop signal ends the search at the next evaluation, not after the last restart
    auto energy = [&run, &progress, &evaluations, all_steps, r](const std::vector<double>& x) {
      if (stopSignal()) throwIfStopRequested("in the planner's annealing (restart " + std::to_string(r) + ")");
      progress.update(++evaluations, all_steps, "energy evaluations (of ~one a step)");
      return run.energyOf(x);
    };
    const AnnealResult res = anneal(run.space, energy, x0, ao);
    for (const AnnealStep& st : res.trace)
      trace.rowText({std::to_string(r), std::to_string(st.step), formatDouble(st.temperature),
                     formatDouble(st.candidate_energy), formatDouble(st.energy), st.accepted ? "1" : "0"});
    pool.insert(pool.end(), res.best.begin(), res.best.end());
  }
  // the best distinct states over all restarts: lowest energy first, one per neighbourhood
  std::stable_sort(pool.begin(), pool.end(), [](const AnnealedState& a, const AnnealedState& b) { return a.energy < b.energy; });
  std::vector<AnnealedState> best;
  for (const AnnealedState& st : pool) {
    if (static_cast<long>(best.size()) >= pc.keep_best) break;
    bool distinct = true;
    for (const AnnealedState& b : best)
      distinct = distinct && normalisedDistance(run.space, st.x, b.x) >= pc.distinct_distance && st.x != b.x;
    if (distinct) best.push_back(st);
  }
  return best;
}

// grasps.csv: rank, the state, the closed posture, the planned and the executed grasp.
CsvTable graspsTable(const PlanRun& run, const std::vector<RankedGrasp>& closed, const std::vector<Execution>& exec) {
  CsvTable t;
  t.header = {"rank", "anneal_step", "energy"};
  for (const SearchVariable& v : run.space.variables) t.header.push_back(v.name);
  for (const std::string& n : actuatedNames(*run.plant)) t.header.push_back(n + "_closed_q");
  for (const char* h : {"num_contacts", "force_closure", "epsilon", "volume", "executed_status", "executed_retreat_m", "executed_contacts",
                        "executed_force_closure", "executed_epsilon", "held"})
    t.header.push_back(h);
  // with the execute config's grasp.validate: the success test's verdict per executed grasp
  if (run.validating) t.header.push_back("validated");
  for (size_t r = 0; r < closed.size(); ++r) {
    const auto& [b, g] = closed[r];
    const Execution e = r < exec.size() ? exec[r] : Execution{};
    std::vector<std::string> row{std::to_string(r + 1), std::to_string(b->step), formatDouble(b->energy)};
    for (double v : b->x) row.push_back(formatDouble(v));
    for (int a = 0; a < g.q.size(); ++a) row.push_back(formatDouble(g.q[a]));
    for (const std::string& v : {std::to_string(g.contacts.size()), std::string(g.quality.force_closure ? "1" : "0"),
                                 formatDouble(g.quality.epsilon), formatDouble(g.quality.volume), e.status,
                                 formatDouble(e.retreat_m), formatDouble(e.contacts), std::string(e.force_closure ? "1" : "0"),
                                 formatDouble(e.epsilon), std::string(e.held() ? "1" : "0")})
      row.push_back(v);
    if (run.validating) row.push_back(formatDouble(e.validated));
    t.rowText(row);
  }
  return t;
}

void PlanRun::finish(const SimTK::State*, RunResults& out) {
  CsvTable trace;
  const std::vector<AnnealedState> best = annealRestarts(*this, trace);
  // close each kept state, rank by epsilon then volume
  std::vector<RankedGrasp> closed;
  for (const AnnealedState& b : best)
    if (std::isfinite(b.energy)) closed.emplace_back(&b, closeHand(*this, b.x));
  std::stable_sort(closed.begin(), closed.end(), [](const auto& a, const auto& b) {
    return std::tie(a.second.quality.epsilon, a.second.quality.volume) > std::tie(b.second.quality.epsilon, b.second.quality.volume);
  });
  // the top plan.execute.grasps in the dynamics, into execute/rank_N
  namespace fs = std::filesystem;
  const fs::path exec_dir = fs::path(output_dir) / "execute";
  fs::remove_all(exec_dir);
  std::vector<Execution> exec;
  ordered_json ej = ordered_json::array();
  // the finished search survives an interrupted execution: grasps.partial.csv after the
  // search and after each execution (the complete grasps.csv replaces it at the end)
  const std::string partial = (fs::path(output_dir) / "grasps.partial.csv").string();
  writeFileAtomic(partial, graspsTable(*this, closed, exec).text());
  for (size_t r = 0; r < closed.size() && static_cast<long>(r) < pc->execute.grasps; ++r) {
    const std::string folder = "execute/rank_" + std::to_string(r + 1);
    exec.push_back(executeGrasp(*this, closed[r].first->x, (fs::path(output_dir) / folder).string()));
    writeFileAtomic(partial, graspsTable(*this, closed, exec).text());
    const Execution& e = exec.back();
    const GwsResult& q = closed[r].second.quality;
    ej.push_back({{"rank", r + 1}, {"folder", folder}, {"status", e.status}, {"reason", e.reason},
                  {"planned_epsilon", q.epsilon}, {"executed_epsilon", numberOrNull(e.epsilon)},
                  {"planned_contacts", closed[r].second.contacts.size()}, {"executed_contacts", numberOrNull(e.contacts)},
                  {"retreat_m", e.retreat_m},
                  {"held", e.held()}});
    if (validating) ej.back()["validated"] = numberOrNull(e.validated);
  }
  fs::remove(partial);
  int fc = 0, held = 0;
  for (const auto& c : closed) fc += c.second.quality.force_closure ? 1 : 0;
  for (const Execution& e : exec) held += e.held() ? 1 : 0;
  const bool any = !closed.empty();
  out.metrics = {{"best_energy", best.empty() ? ordered_json(nullptr) : numberOrNull(best.front().energy)},
                 {"best_epsilon", any ? closed.front().second.quality.epsilon : 0.0},
                 {"best_volume", any ? closed.front().second.quality.volume : 0.0},
                 {"force_closure_grasps", fc},
                 {"grasps", closed.size()},
                 {"executed_grasps", exec.size()},
                 {"held_grasps", held},
                 {"best_executed_epsilon", exec.empty() ? ordered_json(nullptr) : numberOrNull(exec.front().epsilon)}};
  if (validating) {
    // the field's success test over the executed grasps (grasp.validate of the execute config)
    int validated = 0;
    for (const Execution& e : exec) validated += e.validated == 1 ? 1 : 0;
    out.metrics["validated_grasps"] = validated;
    out.metrics["success_rate"] = exec.empty() ? ordered_json(nullptr) : ordered_json(static_cast<double>(validated) / exec.size());
  }
  out.meta["energy_evaluations"] = evaluations;
  out.meta["illegal_states"] = illegal;
  out.meta["virtual_contacts"] = virtual_points.size();
  out.meta["executions"] = ej;
  out.verdict = fc > 0 ? std::to_string(fc) + " force-closure grasps of " + std::to_string(closed.size())
                       : "no force-closure grasp found in " + std::to_string(pc->restarts) + " x " +
                             std::to_string(pc->steps) + " steps";
  if (!exec.empty())
    out.verdict += "; the dynamics holds " + std::to_string(held) + " of the top " + std::to_string(exec.size());
  for (const Execution& e : exec)
    if (e.status == "not_run") out.warnings.push_back("a planned grasp could not be executed: " + e.reason);
  out.files.emplace_back("grasps.csv", graspsTable(*this, closed, exec).text());
  out.files.emplace_back("plan.csv", trace.text());
}

class PlanKind : public ExperimentKind {
 public:
  std::string name() const override { return "plan"; }
  std::vector<std::string> sharedSections() const override {
    return {"hand", "initial", "objects", "contact_points", "duration_s", "sample_interval_s", "output"};
  }
  std::shared_ptr<const KindConfig> parseOwn(const ConfigReader& r, const YAML::Node& section,
                                             YAML::Node& record) const override {
    if (!section) r.fail(YAML::Node(), "plan", "required section for kind 'plan' (plan.eigengrasps)");
    auto c = std::make_shared<PlanConfig>();
    record = planSection().parse(r, section, "plan", *c);
    return c;
  }
  std::vector<std::string> extraFiles() const override { return {"grasps.csv", "plan.csv"}; }
  std::unique_ptr<ExperimentRun> build(const Config& cfg) const override { return buildRun(cfg); }
  std::vector<std::string> plotCommand(const std::string& dir) const override { return {"plan_figures.py", dir}; }
};

}  // namespace

namespace plan_testing {

FastPathComparison compareFastPaths(const Config& cfg, int states, std::uint64_t seed, int closings) {
  std::unique_ptr<PlanRun> run = buildRun(cfg);
  std::mt19937_64 rng(seed);
  FastPathComparison out;
  for (int n = 0; n < states; ++n) {
    std::vector<double> x;
    for (size_t i = 0; i < run->space.variables.size(); ++i) {
      const SearchVariable& v = run->space.variables[i];
      double lo = v.lo, hi = v.hi;
      if (i < 3 && n % 2 == 1) lo = std::max(lo, run->cog_O[i] - 0.15), hi = std::min(hi, run->cog_O[i] + 0.15);
      x.push_back(lo + (hi - lo) * unitUniform(rng));
    }
    ++out.states;
    run->setPosture(run->posture(x));
    const bool fast_legal = run->legal(handPoseInObject(x)), ref_legal = run->legalReference(handPoseInObject(x));
    out.legality_mismatches += fast_legal != ref_legal ? 1 : 0;
    const double e_fast = run->energyOf(x), e_ref = run->energyReference(x);
    if (std::isfinite(e_fast) != std::isfinite(e_ref)) ++out.energy_mismatches;
    else if (std::isfinite(e_fast)) out.max_energy_difference = std::max(out.max_energy_difference, std::abs(e_fast - e_ref));
    if (!std::isfinite(e_ref)) continue;
    ++out.legal_states;
    if (out.closed >= closings) continue;
    ++out.closed;
    const ClosedGrasp a = closeHand(*run, x), b = closeHand(*run, x, true);
    bool same = a.q.size() == b.q.size() && a.contacts.size() == b.contacts.size() &&
                a.quality.epsilon == b.quality.epsilon && a.quality.volume == b.quality.volume;
    for (int i = 0; same && i < a.q.size(); ++i) same = a.q[i] == b.q[i];
    for (size_t i = 0; same && i < a.contacts.size(); ++i)
      same = a.contacts[i].p_O == b.contacts[i].p_O && a.contacts[i].n_O == b.contacts[i].n_O;
    out.closing_mismatches += same ? 0 : 1;
  }
  return out;
}

std::vector<PreGrasp> preGrasps(const Config& cfg, const std::vector<std::vector<double>>& states) {
  std::unique_ptr<PlanRun> run = buildRun(cfg);
  std::vector<PreGrasp> out;
  for (const std::vector<double>& x : states) {
    PreGrasp p;
    const SimTK::Vector q = run->posture(x);
    const SimTK::Transform X_OH = handPoseInObject(x);
    p.penetration_before_m = startPenetration_m(*run, q, X_OH);
    const SimTK::Transform X_OH_clear = clearPreGrasp(*run, q, X_OH, p.retreat_m);
    p.displacement_H = ~X_OH.R() * (X_OH_clear.p() - X_OH.p());
    p.penetration_after_m = startPenetration_m(*run, q, X_OH_clear);
    out.push_back(p);
  }
  return out;
}

}  // namespace plan_testing

const ExperimentKind& planKind() {
  static const PlanKind kind;
  return kind;
}

}  // namespace handsim
