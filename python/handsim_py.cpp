// handsim._core: the C++ API bound with pybind11 (docs/python.md). The Python package
// (python/handsim/__init__.py) builds the user-facing API on these functions:
//   _run: config (path, YAML text or a YAML tree from Python values) + dotted overrides
//         -> the same checks and runExperiment as `handsim run` (GIL released while it runs)
//   read_csv: a CSV file -> numpy columns (parsed in C++, no per-row Python objects)
//   Model: a HandModel with one scratch State (fk, Jacobians, mass matrix, gravity)
//   grasp_quality: the L1 grasp wrench space of contacts given as arrays
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Dense>
#include <charconv>
#include <cstring>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "contact/grasp_wrench_space.h"
#include "experiments/atomic_file.h"
#include "experiments/config.h"
#include "experiments/output_folder.h"
#include "experiments/runner.h"
#include "experiments/stop_signal.h"
#include "model/hand_model.h"
#include "model/model_error.h"
#include "model/simbody.h"
#include "model/urdf_loader.h"

namespace py = pybind11;

namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// ---------------------------------------------------------------- Python values -> YAML

// A Python value as a YAML node: dict -> map, list/tuple -> sequence, None -> null, bool ->
// true/false, int -> its digits, float -> repr (shortest round-trip text, as a sweep's
// values), str -> the scalar as written. numpy scalars and arrays go through .tolist().
YAML::Node toYaml(const py::handle& v, const std::string& where) {
  if (v.is_none()) return YAML::Node(YAML::NodeType::Null);
  if (py::isinstance<py::bool_>(v)) return YAML::Node(v.cast<bool>() ? "true" : "false");
  if (py::isinstance<py::str>(v)) return YAML::Node(v.cast<std::string>());
  if (py::isinstance<py::int_>(v)) return YAML::Node(py::str(v).cast<std::string>());
  if (py::isinstance<py::float_>(v)) return YAML::Node(py::repr(v).cast<std::string>());
  if (py::isinstance<py::dict>(v)) {
    YAML::Node n(YAML::NodeType::Map);
    for (const auto& kv : v.cast<py::dict>()) {
      const std::string key = py::str(kv.first).cast<std::string>();
      n[key] = toYaml(kv.second, where.empty() ? key : where + "." + key);
    }
    return n;
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    YAML::Node n(YAML::NodeType::Sequence);
    size_t i = 0;
    for (const auto& e : v) n.push_back(toYaml(e, where + "." + std::to_string(i++)));
    return n;
  }
  if (py::hasattr(v, "tolist")) return toYaml(v.attr("tolist")(), where);  // numpy
  if (py::hasattr(v, "__fspath__")) return YAML::Node(py::str(v.attr("__fspath__")()).cast<std::string>());
  throw handsim::ConfigError("<dict>: " + (where.empty() ? std::string("(top level)") : where) + ": cannot express a " +
                             py::str(v.get_type().attr("__name__")).cast<std::string>() + " in YAML");
}

// ---------------------------------------------------------------- runs

// source_kind: "path" (config = a file path, loadConfig), "yaml" (YAML text), "tree" (a
// Python dict). Overrides: (dotted path, value) in order, applied with setConfigPath as a
// sweep applies its parameters. Then the CLI's output-folder check and runExperiment.
py::dict runConfig(const std::string& source_kind, const py::object& config, const std::string& out,
                   const std::vector<std::pair<std::string, py::object>>& overrides, bool force) {
  std::vector<std::pair<std::string, YAML::Node>> ov;
  for (const auto& [path, value] : overrides) ov.emplace_back(path, toYaml(value, path));
  YAML::Node tree;
  std::string source;
  if (source_kind == "path") {
    source = config.cast<std::string>();
  } else if (source_kind == "yaml") {
    source = "<string>";
    const std::string text = config.cast<std::string>();
    try {
      tree = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      throw handsim::ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
    }
  } else {
    source = "<dict>";
    tree = toYaml(config, "");
  }
  py::dict result;
  handsim::RunOutcome oc;
  bool sweep_present = false;
  {
    py::gil_scoped_release release;
    handsim::Config cfg;
    if (source_kind == "path" && ov.empty()) {
      cfg = handsim::loadConfig(source);  // what `handsim run CONFIG` reads
    } else {
      if (source_kind == "path") {
        tree = handsim::readConfigYaml(source);
        // a run's meta.json: its resolved config (as loadConfig)
        if (tree.IsMap() && tree["handsim_version"] && tree["config"] && tree["config"].IsMap()) tree = tree["config"];
      }
      for (const auto& [path, value] : ov) handsim::setConfigPath(tree, path, value);
      cfg = handsim::parseConfig(tree, source);
    }
    sweep_present = cfg.sweep.present;
    handsim::checkRunFolder(out, cfg, force);
    oc = handsim::runExperiment(cfg, out);
  }
  result["ok"] = oc.ok;
  result["status"] = oc.status;
  result["t_end_s"] = oc.t_end_s;
  result["reason"] = oc.reason;
  result["verdict"] = oc.verdict;
  result["wall_time_s"] = oc.wall_time_s;
  result["warnings"] = oc.warnings;
  result["sweep_ignored"] = sweep_present;
  return result;
}

