#include "experiments/kinds/tendon.h"

#include <algorithm>
#include <cmath>

#include "contact/contact_object.h"
#include "contact/grasp_wrench_space.h"
#include "control/tendon_actuation.h"
#include "experiments/config_schema.h"
#include "experiments/experiment.h"
#include "experiments/kinds/common.h"
#include "model/units.h"

using nlohmann::ordered_json;

namespace handsim {

namespace {


struct TensionConfig {
  double from_N = 0, to_N = 20, start_s = 0, ramp_s = 0.5;
};
struct CylinderConfig {
  double radius_m = 0.020, length_m = 0.090;   ///< along x_W (the joint axes), centred at x = 0
  double along_m = 0.030;                      ///< axis above this distance from joint O along the open finger
  double gap_m = 0.001;                        ///< clearance to the open finger's inner face
  double stiffness_N_per_m = 2e4, damping_N_s_per_m = 2;
};
struct PhalanxContactsConfig {
  double spacing_m = 0.002, sphere_radius_m = 0.001;
  double face_offset_m = 0.006;                ///< inner face at z_L (phalanx thickness 12 mm in the URDF)
};
struct TendonConfig : KindConfig {
  std::vector<std::string> fingers{"index", "middle", "ring"};
  std::vector<double> moment_arms_m, spring_Nm_per_rad;
  TensionConfig tension;
  CylinderConfig cylinder;
  PhalanxContactsConfig contacts;
  double grasp_mu = 0.5;                       ///< friction assumed for the force-closure evaluation only
};

Section<TendonConfig> tendonSection() {
  Section<TensionConfig> t;
  // a tendon pulls: its tension is never negative
  t.num("from", &TensionConfig::from_N, 0, Check::NonNegative).num("to", &TensionConfig::to_N, 20, Check::NonNegative)
      .num("start_s", &TensionConfig::start_s, 0, Check::NonNegative)
      .num("ramp_s", &TensionConfig::ramp_s, 0.5, Check::NonNegative);
  using C = CylinderConfig;
  Section<C> c;
  c.num("radius_mm", &C::radius_m, 20, Check::Positive, kMm).num("length_mm", &C::length_m, 90, Check::Positive, kMm)
      .num("along_mm", &C::along_m, 30, Check::Positive, kMm).num("gap_mm", &C::gap_m, 1, Check::NonNegative, kMm)
      .num("stiffness_N_per_m", &C::stiffness_N_per_m, 2e4, Check::Positive)
      .num("damping_N_s_per_m", &C::damping_N_s_per_m, 2, Check::NonNegative);
  using P = PhalanxContactsConfig;
  Section<P> p;
  p.num("spacing_mm", &P::spacing_m, 2, Check::Positive, kMm).num("sphere_radius_mm", &P::sphere_radius_m, 1, Check::Positive, kMm)
      .num("face_offset_mm", &P::face_offset_m, 6, Check::Positive, kMm);
  const TendonFinger f = jamiaFinger();
  using T = TendonConfig;
  Section<T> s;
  s.names("fingers", &T::fingers, {"index", "middle", "ring"})
      .numbers("moment_arms_mm", &T::moment_arms_m, {25, 10, 4}, kMm, 3, Check::Positive)
      .numbers("spring_stiffness_Nm_per_rad", &T::spring_Nm_per_rad,
               std::vector<double>(f.spring_stiffness_Nm_per_rad.data(), f.spring_stiffness_Nm_per_rad.data() + 3), 1, 3,
               Check::NonNegative)
      .sub("tension_N", &T::tension, t)
      .sub("cylinder", &T::cylinder, c)
      .sub("contacts", &T::contacts, p)
      .num("grasp_mu", &T::grasp_mu, 0.5, Check::NonNegative);
  s.validate([](const ConfigReader& r, const YAML::Node& n, const std::string& path, T& c) {
    if (c.fingers.empty()) r.fail(n["fingers"], path + ".fingers", "at least one finger expected");
    for (const std::string& f : c.fingers)
      if (f != "index" && f != "middle" && f != "ring")
        r.fail(n["fingers"], path + ".fingers", "'" + f + "' is not one of: index, middle, ring");
  });
  return s;
}

Eigen::Vector3d eig(const SimTK::Vec3& v) { return {v[0], v[1], v[2]}; }
Eigen::VectorXd eigen(const std::vector<double>& v) { return Eigen::Map<const Eigen::VectorXd>(v.data(), v.size()); }
std::vector<double> stdv(const Eigen::VectorXd& x) { return std::vector<double>(x.data(), x.data() + x.size()); }

/// Contact on one phalanx at one instant, in the phalanx frame L (y_L along the
/// phalanx from its joint, z_L the inner normal, x_L the joint axis).
struct PhalanxContact {
  int active_points = 0;
  double fn_N = 0;                    ///< f = −Σ F·z_L (> 0: the object pushes the phalanx back)
  double ft_N = 0;                    ///< Σ F·y_L
  double r_m = 0;                     ///< point of application along y_L: Σ y_k (−F_k·z_L) / f
  Eigen::Vector3d p_W{0, 0, 0};       ///< point of application on the inner face, World (m)
};

struct TendonRun : ExperimentRun {
  const TendonConfig* tc = nullptr;
  TendonFinger finger;
  TensionProfile tension;
  std::unique_ptr<HandModel> plant;
  std::unique_ptr<ContactModel> contacts;
  TendonActuation* tendons = nullptr;
  std::vector<TendonSpec> specs;
  std::vector<int> tendon_of;                     // per driven finger: its tendon
  std::vector<int> point_finger, point_phalanx;   // per contact point
  std::vector<std::vector<std::string>> links;    // per driven finger: link1..n
  SimTK::Transform X_WO;
  SimTK::State s0;

