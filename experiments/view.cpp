#include "experiments/view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>
#include <unistd.h>

#include "experiments/child_process.h"
#include "model/data_files.h"
#include "contact/contact_force.h"
#include "contact/contact_object.h"
#include "contact/convex_mesh.h"
#include "experiments/atomic_file.h"
#include "experiments/config.h"
#include "experiments/kinds/common.h"
#include "experiments/object_config.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace handsim {

namespace {

#ifndef HANDSIM_THREE_JS_DIR
#define HANDSIM_THREE_JS_DIR "/usr/share/javascript/three"
#endif

// A CSV file read whole: header, rows of fields, and where each row was.
struct CsvFile {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;  // 1-based line of each row
  /// Column index of `name`, or -1.
  int col(const std::string& name) const {
    auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  }
  /// Row r's field c as a number. Throws ViewError naming file:line and the column.
  double num(size_t r, int c) const {
    const std::string& f = rows[r][c];
    char* end = nullptr;
    const double v = std::strtod(f.c_str(), &end);
    if (f.empty() || *end != '\0')
      throw ViewError(path + ":" + std::to_string(lines[r]) + ": column " + header[c] + ": '" + f + "' is not a number");
    return v;
  }
};

// The fields of one CSV line, RFC 4180: a quoted field may hold commas, and "" in it is a quote.
std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (ch == '"' && quoted && i + 1 < line.size() && line[i + 1] == '"') out.back() += line[++i];
    else if (ch == '"') quoted = !quoted;
    else if (ch == ',' && !quoted) out.emplace_back();
    else if (ch != '\r') out.back() += ch;
  }
  return out;
}

// Reads a CSV file. Throws ViewError naming the file: unreadable, empty, a row of the wrong width.
CsvFile readCsv(const fs::path& path) {
  CsvFile f;
  f.path = path.string();
  std::ifstream in(path);
  if (!in) throw ViewError(f.path + ": cannot read (not a run folder, or the run did not write it)");
  std::string line;
  if (!std::getline(in, line) || line.empty()) throw ViewError(f.path + ": empty (no header row)");
  f.header = splitCsvLine(line);
  // every row as wide as the header
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    f.rows.push_back(splitCsvLine(line));
    f.lines.push_back(n);
    if (f.rows.back().size() != f.header.size())
      throw ViewError(f.path + ":" + std::to_string(n) + ": " + std::to_string(f.rows.back().size()) +
                      " fields, the header has " + std::to_string(f.header.size()));
  }
  return f;
}