// ---------------------------------------------------------------- CSV -> numpy

// Splits one CSV record (RFC 4180 quoting) starting at text[pos]; pos moves past its end.
std::vector<std::string> csvRecord(const std::string& text, size_t& pos) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  while (pos < text.size()) {
    const char c = text[pos++];
    if (quoted) {
      if (c == '"') {
        if (pos < text.size() && text[pos] == '"') { fields.back() += '"'; ++pos; }
        else quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c == '\n') {
      break;
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  return fields;
}

bool parseDouble(const char* b, const char* e, double& v) {
  if (b == e) return false;
  if (*b == '+') ++b;
  const auto r = std::from_chars(b, e, v);
  return r.ec == std::errc() && r.ptr == e;
}

// A CSV file as (header, columns): a column of numbers is a float64 array, any other a
// list of str. Numbers are parsed straight from the file's bytes (std::from_chars).
py::tuple readCsv(const std::string& path) {
  std::string text;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot open");
    std::ostringstream os;
    os << in.rdbuf();
    text = os.str();
  }
  size_t pos = 0;
  const std::vector<std::string> header = text.empty() ? std::vector<std::string>{} : csvRecord(text, pos);
  const size_t nc = header.size();
  // fast path: rows without quotes, parsed field by field into column vectors
  std::vector<std::vector<double>> num(nc);
  std::vector<std::vector<std::string>> str(nc);
  std::vector<bool> numeric(nc, true);
  size_t rows = 0;
  while (pos < text.size()) {
    if (text[pos] == '\n' || text[pos] == '\r') { ++pos; continue; }  // blank line
    const size_t eol = text.find('\n', pos);
    const size_t end = eol == std::string::npos ? text.size() : eol;
    std::vector<std::string> fields;
    const bool has_quote = std::memchr(text.data() + pos, '"', end - pos) != nullptr;
    if (has_quote) {
      fields = csvRecord(text, pos);
    } else {
      size_t b = pos;
      for (size_t i = pos; i <= end; ++i)
        if (i == end || text[i] == ',') {
          size_t e = i;
          if (e > b && text[e - 1] == '\r') --e;
          fields.emplace_back(text, b, e - b);
          b = i + 1;
        }
      pos = end + 1;
    }
    if (fields.size() != nc)
      throw std::runtime_error(path + ": row " + std::to_string(rows + 2) + " has " + std::to_string(fields.size()) +
                               " fields, the header " + std::to_string(nc));
    for (size_t c = 0; c < nc; ++c) {
      double v;
      if (numeric[c] && parseDouble(fields[c].data(), fields[c].data() + fields[c].size(), v)) {
        num[c].push_back(v);
      } else {
        if (numeric[c]) {  // the column turns out to be text: keep what was read as text
          numeric[c] = false;
          for (size_t r = 0; r < rows; ++r) str[c].push_back(std::string());  // replaced below
        }
        str[c].push_back(fields[c]);
      }
    }
    ++rows;
  }
  // a column that became text after some numbers: re-read it as text
  std::vector<size_t> redo;
  for (size_t c = 0; c < nc; ++c)
    if (!numeric[c] && !num[c].empty()) redo.push_back(c);
  if (!redo.empty()) {
    size_t p = 0;
    csvRecord(text, p);
    size_t r = 0;
    while (p < text.size() && r < rows) {
      if (text[p] == '\n' || text[p] == '\r') { ++p; continue; }
      const std::vector<std::string> f = csvRecord(text, p);
      for (size_t c : redo) str[c][r] = f[c];
      ++r;
    }
  }
  py::list cols;
  for (size_t c = 0; c < nc; ++c) {
    if (numeric[c]) {
      py::array_t<double> a(static_cast<py::ssize_t>(num[c].size()));
      if (!num[c].empty()) std::memcpy(a.mutable_data(), num[c].data(), num[c].size() * sizeof(double));
      cols.append(a);
    } else {
      cols.append(py::cast(str[c]));
    }
  }
  return py::make_tuple(header, cols);
}

// ---------------------------------------------------------------- models

Eigen::MatrixXd toEigen(const SimTK::Matrix& m) {
  Eigen::MatrixXd e(m.nrow(), m.ncol());
  for (int i = 0; i < m.nrow(); ++i)
    for (int j = 0; j < m.ncol(); ++j) e(i, j) = m(i, j);
  return e;
}

RowMatrix transform4(const SimTK::Transform& X) {
  RowMatrix T = RowMatrix::Identity(4, 4);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) T(i, j) = X.R().asMat33()(i, j);
    T(i, 3) = X.p()[i];
  }
  return T;
}

