#include "experiments/tendon_grasp.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "contact/contact_force.h"
#include "contact/contact_object.h"
#include "contact/integrators.h"
#include "experiments/atomic_file.h"
#include "experiments/csv_writer.h"
#include "experiments/yaml_reader.h"
#include "model/urdf_loader.h"

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace handsim {

namespace {

Eigen::Vector3d eig(const SimTK::Vec3& v) { return {v[0], v[1], v[2]}; }

struct Sim {
  std::unique_ptr<HandModel> model;
  std::unique_ptr<ContactModel> contacts;
  TendonActuation* tendons = nullptr;
  std::vector<int> point_finger, point_phalanx;  // per contact point
  std::vector<std::vector<std::string>> links;   // per driven finger: link1..n
  SimTK::Transform X_WO;
};

// A list of n numbers (× scale) into v.
void numbers(const YamlReader& r, const YAML::Node& p, const std::string& path, const std::string& k, int n,
             Eigen::VectorXd& v, double scale) {
  if (!p[k]) return;
  const YAML::Node l = p[k];
  if (!l.IsSequence() || static_cast<int>(l.size()) != n)
    r.fail(l, YamlReader::join(path, k), "expected a list of " + std::to_string(n) + " numbers (one per phalanx)");
  v.resize(n);
  for (int i = 0; i < n; ++i) v[i] = r.num(l[i], YamlReader::join(path, k)) * scale;
}

}  // namespace

TendonGraspSetup parseTendonGraspConfig(const YAML::Node& root, const std::string& source) {
  constexpr double kMm = 1e-3;
  TendonGraspSetup s;
  s.finger.tendon_moment_arm_m = Eigen::Vector3d(0.025, 0.010, 0.004);
  YamlReader r(source);
  r.keys(root, "", {"hand", "fingers", "tendon", "cylinder", "contact", "grasp_mu", "duration_s", "sample_interval_s",
                    "accuracy"});
  const YAML::Node h = root["hand"];
  if (!h) r.fail(root, "hand", "required");
  r.keys(h, "hand", {"urdf"});
  if (!h["urdf"]) r.fail(h, "hand.urdf", "required: a file path");
  s.urdf = r.file(h["urdf"], "hand.urdf");
  r.strings(root, "", "fingers", s.fingers);
  for (const std::string& f : s.fingers)
    if (f != "index" && f != "middle" && f != "ring") r.fail(root["fingers"], "fingers", "'" + f + "' is not one of: index, middle, ring");
  if (const YAML::Node t = root["tendon"]) {
    r.keys(t, "tendon", {"moment_arms_mm", "spring_stiffness_Nm_per_rad", "tension_N"});
    numbers(r, t, "tendon", "moment_arms_mm", 3, s.finger.tendon_moment_arm_m, kMm);
    numbers(r, t, "tendon", "spring_stiffness_Nm_per_rad", 3, s.finger.spring_stiffness_Nm_per_rad, 1);
    for (int j = 0; j < 3; ++j)
      if (s.finger.spring_stiffness_Nm_per_rad[j] < 0)
        r.fail(t["spring_stiffness_Nm_per_rad"], "tendon.spring_stiffness_Nm_per_rad", "must be >= 0");
    if (const YAML::Node p = t["tension_N"]) {
      r.keys(p, "tendon.tension_N", {"from", "to", "start_s", "ramp_s"});
      if (p["from"]) s.tension.start_N = r.num(p["from"], "tendon.tension_N.from");
      if (p["to"]) s.tension.end_N = r.num(p["to"], "tendon.tension_N.to");
      if (p["start_s"]) s.tension.t_start_s = r.num(p["start_s"], "tendon.tension_N.start_s");
      r.nonneg(p, "tendon.tension_N", "ramp_s", s.tension.ramp_s);
    }
  }
  if (const YAML::Node c = root["cylinder"]) {
    r.keys(c, "cylinder", {"radius_mm", "length_mm", "along_mm", "gap_mm"});
    r.pos(c, "cylinder", "radius_mm", s.cylinder_radius_m, kMm);
    r.pos(c, "cylinder", "length_mm", s.cylinder_length_m, kMm);
    r.pos(c, "cylinder", "along_mm", s.cylinder_along_m, kMm);
    r.nonneg(c, "cylinder", "gap_mm", s.gap_m, kMm);
  }
  if (const YAML::Node c = root["contact"]) {
    r.keys(c, "contact", {"spacing_mm", "sphere_radius_mm", "stiffness_N_per_m", "damping_N_s_per_m"});
    r.pos(c, "contact", "spacing_mm", s.point_spacing_m, kMm);
    r.pos(c, "contact", "sphere_radius_mm", s.sphere_radius_m, kMm);
    r.pos(c, "contact", "stiffness_N_per_m", s.stiffness_N_per_m);
    r.nonneg(c, "contact", "damping_N_s_per_m", s.damping_N_s_per_m);
  }
  r.nonneg(root, "", "grasp_mu", s.grasp_mu);
  r.pos(root, "", "duration_s", s.duration_s);
  r.pos(root, "", "sample_interval_s", s.sample_interval_s);
  r.pos(root, "", "accuracy", s.accuracy);
  return s;
}

TendonGraspSetup loadTendonGraspConfig(const std::string& path) { return parseTendonGraspConfig(readConfigYaml(path), path); }

TendonGraspResult runTendonGrasp(const TendonGraspSetup& su, const std::string& out_dir) {
  const HandDescription desc = loadUrdfFile(su.urdf);
  ModelOptions mo;
  mo.gravity_W = SimTK::Vec3(0);
  const int n = su.finger.phalanges();
  if (su.fingers.empty()) throw std::invalid_argument("tendon grasp: fingers: at least one finger expected");
  // joint O of the first finger at q = 0 places the cylinder (all fingers share y and z)
  SimTK::Vec3 p_WO;
  {
    HandModel probe(desc, mo);
    probe.finalize();
    SimTK::State s = probe.makeState();
    probe.system().realize(s, SimTK::Stage::Position);
    if (desc.findLink(su.fingers.front() + "_link1") < 0)
      throw std::invalid_argument("tendon grasp: finger '" + su.fingers.front() + "': no link " + su.fingers.front() + "_link1");
    p_WO = stationLocationInWorld(probe, s, su.fingers.front() + "_link1", SimTK::Vec3(0));
  }
  Sim sim;
  sim.model = std::make_unique<HandModel>(desc, mo);
  HandModel& model = *sim.model;

  // Tendons: the driven fingers with `finger`, the thumb and undriven fingers held by their springs (T = 0).
  std::vector<TendonSpec> specs;
  for (const TendonSpec& t : jamiaTendons(su.finger, jamiaThumb(), TensionProfile::constant(0))) {
    TendonSpec s = t;
    if (std::find(su.fingers.begin(), su.fingers.end(), t.name) != su.fingers.end()) s.tension = su.tension;
    else if (t.name != "thumb") s.finger = jamiaFinger();
    specs.push_back(s);
  }
  for (const std::string& f : su.fingers)
    if (f != "index" && f != "middle" && f != "ring")
      throw std::invalid_argument("tendon grasp: finger '" + f + "': expected index, middle or ring");
  sim.tendons = &addTendonActuation(model, specs);

  // Contact spheres along each phalanx's centreline, touching its inner face from inside.
  std::vector<ContactPointSpec> pts;
  for (size_t fi = 0; fi < su.fingers.size(); ++fi) {
    std::vector<std::string> ls;
    for (int i = 0; i < n; ++i) {
      const std::string link = su.fingers[fi] + "_link" + std::to_string(i + 1);
      ls.push_back(link);
      const double l = su.finger.length_m[i];
      const int m = std::max(1, static_cast<int>(std::floor(l / su.point_spacing_m)));
      for (int k = 0; k < m; ++k) {
        ContactPointSpec p;
        p.link = link;
        p.name = link + "/" + std::to_string(k);
        p.p_L = SimTK::Vec3(0, (k + 0.5) * l / m, su.face_offset_m - su.sphere_radius_m);
        p.radius_m = su.sphere_radius_m;
        p.mu_static = p.mu_dynamic = 0;
        pts.push_back(p);
        sim.point_finger.push_back(static_cast<int>(fi));
        sim.point_phalanx.push_back(i);
      }
    }
    sim.links.push_back(ls);
  }
  ContactObjectSpec cyl;
  cyl.name = "cylinder";
  cyl.shape = ObjectShape::Cylinder;
  cyl.radius_m = su.cylinder_radius_m;
  cyl.cylinder_half_length_m = su.cylinder_length_m / 2;
  // axis z_O along x_W: R_WO = Ry(90°)
  sim.X_WO = SimTK::Transform(SimTK::Rotation(M_PI / 2, SimTK::YAxis),
                              SimTK::Vec3(0, p_WO[1] + su.cylinder_along_m,
                                          p_WO[2] + su.face_offset_m + su.cylinder_radius_m + su.gap_m));
  cyl.X_WO = sim.X_WO;
  cyl.material.name = "cylinder";
  cyl.material.stiffness_N_per_m = su.stiffness_N_per_m;
  cyl.material.damping_N_s_per_m = su.damping_N_s_per_m;
  cyl.material.mu_static = cyl.material.mu_dynamic = 0;
  ContactOptions co;
  co.friction = false;
  sim.contacts = std::make_unique<ContactModel>(model, std::vector<ContactObjectSpec>{cyl}, pts, co);
  model.finalize();
  SimTK::State state = model.makeState();
  model.system().realize(state, SimTK::Stage::Velocity);
  sim.contacts->checkInitialState(state);

  TendonGraspResult res;
  res.fingers = su.fingers;
  res.contact_points = static_cast<int>(pts.size());
  const int nf = static_cast<int>(su.fingers.size());
  auto tendonOf = [&](int fi) {
    for (size_t k = 0; k < specs.size(); ++k)
      if (specs[k].name == su.fingers[fi]) return static_cast<int>(k);
    return -1;
  };

  // Per-phalanx contact resultants in the phalanx frames.
  auto phalanxContacts = [&](const SimTK::State& s) {
    std::vector<std::vector<PhalanxContact>> out(nf, std::vector<PhalanxContact>(n));
    std::vector<std::vector<double>> ry(nf, std::vector<double>(n, 0.0));
    const std::vector<ContactReport> rep = sim.contacts->report(s);
    for (size_t k = 0; k < rep.size(); ++k) {
      const int fi = sim.point_finger[k], i = sim.point_phalanx[k];
      PhalanxContact& pc = out[fi][i];
      pc.finger = su.fingers[fi];
      pc.phalanx = i + 1;
      if (!rep[k].active) continue;
      const LinkInfo& li = model.link(sim.links[fi][i]);
      const SimTK::Transform X_WL = model.matter().getMobilizedBody(li.mobod).getBodyTransform(s) * li.X_BL;
      const SimTK::Vec3 F_L = ~X_WL.R() * rep[k].F_Hand_W;
      const SimTK::Vec3 p_L = ~X_WL * rep[k].p_WContact;
      ++pc.active_points;
      pc.normal_force_N += -F_L[2];
      pc.tangential_force_N += F_L[1];
      ry[fi][i] += p_L[1] * (-F_L[2]);
    }
    for (int fi = 0; fi < nf; ++fi)
      for (int i = 0; i < n; ++i) {
        PhalanxContact& pc = out[fi][i];
        if (pc.active_points == 0 || !(pc.normal_force_N > 0)) continue;
        pc.r_m = ry[fi][i] / pc.normal_force_N;
        const LinkInfo& li = model.link(sim.links[fi][i]);
        const SimTK::Transform X_WL = model.matter().getMobilizedBody(li.mobod).getBodyTransform(s) * li.X_BL;
        pc.p_W = eig(X_WL * SimTK::Vec3(0, pc.r_m, su.face_offset_m));
      }
    return out;
  };

  std::unique_ptr<CsvWriter> csv;
  if (!out_dir.empty()) {
    fs::create_directories(out_dir);
    std::vector<std::string> h{"time_s", "tension_N"};
    for (const auto& f : su.fingers)
      for (int j = 1; j <= n; ++j) h.push_back(f + "_j" + std::to_string(j) + "_q_rad");
    for (const auto& f : su.fingers)
      for (int i = 1; i <= n; ++i)
        for (const char* c : {"_normal_force_N", "_tangential_force_N", "_r_m", "_px_W_m", "_py_W_m", "_pz_W_m", "_points"})
          h.push_back(f + "_phalanx" + std::to_string(i) + c);
    csv = std::make_unique<CsvWriter>((fs::path(out_dir) / "tendon_grasp.csv").string(), h);
  }
  std::vector<double> row;
  auto onSample = [&](const SimTK::State& s) {
    ++res.samples;
    if (!csv) return;
    row.clear();
    row.push_back(s.getTime());
    row.push_back(su.tension.at(s.getTime()));
    for (int fi = 0; fi < nf; ++fi) {
      const Eigen::VectorXd th = sim.tendons->jointAngles(s, tendonOf(fi));
      for (int j = 0; j < n; ++j) row.push_back(th[j]);
    }
    for (const auto& fc : phalanxContacts(s))
      for (const PhalanxContact& pc : fc) {
        row.insert(row.end(), {pc.normal_force_N, pc.tangential_force_N, pc.r_m, pc.p_W[0], pc.p_W[1], pc.p_W[2],
                               static_cast<double>(pc.active_points)});
      }
    csv->row(row);
  };

  SimulationOptions so;
  so.integrator = "cvode";
  so.accuracy = su.accuracy;
  so.t_final_s = su.duration_s;
  so.sample_dt_s = su.sample_interval_s;
  so.events = sim.contacts->eventFunctions();
  const SimulationResult r = simulate(model, state, so, onSample);
  res.ok = r.status == RunStatus::Ok;
  res.reason = r.reason;
  res.t_end_s = r.t_end_s;
  res.tension_N = su.tension.at(state.getTime());
  model.system().realize(state, SimTK::Stage::Velocity);

  // Final statics: joint torques of tendon, contacts (all and tangential only).
  const std::vector<ContactReport> rep = sim.contacts->report(state);
  res.phalanges = phalanxContacts(state);
  for (int fi = 0; fi < nf; ++fi) {
    const int k = tendonOf(fi);
    res.theta_rad.push_back(sim.tendons->jointAngles(state, k));
    Eigen::VectorXd qd(n);
    for (int j = 0; j < n; ++j) qd[j] = state.getU()[model.joints()[model.jointIndex(specs[k].joints[j])].q_index];
    res.thetadot_rad_per_s.push_back(qd);
    res.tendon_torque_Nm.push_back(sim.tendons->jointTorques(state, k));
    Eigen::VectorXd tc = Eigen::VectorXd::Zero(n), tt = Eigen::VectorXd::Zero(n);
    for (int j = 0; j < n; ++j) {
      const LinkInfo& lj = model.link(sim.links[fi][j]);
      const SimTK::Transform X_WJ = model.matter().getMobilizedBody(lj.mobod).getBodyTransform(state) * lj.X_BL;
      const SimTK::Vec3 o_j = X_WJ.p(), x_j = X_WJ.R().x();
      for (size_t c = 0; c < rep.size(); ++c) {
        if (!rep[c].active || sim.point_finger[c] != fi || sim.point_phalanx[c] < j) continue;
        // τ_j += ((p − o_j) × F) · x_j
        tc[j] += SimTK::dot(SimTK::cross(rep[c].p_WContact - o_j, rep[c].F_Hand_W), x_j);
        const LinkInfo& li = model.link(sim.links[fi][sim.point_phalanx[c]]);
        const SimTK::Rotation R_WL = model.matter().getMobilizedBody(li.mobod).getBodyTransform(state).R() * li.X_BL.R();
        const SimTK::Vec3 F_t = R_WL.y() * SimTK::dot(rep[c].F_Hand_W, R_WL.y());
        tt[j] += SimTK::dot(SimTK::cross(rep[c].p_WContact - o_j, F_t), x_j);
      }
    }
    res.contact_torque_Nm.push_back(tc);
    res.tangential_torque_Nm.push_back(tt);
  }
  // Grasp quality in the cylinder frame O: inward normal = −n_W (the hand pushes into the object).
  std::vector<GraspContact> g0, g1;
  for (const ContactReport& c : rep) {
    if (!c.active) continue;
    GraspContact gc;
    gc.p_O = eig(~sim.X_WO * c.p_WContact);
    gc.n_O = -eig(~sim.X_WO.R() * c.n_W).normalized();
    g0.push_back(gc);
    gc.mu = su.grasp_mu;
    g1.push_back(gc);
  }
  const double rho = std::hypot(su.cylinder_radius_m, su.cylinder_length_m / 2);
  res.quality_frictionless = evaluateGrasp(g0, Eigen::Vector3d::Zero(), rho);
  res.quality_with_friction = evaluateGrasp(g1, Eigen::Vector3d::Zero(), rho);

  if (csv) {
    res.ok ? csv->finish() : csv->abandon();
    ordered_json j;
    j["status"] = res.ok ? "ok" : "failed";
    j["reason"] = res.reason;
    j["t_end_s"] = res.t_end_s;
    j["tension_N"] = res.tension_N;
    j["moment_arms_m"] = std::vector<double>(su.finger.tendon_moment_arm_m.data(),
                                             su.finger.tendon_moment_arm_m.data() + n);
    j["spring_stiffness_Nm_per_rad"] = std::vector<double>(su.finger.spring_stiffness_Nm_per_rad.data(),
                                                           su.finger.spring_stiffness_Nm_per_rad.data() + n);
    ordered_json fj = ordered_json::array();
    for (int fi = 0; fi < nf; ++fi) {
      ordered_json ph = ordered_json::array();
      for (const PhalanxContact& pc : res.phalanges[fi])
        ph.push_back({{"phalanx", pc.phalanx}, {"points", pc.active_points}, {"normal_force_N", pc.normal_force_N},
                      {"tangential_force_N", pc.tangential_force_N}, {"r_m", pc.r_m},
                      {"p_W_m", {pc.p_W[0], pc.p_W[1], pc.p_W[2]}}});
      auto v = [](const Eigen::VectorXd& x) { return std::vector<double>(x.data(), x.data() + x.size()); };
      fj.push_back({{"finger", su.fingers[fi]}, {"theta_rad", v(res.theta_rad[fi])},
                    {"tendon_torque_Nm", v(res.tendon_torque_Nm[fi])}, {"contact_torque_Nm", v(res.contact_torque_Nm[fi])},
                    {"tangential_torque_Nm", v(res.tangential_torque_Nm[fi])}, {"phalanges", ph}});
    }
    j["fingers"] = fj;
    auto q = [](const GwsResult& g) {
      return ordered_json{{"force_closure", g.force_closure}, {"epsilon", g.epsilon}, {"volume", g.volume},
                          {"affine_rank", g.affine_rank}, {"degenerate_reason", g.degenerate_reason}};
    };
    j["grasp_frictionless"] = q(res.quality_frictionless);
    j["grasp_mu"] = su.grasp_mu;
    j["grasp_with_friction"] = q(res.quality_with_friction);
    writeFileAtomic((fs::path(out_dir) / "tendon_grasp.json").string(), j.dump(2) + "\n");
  }
  return res;
}

}  // namespace handsim