// v with 6 significant digits, as text.
std::string formatDouble6(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Rounds to 6 significant digits: the page's data stays small (µm for a hand).
double r6(double v) {
  if (!std::isfinite(v)) return 0.0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return std::strtod(buf, nullptr);
}

// A pose as [px, py, pz, qx, qy, qz, qw] (three.js quaternion order).
json poseJson(const SimTK::Transform& X) {
  const SimTK::Quaternion q = X.R().convertRotationToQuaternion();
  const SimTK::Vec3& p = X.p();
  return {r6(p[0]), r6(p[1]), r6(p[2]), r6(q[1]), r6(q[2]), r6(q[3]), r6(q[0])};
}

// A convex hull as three.js buffer data: flat vertex and triangle lists.
json hullJson(const ConvexMesh& m, const SimTK::Vec3& scale) {
  json v = json::array(), t = json::array();
  for (const SimTK::Vec3& p : m.vertices_O)
    for (int i = 0; i < 3; ++i) v.push_back(r6(p[i] * scale[i]));
  for (const auto& tri : m.triangles)
    for (int i = 0; i < 3; ++i) t.push_back(tri[i]);
  return {{"vertices", v}, {"triangles", t}};
}

// One hand collision shape in its link frame: box, cylinder (along z), sphere or a mesh's hull.
json linkShapeJson(const CollisionShape& c) {
  json j{{"pose", poseJson(c.X_LG)}};
  switch (c.kind) {
    case CollisionShape::Kind::Box:
      j["type"] = "box", j["size"] = {c.box_size_m[0], c.box_size_m[1], c.box_size_m[2]};
      break;
    case CollisionShape::Kind::Cylinder:
      j["type"] = "cylinder", j["radius"] = c.radius_m, j["length"] = c.length_m;
      break;
    case CollisionShape::Kind::Sphere:
      j["type"] = "sphere", j["radius"] = c.radius_m;
      break;
    case CollisionShape::Kind::Mesh:
      j["type"] = "mesh";
      try {
        j.update(hullJson(convexHullOf(readMeshVertices(c.mesh_path, 1.0), c.mesh_path), c.mesh_scale));
      } catch (const std::invalid_argument& e) {
        throw ViewError(c.mesh_path + ": " + e.what());
      }
      break;
  }
  return j;
}

// A contact object's part in its object frame (pose X_OP): box, sphere, cylinder, hull.
json partJson(ObjectShape shape, const SimTK::Transform& X_OP, const SimTK::Vec3& half_m, double radius_m,
              double half_length_m, const std::shared_ptr<const ConvexMesh>& mesh) {
  json j{{"pose", poseJson(X_OP)}};
  if (shape == ObjectShape::Box) j["type"] = "box", j["size"] = {2 * half_m[0], 2 * half_m[1], 2 * half_m[2]};
  if (shape == ObjectShape::Sphere) j["type"] = "sphere", j["radius"] = radius_m;
  if (shape == ObjectShape::Cylinder) j["type"] = "cylinder", j["radius"] = radius_m, j["length"] = 2 * half_length_m;
  if (shape == ObjectShape::ConvexMesh && mesh) j["type"] = "mesh", j.update(hullJson(*mesh, SimTK::Vec3(1)));
  return j;
}

// An object of the config, posed in World; a half-space becomes a square plate of side extent_m.
json objectJson(const ObjectConfig& o, double extent_m) {
  const ContactObjectSpec s = toContactObjectSpec(o);
  json parts = json::array();
  if (s.shape == ObjectShape::HalfSpace)
    parts.push_back(partJson(ObjectShape::Box, SimTK::Transform(SimTK::Vec3(0, 0, -0.0005)),
                             SimTK::Vec3(extent_m / 2, extent_m / 2, 0.0005), 0, 0, nullptr));
  else if (s.shape == ObjectShape::Union)
    for (const ContactObjectPart& p : s.parts)
      parts.push_back(partJson(p.shape, p.X_OP, p.box_half_extents_m, p.radius_m, p.cylinder_half_length_m, p.mesh));
  else
    parts.push_back(partJson(s.shape, SimTK::Transform(), s.box_half_extents_m, s.radius_m, s.cylinder_half_length_m, s.mesh));
  return {{"name", o.name}, {"shape", o.shape}, {"fixed", o.fixed}, {"pose", poseJson(s.X_WO)}, {"parts", parts}};
}

// A contact arrow: where, the unit direction of the force on the object, and its signed size.
struct Arrow {
  SimTK::Vec3 p_W{0}, d_W{0};
  double fn_N = 0;
  std::string name;
};

// One sample of the page: its time (or grasp rank), every drawn link's X_WL, the arrows.
struct Frame {
  double t = 0;
  std::vector<SimTK::Transform> X_WL;
  std::vector<Arrow> arrows;
  std::vector<SimTK::Transform> X_WO;  // poses of the objects whose motion the run recorded (kind arm), else empty
};

// Everything the page draws, before it becomes JSON.
struct ViewData {
  std::string kind, time_label = "t (s)";
  std::vector<int> drawn_links;  // indices into model.links() of the links with geometry
  std::vector<Frame> frames;
  std::string warning;           // shown on the page (e.g. free objects drawn at their initial pose)
  json extra_objects = json::array();  // objects a kind places itself (the tendon kind's cylinder)
};

// The model a kind builds from the config (plan: the hand frame is World); contacts of a trajectory run.
struct ViewModel {
  std::shared_ptr<const HandDescription> desc;
  std::unique_ptr<HandModel> model;
  std::unique_ptr<ContactModel> contacts;
  std::vector<std::string> pair_names;  // trajectory.csv's <pair>_fn_N prefixes, pair order
};

// Builds the run's hand as its kind does, finalized. Throws ConfigError / ModelError.
ViewModel buildViewModel(const Config& cfg) {
  ViewModel vm;
  vm.desc = handDescription(cfg);
  ModelOptions mo = modelOptions(cfg.hand);
  if (cfg.kind == "plan") mo.X_WRoot = SimTK::Transform();
  vm.model = std::make_unique<HandModel>(*vm.desc, mo);
  // the trajectory kind's contact pairs, named as its columns
  if (cfg.kind == "trajectory" && !cfg.objects.empty() && !cfg.contacts.empty()) {
    std::vector<ContactObjectSpec> objs;
    for (const auto& o : cfg.objects) objs.push_back(toContactObjectSpec(o));
    std::vector<ContactPointSpec> pts;
    for (const auto& c : cfg.contacts) pts.push_back({c.name, c.link, toVec3(c.point_m), c.radius_m});
    vm.contacts = std::make_unique<ContactModel>(*vm.model, objs, pts, contactOptions(cfg.contact_model));
    for (const auto& p : vm.contacts->points())
      for (const auto& o : vm.contacts->objects())
        vm.pair_names.push_back(objs.size() == 1 ? p.name : p.name + "_" + o.spec.name);
  }
  vm.model->finalize();
  return vm;
}

// X_WL of the drawn links at state s (realized to Position), each first moved by X_WH.
std::vector<SimTK::Transform> linkPoses(const HandModel& model, const SimTK::State& s, const std::vector<int>& drawn,
                                        const SimTK::Transform& X_WH = SimTK::Transform()) {
  std::vector<SimTK::Transform> out;
  for (int l : drawn) {
    const LinkInfo& li = model.links()[l];
    out.push_back(X_WH * model.matter().getMobilizedBody(li.mobod).getBodyTransform(s) * li.X_BL);
  }
  return out;
}

// Sample rows to draw: at most max evenly spaced, plus the row `keep` (the peak force).
std::vector<size_t> pickRows(size_t n, int max, long keep) {
  std::vector<size_t> rows;
  const size_t stride = max > 0 && n > static_cast<size_t>(max) ? (n + max - 1) / max : 1;
  for (size_t r = 0; r < n; r += stride) rows.push_back(r);
  if (n > 0 && rows.back() != n - 1) rows.push_back(n - 1);
  if (keep >= 0 && !std::binary_search(rows.begin(), rows.end(), static_cast<size_t>(keep))) {
    rows.push_back(keep);
    std::sort(rows.begin(), rows.end());
  }
  return rows;
}

// The column of every moving joint's q in trajectory.csv. Throws ViewError naming the missing one.
std::vector<std::pair<int, int>> jointColumns(const HandModel& model, const CsvFile& csv) {
  std::vector<std::pair<int, int>> out;  // (q index, column)
  for (const JointInfo& j : model.joints()) {
    if (j.q_index < 0) continue;
    const std::string name = j.name + (j.type == JointType::Prismatic ? "_q_m" : "_q_rad");
    const int c = csv.col(name);
    if (c < 0) throw ViewError(csv.path + ": no column " + name + " (the run's hand has joint " + j.name + ")");
    out.emplace_back(j.q_index, c);
  }
  return out;
}

// The row with the largest |normal force| over the given columns, or -1 if every force is 0.
long peakRow(const CsvFile& csv, const std::vector<int>& fn_cols) {
  long best = -1;
  double peak = 0;
  for (size_t r = 0; r < csv.rows.size(); ++r)
    for (int c : fn_cols)
      if (std::abs(csv.num(r, c)) > peak) peak = std::abs(csv.num(r, c)), best = static_cast<long>(r);
  return best;
}

// dir/<stem>.csv, or the <stem>.partial.csv of a failed run when only that exists.
fs::path completeOrPartial(const fs::path& dir, const std::string& stem) {
  const fs::path partial = dir / (stem + ".partial.csv");
  return !fs::exists(dir / (stem + ".csv")) && fs::exists(partial) ? partial : dir / (stem + ".csv");
}

// Trajectory, grasp, teleop, tendon: FK at every drawn row; trajectory contacts from the fn columns.
void trajectoryFrames(const ViewModel& vm, const CsvFile& csv, const ViewOptions& opt, ViewData& out,
                      std::vector<size_t>& rows) {
  const HandModel& model = *vm.model;
  const int tcol = csv.col("time_s");
  if (tcol < 0) throw ViewError(csv.path + ": no column time_s");
  const auto qcols = jointColumns(model, csv);
  std::vector<int> fn_cols;
  for (const std::string& n : vm.pair_names) {
    const int c = csv.col(n + "_fn_N");
    if (c < 0) throw ViewError(csv.path + ": no column " + n + "_fn_N (contact '" + n + "' of the config)");
    fn_cols.push_back(c);
  }
  rows = pickRows(csv.rows.size(), opt.max_frames, peakRow(csv, fn_cols));
  SimTK::State s = model.makeState();
  for (size_t r : rows) {
    for (const auto& [qi, c] : qcols) s.updQ()[qi] = csv.num(r, c);
    model.system().realize(s, vm.contacts ? SimTK::Stage::Velocity : SimTK::Stage::Position);
    Frame f;
    f.t = csv.num(r, tcol);
    f.X_WL = linkPoses(model, s, out.drawn_links);
    // where each pair touches (the hand sphere's deepest point) and the force on the object (-n_W)
    if (vm.contacts) {
      const std::vector<ContactReport> rep = vm.contacts->report(s);
      for (size_t k = 0; k < rep.size(); ++k)
        if (const double fn = csv.num(r, fn_cols[k]); fn != 0)
          f.arrows.push_back({rep[k].p_WContact, -rep[k].n_W, fn, vm.pair_names[k]});
    }
    out.frames.push_back(std::move(f));
  }
}

// Grasp kind: contacts.csv (object frame: p_O, inward n_O, fn_N) onto the frame nearest in time.
void graspArrows(const fs::path& dir, const Config& cfg, ViewData& out) {
  const CsvFile c = readCsv(completeOrPartial(dir, "contacts"));
  const char* names[] = {"time_s", "px_O_m", "py_O_m", "pz_O_m", "nx_O", "ny_O", "nz_O", "fn_N"};
  int col[8];
  for (int i = 0; i < 8; ++i)
    if ((col[i] = c.col(names[i])) < 0) throw ViewError(c.path + ": no column " + std::string(names[i]));
  const int point_col = c.col("point");
  const SimTK::Transform X_WO = toContactObjectSpec(cfg.objects.at(0)).X_WO;
  for (size_t r = 0; r < c.rows.size(); ++r) {
    const double t = c.num(r, col[0]);
    // the frame of this row's sample (contacts.csv has a row block per sample)
    auto it = std::lower_bound(out.frames.begin(), out.frames.end(), t, [](const Frame& f, double v) { return f.t < v; });
    if (it == out.frames.end() || std::abs(it->t - t) > 1e-9 * std::max(1.0, std::abs(t))) continue;
    const SimTK::Vec3 p_O(c.num(r, col[1]), c.num(r, col[2]), c.num(r, col[3]));
    const SimTK::Vec3 n_O(c.num(r, col[4]), c.num(r, col[5]), c.num(r, col[6]));
    it->arrows.push_back({X_WO * p_O, X_WO.R() * n_O, c.num(r, col[7]), point_col >= 0 ? c.rows[r][point_col] : ""});
  }
}

// Plan kind: one frame per ranked grasp of grasps.csv, the hand at X_WO X_OH with its closed q.
void planFrames(const fs::path& dir, const Config& cfg, const ViewModel& vm, ViewData& out) {
  const CsvFile g = readCsv(dir / "grasps.csv");
  const HandModel& model = *vm.model;
  const char* xs[] = {"tx_m", "ty_m", "tz_m", "axis_theta_rad", "axis_phi_rad", "angle_rad"};
  int xc[6];
  for (int i = 0; i < 6; ++i)
    if ((xc[i] = g.col(xs[i])) < 0) throw ViewError(g.path + ": no column " + std::string(xs[i]));
  std::vector<int> qc;
  for (const std::string& n : actuatedNames(model)) {
    qc.push_back(g.col(n + "_closed_q"));
    if (qc.back() < 0) throw ViewError(g.path + ": no column " + n + "_closed_q");
  }
  const SimTK::Transform X_WO = toContactObjectSpec(cfg.objects.at(0)).X_WO;
  SimTK::State s = model.makeState();
  out.time_label = "grasp rank";
  for (size_t r = 0; r < g.rows.size(); ++r) {
    double x[6];
    for (int i = 0; i < 6; ++i) x[i] = g.num(r, xc[i]);
    const SimTK::Vec3 u(std::sin(x[3]) * std::cos(x[4]), std::sin(x[3]) * std::sin(x[4]), std::cos(x[3]));
    const SimTK::Transform X_OH(SimTK::Rotation(x[5], SimTK::UnitVec3(u)), SimTK::Vec3(x[0], x[1], x[2]));
    SimTK::Vector qa(static_cast<int>(qc.size()));
    for (size_t a = 0; a < qc.size(); ++a) qa[static_cast<int>(a)] = g.num(r, qc[a]);
    setActuatedQ(model, s, qa);
    model.system().realize(s, SimTK::Stage::Position);
    out.frames.push_back({static_cast<double>(r + 1), linkPoses(model, s, out.drawn_links, X_WO * X_OH), {}});
  }
  if (out.frames.empty()) throw ViewError(g.path + ": no grasps (the planner kept none)");
}

// Tendon kind: the cylinder of tendon_grasp.json, and per phalanx an arrow at its point of application
// (<finger>_phalanx<i>_p_*_W_m) along its inner-face normal +z of <finger>_link<i> (force on the cylinder).
void tendonExtras(const fs::path& dir, const HandModel& model, const CsvFile& csv, const std::vector<size_t>& rows,
                  ViewData& out) {
  std::ifstream in(dir / "tendon_grasp.json");
  const json j = in ? json::parse(in, nullptr, false) : json();
  if (j.is_object() && j.contains("cylinder")) {
    const json& c = j["cylinder"];
    const json pose = {c["p_WO_m"][0], c["p_WO_m"][1], c["p_WO_m"][2], c["q_WO_xyzw"][0], c["q_WO_xyzw"][1], c["q_WO_xyzw"][2], c["q_WO_xyzw"][3]};
    const json part = {{"type", "cylinder"}, {"radius", c["radius_m"]}, {"length", c["length_m"]}, {"pose", {0, 0, 0, 0, 0, 0, 1}}};
    out.extra_objects.push_back({{"name", "cylinder"}, {"shape", "cylinder"}, {"fixed", true}, {"pose", pose}, {"parts", {part}}});
  }
  // columns <finger>_phalanx<i>_fn_N -> (finger, i): the drawn link and the columns of its force and point
  for (const std::string& h : csv.header) {
    const size_t at = h.find("_phalanx");
    if (at == std::string::npos || h.size() < 5 || h.compare(h.size() - 5, 5, "_fn_N") != 0) continue;
    const std::string stem = h.substr(0, h.size() - 5), link = h.substr(0, at) + "_link" + h.substr(at + 8, h.size() - 5 - at - 8);
    const int fn = csv.col(h), px = csv.col(stem + "_p_x_W_m"), py = csv.col(stem + "_p_y_W_m"), pz = csv.col(stem + "_p_z_W_m");
    auto drawn = std::find_if(out.drawn_links.begin(), out.drawn_links.end(), [&](int l) { return model.links()[l].name == link; });
    if (px < 0 || py < 0 || pz < 0 || drawn == out.drawn_links.end()) continue;
    const size_t li = static_cast<size_t>(drawn - out.drawn_links.begin());
    for (size_t k = 0; k < rows.size(); ++k)
      if (const double f = csv.num(rows[k], fn); f != 0)
        out.frames[k].arrows.push_back({SimTK::Vec3(csv.num(rows[k], px), csv.num(rows[k], py), csv.num(rows[k], pz)),
                                        out.frames[k].X_WL[li].R().z(), f, stem});
  }
}

// The trajectory file a run wrote: meta.json's name for it (trajectory.partial.csv if it failed).
fs::path trajectoryFile(const fs::path& dir) {
  std::ifstream in(dir / "meta.json");
  if (in) {
    try {
      const json meta = json::parse(in);
      if (meta.contains("files") && meta["files"].contains("trajectory.csv"))
        return dir / meta["files"]["trajectory.csv"].get<std::string>();
    } catch (const json::exception& e) {
      throw ViewError((dir / "meta.json").string() + ": not valid JSON (" + e.what() + ")");
    }
  }
  return completeOrPartial(dir, "trajectory");
}

// The object's pose per frame when trajectory.csv records it (kind arm: object_x_m ... object_yaw_rad).
void recordedObjectPoses(const CsvFile& csv, const std::vector<size_t>& rows, ViewData& d) {
  std::vector<int> c;
  for (const char* n : {"object_x_m", "object_y_m", "object_z_m", "object_roll_rad", "object_pitch_rad", "object_yaw_rad"})
    c.push_back(csv.col(n));
  if (std::find(c.begin(), c.end(), -1) != c.end()) return;
  for (size_t k = 0; k < rows.size(); ++k) {
    const size_t r = rows[k];
    d.frames[k].X_WO = {poseOf({csv.num(r, c[0]), csv.num(r, c[1]), csv.num(r, c[2])}, {csv.num(r, c[3]), csv.num(r, c[4]), csv.num(r, c[5])})};
  }
}

// Largest |fn| of all frames and the frame's time.
std::pair<double, double> peakForce(const ViewData& d) {
  double peak = 0, t = 0;
  for (const Frame& f : d.frames)
    for (const Arrow& a : f.arrows)
      if (std::abs(a.fn_N) > peak) peak = std::abs(a.fn_N), t = f.t;
  return {peak, t};
}

// The page's data: links (shapes in L), objects (in W), frames (X_WL, arrows), scale, legend.
json viewJson(const ViewData& d, const HandModel& model, const Config& cfg, const ViewSummary& sum,
              const std::string& title) {
  json links = json::array();
  for (int l : d.drawn_links) {
    json shapes = json::array();
    for (const CollisionShape& c : model.description().links[model.description().findLink(model.links()[l].name)].collisions)
      shapes.push_back(linkShapeJson(c));
    links.push_back({{"name", model.links()[l].name}, {"shapes", shapes}});
  }
  json objects = json::array();
  for (const ObjectConfig& o : cfg.objects) objects.push_back(objectJson(o, 0.2));
  for (const json& o : d.extra_objects) objects.push_back(o);
  json frames = json::array();
  for (const Frame& f : d.frames) {
    json poses = json::array(), arrows = json::array();
    for (const SimTK::Transform& X : f.X_WL) poses.push_back(poseJson(X));
    for (const Arrow& a : f.arrows)
      arrows.push_back({r6(a.p_W[0]), r6(a.p_W[1]), r6(a.p_W[2]), r6(a.d_W[0]), r6(a.d_W[1]), r6(a.d_W[2]), a.fn_N, a.name});
    json frame = {{"t", f.t}, {"links", poses}, {"arrows", arrows}};
    if (!f.X_WO.empty()) {
      json objs = json::array();
      for (const SimTK::Transform& X : f.X_WO) objs.push_back(poseJson(X));
      frame["objects"] = objs;
    }
    frames.push_back(frame);
  }
  return {{"title", title}, {"kind", d.kind}, {"time_label", d.time_label}, {"warning", d.warning},
          {"force_scale_m_per_N", sum.force_scale_m_per_N}, {"peak_fn_N", sum.peak_fn_N}, {"peak_time_s", sum.peak_time_s},
          {"links", links}, {"objects", objects}, {"frames", frames}};
}

// Text of a file the page inlines. Throws ViewError naming it (and what provides it).
std::string readAsset(const fs::path& p, const std::string& provider) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw ViewError(p.string() + ": not found (" + provider + ")");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Replaces the one `marker` in text by `value`. Throws ViewError if the template lacks it.
void fill(std::string& text, const std::string& marker, const std::string& value, const std::string& source) {
  const size_t at = text.find(marker);
  if (at == std::string::npos) throw ViewError(source + ": no " + marker + " in the template");
  text.replace(at, marker.size(), value);
}

// The page: the template with three.js, OrbitControls and the data inlined.
std::string pageHtml(const json& data, const ViewOptions& opt) {
  const char* env = std::getenv("HANDSIM_THREE_JS_DIR");
  const fs::path three = !opt.three_js_dir.empty() ? opt.three_js_dir : env ? env : HANDSIM_THREE_JS_DIR;
  const std::string deb = "Debian package libjs-three: scripts/setup.sh installs it";
  const fs::path tpl = dataFile("experiments/view_template.html");
  std::string html = readAsset(tpl, "the handsim source tree");
  std::string payload = data.dump();
  // no '<' at all inside the script element: "</script>" would end it and "<!--" would hide the
  // rest of the page; JSON text has '<' only inside strings, where \u003c is the same character
  for (size_t at = 0; (at = payload.find('<', at)) != std::string::npos; at += 6) payload.replace(at, 1, "\\u003c");
  fill(html, "/*@THREE_JS@*/", readAsset(three / "three.min.js", deb), tpl.string());
  fill(html, "/*@ORBIT_CONTROLS@*/", readAsset(three / "examples/js/controls/OrbitControls.js", deb), tpl.string());
  fill(html, "/*@VIEW_DATA@*/", payload, tpl.string());
  return html;
}

}  // namespace