// A hand model and one scratch State (model vs state: docs/python.md). Every call sets q
// in that State, so one Model must not be used from two threads at once; the GIL is held
// throughout, which serialises calls from Python threads.
class PyModel {
 public:
  PyModel(const std::string& urdf, bool coupled, const std::string& inertia, const Eigen::Vector3d& gravity)
      : urdf_(urdf), coupled_(coupled) {
    handsim::UrdfOptions uo;
    uo.inertia = handsim::inertiaPolicyFromName(inertia);
    const handsim::HandDescription desc = handsim::loadUrdfFile(urdf, uo);
    warnings_ = desc.warnings;
    handsim::ModelOptions opt;
    opt.enforce_mimic = coupled;
    opt.gravity_W = SimTK::Vec3(gravity[0], gravity[1], gravity[2]);
    model_ = std::make_unique<handsim::HandModel>(desc, opt);
    model_->finalize();
    state_ = model_->makeState();
    S_ = toEigen(model_->couplingMatrix());
    g_ = gravity;
    for (int j : model_->actuatedJoints()) actuated_.push_back(model_->joints()[j].name);
    qa_ = SimTK::Vector(model_->numActuated(), 0.0);
  }

  int nq() const { return model_->numActuated(); }
  const std::vector<std::string>& actuated() const { return actuated_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  const std::string& urdf() const { return urdf_; }
  bool coupled() const { return coupled_; }
  double totalMass() const { return model_->totalMass(); }
  std::string summaryJson() const { return model_->summaryJson(); }

  std::vector<std::string> jointNames() const {
    std::vector<std::string> n;
    for (const auto& j : model_->joints()) n.push_back(j.name);
    return n;
  }
  std::vector<std::string> linkNames() const {
    std::vector<std::string> n;
    for (const auto& l : model_->links()) n.push_back(l.name);
    return n;
  }
  py::list jointInfo() const {
    py::list out;
    for (const auto& j : model_->joints()) {
      py::dict d;
      d["name"] = j.name;
      d["type"] = handsim::jointTypeName(j.type);
      d["parent"] = j.parent;
      d["child"] = j.child;
      d["actuated_index"] = j.actuated_index;
      d["coupled"] = j.coupled;
      d["leader"] = j.coupled ? py::object(py::str(model_->joints()[j.leader].name)) : py::object(py::none());
      d["multiplier"] = j.multiplier;
      d["offset"] = j.offset;
      d["has_limits"] = j.has_limits;
      d["lower"] = j.lower;
      d["upper"] = j.upper;
      d["effort"] = j.effort;
      d["damping"] = j.damping;
      out.append(d);
    }
    return out;
  }
  py::dict linkMasses() const {
    py::dict d;
    for (const auto& l : model_->links()) d[py::str(l.name)] = l.mass_kg;
    return d;
  }

  std::map<std::string, RowMatrix> fk(const Eigen::VectorXd& q) {
    setQ(q);
    std::map<std::string, RowMatrix> out;
    for (const auto& l : model_->links()) out.emplace(l.name, transform4(linkTransform(l)));
    return out;
  }

  RowMatrix linkPose(const std::string& link, const Eigen::VectorXd& q) {
    setQ(q);
    return transform4(linkTransform(model_->link(link)));
  }

  // d(point velocity)/d(qdot_a), 3 x nq; angular: [omega; v] (Simbody's order), 6 x nq; World.
  Eigen::MatrixXd jacobian(const std::string& link, const Eigen::Vector3d& p_L, const Eigen::VectorXd& q, bool angular) {
    setQ(q);
    const handsim::LinkInfo& l = model_->link(link);
    const SimTK::Vec3 p_B = l.X_BL * SimTK::Vec3(p_L[0], p_L[1], p_L[2]);
    SimTK::Matrix J;
    if (angular) {
      model_->matter().calcFrameJacobian(state_, l.mobod, p_B, J);
    } else {
      model_->matter().calcStationJacobian(state_, l.mobod, p_B, J);
    }
    return toEigen(J) * S_;
  }

  // S^T M S (nq x nq), kg m^2 / kg.
  Eigen::MatrixXd massMatrix(const Eigen::VectorXd& q) {
    setQ(q);
    SimTK::Matrix M;
    model_->matter().calcM(state_, M);
    return S_.transpose() * toEigen(M) * S_;
  }

  // The generalized force that holds the hand still against gravity: S^T (-J^T F_gravity)
  // (tau = M qddot + c + g), N m / N.
  Eigen::VectorXd gravity(const Eigen::VectorXd& q) {
    setQ(q);
    const SimTK::SimbodyMatterSubsystem& matter = model_->matter();
    SimTK::Vector_<SimTK::SpatialVec> F(matter.getNumBodies(), SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
    const SimTK::Vec3 g(g_[0], g_[1], g_[2]);
    for (SimTK::MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
      const SimTK::MobilizedBody& mb = matter.getMobilizedBody(b);
      const SimTK::MassProperties& mp = mb.getBodyMassProperties(state_);
      const SimTK::Vec3 r_G = mb.getBodyRotation(state_) * mp.getMassCenter();
      const SimTK::Vec3 f = mp.getMass() * g;
      F[b] = SimTK::SpatialVec(r_G % f, f);
    }
    SimTK::Vector tau;
    matter.multiplyBySystemJacobianTranspose(state_, F, tau);
    Eigen::VectorXd t(tau.size());
    for (int i = 0; i < tau.size(); ++i) t[i] = -tau[i];
    return S_.transpose() * t;
  }

  // The whole hand's mass center in World (m).
  Eigen::Vector3d centerOfMass(const Eigen::VectorXd& q) {
    setQ(q);
    const SimTK::Vec3 c = model_->matter().calcSystemMassCenterLocationInGround(state_);
    return {c[0], c[1], c[2]};
  }

  // Every mobility's q (followers on their couplings), in Simbody's order.
  Eigen::VectorXd fullQ(const Eigen::VectorXd& q) {
    setQ(q);
    const SimTK::Vector& Q = state_.getQ();
    Eigen::VectorXd e(Q.size());
    for (int i = 0; i < Q.size(); ++i) e[i] = Q[i];
    return e;
  }

  Eigen::MatrixXd couplingMatrix() const { return S_; }

 private:
  void setQ(const Eigen::VectorXd& q) {
    if (q.size() != nq())
      throw py::value_error("q has " + std::to_string(q.size()) + " entries; this model has " + std::to_string(nq()) +
                            " independent coordinates (Model.actuated)");
    for (int i = 0; i < nq(); ++i) qa_[i] = q[i];
    handsim::setActuatedQ(*model_, state_, qa_);
    model_->system().realize(state_, SimTK::Stage::Position);
  }
  SimTK::Transform linkTransform(const handsim::LinkInfo& l) const {
    return model_->matter().getMobilizedBody(l.mobod).getBodyTransform(state_) * l.X_BL;
  }

  std::string urdf_;
  bool coupled_;
  std::unique_ptr<handsim::HandModel> model_;
  SimTK::State state_;
  SimTK::Vector qa_;
  Eigen::MatrixXd S_;
  Eigen::Vector3d g_;
  std::vector<std::string> actuated_, warnings_;
};

// ---------------------------------------------------------------- grasp measures

py::dict graspQuality(const Eigen::MatrixXd& points, const Eigen::MatrixXd& normals, const Eigen::VectorXd& mu,
                      const Eigen::Vector3d& cog, double rho, int cone_edges, bool volume) {
  if (points.cols() != 3 || normals.cols() != 3 || points.rows() != normals.rows())
    throw py::value_error("points and normals must both be k x 3 arrays (got " + std::to_string(points.rows()) + "x" +
                          std::to_string(points.cols()) + " and " + std::to_string(normals.rows()) + "x" +
                          std::to_string(normals.cols()) + ")");
  if (mu.size() != points.rows()) throw py::value_error("mu must be one number or one per contact");
  std::vector<handsim::GraspContact> cs(static_cast<size_t>(points.rows()));
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    cs[i].p_O = points.row(i).transpose();
    cs[i].n_O = normals.row(i).transpose();
    cs[i].mu = mu[i];
  }
  handsim::GwsResult q;
  {
    py::gil_scoped_release release;
    handsim::GwsMeasures m;
    m.volume = volume;
    q = handsim::evaluateGrasp(cs, cog, rho, cone_edges, m);
  }
  py::dict d;
  d["epsilon"] = q.epsilon;
  d["volume"] = q.volume;
  d["force_closure"] = q.force_closure;
  d["min_facet_margin"] = q.min_facet_margin;
  d["worst_wrench"] = Eigen::VectorXd(q.worst_direction);
  d["num_wrenches"] = q.num_wrenches;
  d["num_facets"] = q.num_facets;
  d["affine_rank"] = q.affine_rank;
  d["degenerate_reason"] = q.degenerate_reason;
  d["cog"] = cog;
  d["rho"] = rho;
  return d;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "handsim C++ core (use the handsim package)";
  m.attr("__version__") = HANDSIM_VERSION;

  static py::exception<handsim::ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  static py::exception<handsim::ModelError> model_error(m, "ModelError", PyExc_ValueError);
  static py::exception<handsim::OutputFolderError> folder_error(m, "OutputFolderError", PyExc_OSError);
  static py::exception<handsim::OutputError> output_error(m, "OutputError", PyExc_OSError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const handsim::ConfigError& e) {
      config_error(e.what());
    } catch (const handsim::ModelError& e) {
      model_error(e.what());
    } catch (const handsim::OutputFolderError& e) {
      folder_error(e.what());
    } catch (const handsim::OutputError& e) {
      output_error(e.what());
    } catch (const handsim::Interrupted& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    }
  });

  m.def("_run", &runConfig, py::arg("source_kind"), py::arg("config"), py::arg("out"), py::arg("overrides"),
        py::arg("force"));
  m.def("read_csv", &readCsv, py::arg("path"), "A CSV file as (header, columns): numbers as float64 arrays.");
  m.def("_grasp_quality", &graspQuality, py::arg("points"), py::arg("normals"), py::arg("mu"), py::arg("cog"),
        py::arg("rho"), py::arg("cone_edges"), py::arg("volume"));

  py::class_<PyModel>(m, "Model")
      .def(py::init<const std::string&, bool, const std::string&, const Eigen::Vector3d&>(), py::arg("urdf"),
           py::arg("coupled") = true, py::arg("inertia") = "repair",
           py::arg("gravity") = Eigen::Vector3d(0, 0, -9.80665))
      .def_property_readonly("nq", &PyModel::nq)
      .def_property_readonly("actuated", &PyModel::actuated)
      .def_property_readonly("joints", &PyModel::jointNames)
      .def_property_readonly("links", &PyModel::linkNames)
      .def_property_readonly("joint_info", &PyModel::jointInfo)
      .def_property_readonly("link_masses", &PyModel::linkMasses)
      .def_property_readonly("total_mass", &PyModel::totalMass)
      .def_property_readonly("warnings", &PyModel::warnings)
      .def_property_readonly("urdf", &PyModel::urdf)
      .def_property_readonly("coupled", &PyModel::coupled)
      .def_property_readonly("coupling_matrix", &PyModel::couplingMatrix)
      .def("summary_json", &PyModel::summaryJson)
      .def("fk", &PyModel::fk, py::arg("q"))
      .def("link_pose", &PyModel::linkPose, py::arg("link"), py::arg("q"))
      .def("jacobian", &PyModel::jacobian, py::arg("link"), py::arg("point_L"), py::arg("q"), py::arg("angular") = false)
      .def("mass_matrix", &PyModel::massMatrix, py::arg("q"))
      .def("gravity", &PyModel::gravity, py::arg("q"))
      .def("center_of_mass", &PyModel::centerOfMass, py::arg("q"))
      .def("full_q", &PyModel::fullQ, py::arg("q"));
}