  int phalanges() const { return finger.phalanges(); }
  const HandModel& model() const override { return *plant; }
  SimTK::State& state() override { return s0; }
  EventFunctions events() const override { return contacts->eventFunctions(); }
  std::vector<std::string> columns() const override;
  void sample(const SimTK::State& s, double* row) override;
  void finish(const SimTK::State* final_state, RunResults& out) override;
  std::vector<std::vector<PhalanxContact>> phalanxContacts(const SimTK::State& s) const;
  SimTK::Transform X_WL(const SimTK::State& s, const std::string& link) const {
    const LinkInfo& li = plant->link(link);
    return plant->matter().getMobilizedBody(li.mobod).getBodyTransform(s) * li.X_BL;
  }
};

// Joint O of the first driven finger at q = 0 places the cylinder (all fingers share y and z).
SimTK::Vec3 firstJointInWorld(const Config& cfg, const HandDescription& desc, const std::string& finger) {
  if (desc.findLink(finger + "_link1") < 0)
    configFail(cfg, "tendon.fingers", "finger '" + finger + "': no link " + finger + "_link1 in " + cfg.hand.urdf);
  HandModel probe(desc, modelOptions(cfg.hand));
  probe.finalize();
  SimTK::State s = probe.makeState();
  probe.system().realize(s, SimTK::Stage::Position);
  return stationLocationInWorld(probe, s, finger + "_link1", SimTK::Vec3(0));
}

// Tendons: the driven fingers with the configured arms and springs, the thumb and others held by their springs (T = 0).
void addTendons(const Config& cfg, TendonRun& run) {
  for (const TendonSpec& t : jamiaTendons(run.finger, jamiaThumb(), TensionProfile::constant(0))) {
    TendonSpec s = t;
    if (std::find(run.tc->fingers.begin(), run.tc->fingers.end(), t.name) != run.tc->fingers.end()) s.tension = run.tension;
    else if (t.name != "thumb") s.finger = jamiaFinger();
    run.specs.push_back(s);
  }
  for (const std::string& f : run.tc->fingers)
    for (size_t k = 0; k < run.specs.size(); ++k)
      if (run.specs[k].name == f) run.tendon_of.push_back(static_cast<int>(k));
  try {
    run.tendons = &addTendonActuation(*run.plant, run.specs);
  } catch (const std::invalid_argument& e) {
    configFail(cfg, "tendon", e.what());
  }
}

// Contact spheres along each phalanx's centreline, touching its inner face from inside.
std::vector<ContactPointSpec> phalanxPoints(TendonRun& run) {
  const PhalanxContactsConfig& pc = run.tc->contacts;
  std::vector<ContactPointSpec> pts;
  for (size_t fi = 0; fi < run.tc->fingers.size(); ++fi) {
    std::vector<std::string> ls;
    for (int i = 0; i < run.phalanges(); ++i) {
      const std::string link = run.tc->fingers[fi] + "_link" + std::to_string(i + 1);
      ls.push_back(link);
      const double l = run.finger.length_m[i];
      const int m = std::max(1, static_cast<int>(std::floor(l / pc.spacing_m)));
      for (int k = 0; k < m; ++k) {
        ContactPointSpec p;
        p.link = link;
        p.name = link + "/" + std::to_string(k);
        p.p_L = SimTK::Vec3(0, (k + 0.5) * l / m, pc.face_offset_m - pc.sphere_radius_m);
        p.radius_m = pc.sphere_radius_m;
        p.mu_static = p.mu_dynamic = 0;
        pts.push_back(p);
        run.point_finger.push_back(static_cast<int>(fi));
        run.point_phalanx.push_back(i);
      }
    }
    run.links.push_back(ls);
  }
  return pts;
}

ContactObjectSpec cylinderSpec(const TendonRun& run, const SimTK::Vec3& p_WO) {
  const CylinderConfig& c = run.tc->cylinder;
  ContactObjectSpec cyl;
  cyl.name = "cylinder";
  cyl.shape = ObjectShape::Cylinder;
  cyl.radius_m = c.radius_m;
  cyl.cylinder_half_length_m = c.length_m / 2;
  // axis z_O along x_W: R_WO = Ry(90°)
  cyl.X_WO = SimTK::Transform(SimTK::Rotation(M_PI / 2, SimTK::YAxis),
                              SimTK::Vec3(0, p_WO[1] + c.along_m, p_WO[2] + run.tc->contacts.face_offset_m + c.radius_m + c.gap_m));
  cyl.material.name = "cylinder";
  cyl.material.stiffness_N_per_m = c.stiffness_N_per_m;
  cyl.material.damping_N_s_per_m = c.damping_N_s_per_m;
  cyl.material.mu_static = cyl.material.mu_dynamic = 0;
  return cyl;
}

std::unique_ptr<TendonRun> buildRun(const Config& cfg) {
  auto run = std::make_unique<TendonRun>();
  run->tc = &cfg.ownAs<TendonConfig>();
  const TendonConfig& tc = *run->tc;
  run->finger = jamiaFinger();
  run->finger.tendon_moment_arm_m = eigen(tc.moment_arms_m);
  run->finger.spring_stiffness_Nm_per_rad = eigen(tc.spring_Nm_per_rad);
  run->tension = TensionProfile::ramp(tc.tension.from_N, tc.tension.to_N, tc.tension.start_s, tc.tension.ramp_s);
  const auto desc = handDescription(cfg);
  const SimTK::Vec3 p_WO = firstJointInWorld(cfg, *desc, tc.fingers.front());
  run->plant = std::make_unique<HandModel>(*desc, modelOptions(cfg.hand));
  addTendons(cfg, *run);
  const std::vector<ContactPointSpec> pts = phalanxPoints(*run);
  const ContactObjectSpec cyl = cylinderSpec(*run, p_WO);
  run->X_WO = cyl.X_WO;
  try {
    run->contacts = std::make_unique<ContactModel>(*run->plant, std::vector<ContactObjectSpec>{cyl}, pts,
                                                   contactOptions(cfg.contact_model));
  } catch (const std::invalid_argument& e) {
    configFail(cfg, "tendon.cylinder", e.what());
  }
  run->plant->finalize();
  run->s0 = run->plant->makeState();
  run->plant->system().realize(run->s0, SimTK::Stage::Velocity);
  try {
    run->contacts->checkInitialState(run->s0);
  } catch (const std::invalid_argument& e) {
    configFail(cfg, "tendon.cylinder.gap_mm", std::string("the cylinder overlaps the open fingers: ") + e.what());
  }
  return run;
}

std::vector<std::vector<PhalanxContact>> TendonRun::phalanxContacts(const SimTK::State& s) const {
  const int nf = static_cast<int>(tc->fingers.size()), n = phalanges();
  std::vector<std::vector<PhalanxContact>> out(nf, std::vector<PhalanxContact>(n));
  std::vector<std::vector<double>> ry(nf, std::vector<double>(n, 0.0));
  const std::vector<ContactReport> rep = contacts->report(s);
  for (size_t k = 0; k < rep.size(); ++k) {
    if (!rep[k].active) continue;
    const int fi = point_finger[k], i = point_phalanx[k];
    PhalanxContact& pc = out[fi][i];
    const SimTK::Transform X = X_WL(s, links[fi][i]);
    const SimTK::Vec3 F_L = ~X.R() * rep[k].F_Hand_W;
    const SimTK::Vec3 p_L = ~X * rep[k].p_WContact;
    ++pc.active_points;
    pc.fn_N += -F_L[2];
    pc.ft_N += F_L[1];
    ry[fi][i] += p_L[1] * (-F_L[2]);
  }
  for (int fi = 0; fi < nf; ++fi)
    for (int i = 0; i < n; ++i) {
      PhalanxContact& pc = out[fi][i];
      if (pc.active_points == 0 || !(pc.fn_N > 0)) continue;
      pc.r_m = ry[fi][i] / pc.fn_N;
      pc.p_W = eig(X_WL(s, links[fi][i]) * SimTK::Vec3(0, pc.r_m, tc->contacts.face_offset_m));
    }
  return out;
}

std::vector<std::string> TendonRun::columns() const {
  std::vector<std::string> h{"tension_N"};
  for (const auto& f : tc->fingers)
    for (int i = 1; i <= phalanges(); ++i)
      for (const char* c : {"_fn_N", "_ft_N", "_r_m", "_p_x_W_m", "_p_y_W_m", "_p_z_W_m", "_points"})
        h.push_back(f + "_phalanx" + std::to_string(i) + c);
  return h;
}

void TendonRun::sample(const SimTK::State& s, double* row) {
  size_t c = 0;
  row[c++] = tension.at(s.getTime());
  for (const auto& fc : phalanxContacts(s))
    for (const PhalanxContact& pc : fc)
      for (double v : {pc.fn_N, pc.ft_N, pc.r_m, pc.p_W[0], pc.p_W[1], pc.p_W[2], static_cast<double>(pc.active_points)})
        row[c++] = v;
}

// Generalised contact torque at joint j of finger fi, Σ_{k on phalanges >= j} ((p_k − o_j) × F_k) · x_j,
// all of it and its tangential part only ([JamiaHand]'s model has none).
void contactTorques(const TendonRun& run, const SimTK::State& s, int fi, Eigen::VectorXd& tc, Eigen::VectorXd& tt) {
  const int n = run.phalanges();
  tc = Eigen::VectorXd::Zero(n);
  tt = Eigen::VectorXd::Zero(n);
  const std::vector<ContactReport> rep = run.contacts->report(s);
  for (int j = 0; j < n; ++j) {
    const SimTK::Transform X_WJ = run.X_WL(s, run.links[fi][j]);
    const SimTK::Vec3 o_j = X_WJ.p(), x_j = X_WJ.R().x();
    for (size_t c = 0; c < rep.size(); ++c) {
      if (!rep[c].active || run.point_finger[c] != fi || run.point_phalanx[c] < j) continue;
      tc[j] += SimTK::dot(SimTK::cross(rep[c].p_WContact - o_j, rep[c].F_Hand_W), x_j);
      const SimTK::Rotation R_WL = run.X_WL(s, run.links[fi][run.point_phalanx[c]]).R();
      const SimTK::Vec3 F_t = R_WL.y() * SimTK::dot(rep[c].F_Hand_W, R_WL.y());
      tt[j] += SimTK::dot(SimTK::cross(rep[c].p_WContact - o_j, F_t), x_j);
    }
  }
}

// Grasp quality in the cylinder frame O: inward normal = −n_W (the hand pushes into the object).
void graspQuality(const TendonRun& run, const SimTK::State& s, GwsResult& frictionless, GwsResult& with_friction) {
  std::vector<GraspContact> g0, g1;
  for (const ContactReport& c : run.contacts->report(s)) {
    if (!c.active) continue;
    GraspContact gc;
    gc.p_O = eig(~run.X_WO * c.p_WContact);
    gc.n_O = -eig(~run.X_WO.R() * c.n_W).normalized();
    g0.push_back(gc);
    gc.mu = run.tc->grasp_mu;
    g1.push_back(gc);
  }
  const double rho = std::hypot(run.tc->cylinder.radius_m, run.tc->cylinder.length_m / 2);
  frictionless = evaluateGrasp(g0, Eigen::Vector3d::Zero(), rho);
  with_friction = evaluateGrasp(g1, Eigen::Vector3d::Zero(), rho);
}

ordered_json qualityJson(const GwsResult& g) {
  return {{"force_closure", g.force_closure}, {"epsilon", g.epsilon}, {"volume", g.volume},
          {"affine_rank", g.affine_rank}, {"degenerate_reason", g.degenerate_reason}};
}

void TendonRun::finish(const SimTK::State* final_state, RunResults& out) {
  if (!final_state) return;  // diverged: no final statics to evaluate
  const SimTK::State& s = *final_state;
  const auto ph = phalanxContacts(s);
  ordered_json fingers = ordered_json::array();
  double residual = 0, speed = 0;
  int in_contact = 0;
  out.metrics["tension_N"] = tension.at(s.getTime());
  for (size_t fi = 0; fi < tc->fingers.size(); ++fi) {
    const int k = tendon_of[fi];
    const Eigen::VectorXd theta = tendons->jointAngles(s, k), tau = tendons->jointTorques(s, k);
    Eigen::VectorXd tcon, ttan;
    contactTorques(*this, s, static_cast<int>(fi), tcon, ttan);
    residual = std::max(residual, (tau + tcon).cwiseAbs().maxCoeff());
    for (const auto& j : specs[k].joints) speed = std::max(speed, std::abs(s.getU()[plant->joints()[plant->jointIndex(j)].q_index]));
    ordered_json pj = ordered_json::array();
    for (int i = 0; i < phalanges(); ++i) {
      const PhalanxContact& pc = ph[fi][i];
      const std::string name = tc->fingers[fi] + "_phalanx" + std::to_string(i + 1);
      out.metrics[name + "_fn_N"] = pc.fn_N;
      out.metrics[name + "_r_m"] = pc.active_points ? ordered_json(pc.r_m) : ordered_json(nullptr);
      in_contact += pc.fn_N > 0 ? 1 : 0;
      pj.push_back({{"phalanx", i + 1}, {"points", pc.active_points}, {"fn_N", pc.fn_N}, {"ft_N", pc.ft_N}, {"r_m", pc.r_m},
                    {"p_W_m", {pc.p_W[0], pc.p_W[1], pc.p_W[2]}}});
    }
    fingers.push_back({{"finger", tc->fingers[fi]}, {"theta_rad", stdv(theta)}, {"tendon_torque_Nm", stdv(tau)},
                       {"contact_torque_Nm", stdv(tcon)}, {"tangential_torque_Nm", stdv(ttan)}, {"phalanges", pj}});
  }
  GwsResult g0, g1;
  graspQuality(*this, s, g0, g1);
  out.metrics["phalanges_in_contact"] = in_contact;
  out.metrics["max_torque_residual_Nm"] = residual;
  out.metrics["max_joint_speed_rad_per_s"] = speed;
  out.metrics["force_closure"] = g1.force_closure ? 1 : 0;
  out.metrics["epsilon"] = g1.epsilon;
  out.metrics["force_closure_frictionless"] = g0.force_closure ? 1 : 0;
  ordered_json j;
  j["time_s"] = s.getTime();
  j["tension_N"] = tension.at(s.getTime());
  j["moment_arms_m"] = stdv(finger.tendon_moment_arm_m);
  j["spring_stiffness_Nm_per_rad"] = stdv(finger.spring_stiffness_Nm_per_rad);
  j["contact_points"] = contacts->numPoints();
  // the cylinder as placed (drawn by handsim view): pose X_WO as position and quaternion (x, y, z, w)
  const SimTK::Quaternion q_WO = X_WO.R().convertRotationToQuaternion();
  j["cylinder"] = {{"radius_m", tc->cylinder.radius_m}, {"length_m", tc->cylinder.length_m},
                   {"p_WO_m", {X_WO.p()[0], X_WO.p()[1], X_WO.p()[2]}}, {"q_WO_xyzw", {q_WO[1], q_WO[2], q_WO[3], q_WO[0]}}};
  j["fingers"] = fingers;
  j["grasp_frictionless"] = qualityJson(g0);
  j["grasp_mu"] = tc->grasp_mu;
  j["grasp_with_friction"] = qualityJson(g1);
  out.files.emplace_back("tendon_grasp.json", j.dump(2) + "\n");
}

class TendonKind : public ExperimentKind {
 public:
  std::string name() const override { return "tendon"; }
  std::vector<std::string> sharedSections() const override {
    return {"hand", "contact_model", "integrator", "duration_s", "sample_interval_s", "output"};
  }
  std::shared_ptr<const KindConfig> parseOwn(const ConfigReader& r, const YAML::Node& section,
                                             YAML::Node& record) const override {
    auto c = std::make_shared<TendonConfig>();
    record = tendonSection().parse(r, section, "tendon", *c);
    return c;
  }
  std::vector<std::string> extraFiles() const override { return {"tendon_grasp.json"}; }
  std::unique_ptr<ExperimentRun> build(const Config& cfg) const override { return buildRun(cfg); }
  std::vector<std::string> plotCommand(const std::string&) const override { return {}; }
};

}  // namespace

const ExperimentKind& tendonKind() {
  static const TendonKind kind;
  return kind;
}

}  // namespace handsim