ViewSummary writeRunView(const std::string& run_dir, const ViewOptions& opt) {
  const fs::path dir(run_dir);
  if (!fs::is_directory(dir)) throw ViewError(run_dir + ": no such run folder");
  if (!fs::exists(dir / "config.yaml"))
    throw ViewError((dir / "config.yaml").string() + ": not found (a run folder of `handsim run` has it; a sweep's runs are in DIR/runs/<id>)");
  const Config cfg = loadConfig((dir / "config.yaml").string());
  // kind pipeline: the view of its best executed grasp (hand relative to the estimate, the true object), else of its plan
  if (cfg.kind == "pipeline") {
    const fs::path exec = dir / "plan" / "execute" / "rank_1", plan = dir / "plan";
    const fs::path sub = fs::exists(exec / "config.yaml") ? exec : plan;
    if (!fs::exists(sub / "config.yaml"))
      throw ViewError((plan / "config.yaml").string() + ": not found (kind pipeline plans only when it sees the object; see meta.json's verdict)");
    ViewSummary sum = writeRunView(sub.string(), opt);
    std::ifstream in(sum.html_path, std::ios::binary);
    writeFileAtomic((dir / "view.html").string(), std::string(std::istreambuf_iterator<char>(in), {}));
    sum.html_path = (dir / "view.html").string();
    return sum;
  }
  const ViewModel vm = buildViewModel(cfg);
  ViewData d;
  d.kind = cfg.kind;
  for (size_t l = 0; l < vm.model->links().size(); ++l)
    if (!vm.desc->links[vm.desc->findLink(vm.model->links()[l].name)].collisions.empty()) d.drawn_links.push_back(static_cast<int>(l));
  // the samples: grasps of a plan, FK of trajectory.csv's rows for every other kind
  if (cfg.kind == "plan") {
    planFrames(dir, cfg, vm, d);
  } else {
    std::vector<size_t> rows;
    const CsvFile csv = readCsv(trajectoryFile(dir));
    if (csv.rows.empty()) throw ViewError(csv.path + ": no samples");
    trajectoryFrames(vm, csv, opt, d, rows);
    if (cfg.kind == "grasp") graspArrows(dir, cfg, d);
    if (cfg.kind == "tendon") tendonExtras(dir, *vm.model, csv, rows, d);
    recordedObjectPoses(csv, rows, d);
  }
  for (const ObjectConfig& o : cfg.objects)
    if (!o.fixed && (d.frames.empty() || d.frames.front().X_WO.empty()))
      d.warning = "free objects are drawn at their initial pose (the run does not record their motion)";
  ViewSummary sum;
  sum.kind = cfg.kind;
  sum.frames = static_cast<int>(d.frames.size());
  sum.links = static_cast<int>(d.drawn_links.size());
  sum.objects = static_cast<int>(cfg.objects.size() + d.extra_objects.size());
  std::tie(sum.peak_fn_N, sum.peak_time_s) = peakForce(d);
  sum.force_scale_m_per_N = opt.force_scale_m_per_N > 0 ? opt.force_scale_m_per_N : sum.peak_fn_N > 0 ? 0.04 / sum.peak_fn_N : 0.0;
  sum.html_path = (dir / "view.html").string();
  const json data = viewJson(d, *vm.model, cfg, sum, fs::absolute(dir).lexically_normal().filename().string());
  writeFileAtomic(sum.html_path, pageHtml(data, opt));
  return sum;
}

namespace {

// Standard base64 (RFC 4648) to bytes; stops at '=' or any character outside the alphabet.
std::string base64Decode(const std::string& in) {
  static const std::string abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned buf = 0;
  int bits = 0;
  for (char ch : in) {
    const size_t v = abc.find(ch);
    if (v == std::string::npos) break;
    buf = (buf << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) out += static_cast<char>((buf >> (bits -= 8)) & 0xff);
  }
  return out;
}

// The headless Chromium argument vector of the view's renders (no shell: paths are only arguments).
std::vector<std::string> chromiumArgs(int width_px, int height_px) {
  const char* env = std::getenv("HANDSIM_CHROMIUM");
  return {env ? env : "chromium", "--headless", "--no-sandbox", "--use-gl=swiftshader", "--enable-unsafe-swiftshader",
          "--hide-scrollbars", "--disable-background-networking", "--disable-component-update", "--disable-sync",
          "--no-first-run", "--window-size=" + std::to_string(width_px) + "," + std::to_string(height_px)};
}

// file:// URL of a local file, its path percent-encoded (a '#', '%', '?' or space is then only a name).
std::string fileUrl(const std::string& path) {
  static const char* hex = "0123456789ABCDEF";
  std::string url = "file://";
  for (unsigned char c : fs::absolute(path).string()) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~') {
      url += static_cast<char>(c);
    } else {
      url += '%';
      url += hex[c >> 4];
      url += hex[c & 15];
    }
  }
  return url;
}

const char* kChromiumHint = "Debian package chromium, installed by scripts/setup.sh; HANDSIM_CHROMIUM names another binary";

}  // namespace

void recordViewMp4(const std::string& html_path, const std::string& mp4_path, int frames, double duration_s, int width_px,
                   int height_px) {
  const fs::path tmp = fs::temp_directory_path() / ("handsim_view_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  const std::string url = fileUrl(html_path) + "#record=" + std::to_string(frames) +
                          "&w=" + std::to_string(width_px) + "&h=" + std::to_string(height_px);
  const std::string dom = (tmp / "dom.html").string();
  // one browser run renders every frame into the page's #record element
  std::vector<std::string> argv = chromiumArgs(width_px, height_px);
  argv.insert(argv.end(), {"--virtual-time-budget=60000", "--dump-dom", url});
  const std::string text = runProcess(argv, {dom, true}) == 0 ? readAsset(dom, kChromiumHint) : "";
  const size_t a = text.find("<pre id=\"record\""), b = text.find("</pre>", a);
  if (a == std::string::npos || b == std::string::npos) throw ViewError(html_path + ": headless Chromium rendered no frames (" + kChromiumHint + ")");
  // data:image/png;base64,... one a line -> f0000.png ...
  std::istringstream lines(text.substr(a, b - a));
  std::string line;
  int n = 0;
  for (; std::getline(lines, line);) {
    const size_t c = line.find("base64,");
    if (c == std::string::npos) continue;
    char name[32];
    std::snprintf(name, sizeof name, "f%04d.png", n++);
    std::ofstream((tmp / name).string(), std::ios::binary) << base64Decode(line.substr(c + 7));
  }
  const std::string fps = formatDouble6(n / duration_s);
  // "file:" keeps an output name starting with '-' or holding ':' a plain file for ffmpeg
  const std::vector<std::string> enc = {"ffmpeg", "-y", "-loglevel", "error", "-framerate", fps, "-i", (tmp / "f%04d.png").string(),
                                        "-c:v", "libx264", "-pix_fmt", "yuv420p", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                        "file:" + fs::absolute(mp4_path).string()};
  const int rc = n > 0 ? runProcess(enc) : 1;
  fs::remove_all(tmp);
  if (rc != 0 || !fs::exists(mp4_path))
    throw ViewError(mp4_path + ": ffmpeg did not write it from " + std::to_string(n) + " frames (Debian package ffmpeg, installed by scripts/setup.sh)");
}

void screenshotView(const std::string& html_path, const std::string& fragment, const std::string& png_path,
                    int width_px, int height_px) {
  const std::string url = fileUrl(html_path) + "#" + (fragment.empty() ? "" : fragment + "&") +
                          "w=" + std::to_string(width_px) + "&h=" + std::to_string(height_px);
  std::vector<std::string> argv = chromiumArgs(width_px, height_px);
  argv.insert(argv.end(), {"--virtual-time-budget=5000", "--screenshot=" + fs::absolute(png_path).string(), url});
  std::error_code ec;
  fs::remove(png_path, ec);
  const int rc = runProcess(argv, {"/dev/null", true});
  if (rc != 0 || !fs::exists(png_path))
    throw ViewError(png_path + ": headless Chromium did not write it (" + kChromiumHint + ")");
}

}  // namespace handsim
