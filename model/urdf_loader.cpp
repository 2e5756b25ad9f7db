#include "model/urdf_loader.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "model/inertia_repair.h"
#include "model/model_error.h"

namespace handsim {

const char* jointTypeName(JointType type) {
  switch (type) {
    case JointType::Revolute: return "revolute";
    case JointType::Continuous: return "continuous";
    case JointType::Prismatic: return "prismatic";
    case JointType::Fixed: return "fixed";
  }
  return "?";
}

InertiaPolicy inertiaPolicyFromName(const std::string& name) {
  if (name == "repair") return InertiaPolicy::Repair;
  if (name == "strict") return InertiaPolicy::Strict;
  throw std::invalid_argument("unknown inertia policy '" + name + "' (expected repair or strict)");
}

int HandDescription::findLink(const std::string& n) const {
  for (size_t i = 0; i < links.size(); ++i)
    if (links[i].name == n) return static_cast<int>(i);
  return -1;
}

int HandDescription::findJoint(const std::string& n) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == n) return static_cast<int>(i);
  return -1;
}

namespace {

// Collects urdfdom's console_bridge messages so they reach our exception text.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

std::mutex g_parse_mutex;  // console_bridge's handler is process-global

SimTK::Transform toTransform(const urdf::Pose& pose) {
  double qw, qx, qy, qz;
  pose.rotation.getQuaternion(qx, qy, qz, qw);
  SimTK::Rotation R(SimTK::Quaternion(qw, qx, qy, qz));
  return SimTK::Transform(R, SimTK::Vec3(pose.position.x, pose.position.y, pose.position.z));
}

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw ModelError(source + ": " + what);
}

std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

// XML attribute-value normalisation (XML 1.0 sec. 3.3.3, as for tokenized types):
// tabs and line breaks become spaces, leading/trailing spaces go. xacro output
// splits long values over lines; urdfdom's number parser rejects any of that.
std::string normaliseAttributeValues(const std::string& xml) {
  std::string out;
  out.reserve(xml.size());
  size_t i = 0;
  auto copyThrough = [&](const char* end) {  // copy up to and including `end`
    const size_t e = xml.find(end, i);
    const size_t stop = e == std::string::npos ? xml.size() : e + std::strlen(end);
    out.append(xml, i, stop - i);
    i = stop;
  };
  while (i < xml.size()) {
    if (xml.compare(i, 4, "<!--") == 0) copyThrough("-->");
    else if (xml.compare(i, 9, "<![CDATA[") == 0) copyThrough("]]>");
    else if (xml.compare(i, 2, "<?") == 0) copyThrough("?>");
    else if (xml[i] == '<') {
      // a tag: normalise each quoted value up to the closing '>'
      while (i < xml.size() && xml[i] != '>') {
        const char c = xml[i];
        if (c != '"' && c != '\'') {
          out += c;
          ++i;
          continue;
        }
        const size_t close = xml.find(c, i + 1);
        if (close == std::string::npos) break;  // malformed: left to the XML parser
        std::string v = xml.substr(i + 1, close - i - 1);
        for (char& ch : v)
          if (ch == '\t' || ch == '\n' || ch == '\r') ch = ' ';
        const size_t b = v.find_first_not_of(' '), e = v.find_last_not_of(' ');
        v = b == std::string::npos ? std::string() : v.substr(b, e - b + 1);
        out += c;
        out += v;
        out += c;
        i = close + 1;
      }
      if (i < xml.size()) out += xml[i++];
    } else {
      out += xml[i++];
    }
  }
  if (i < xml.size()) out.append(xml, i, std::string::npos);
  return out;
}

// The file a URDF mesh filename points at, or "" if it cannot be found.
std::string resolveMesh(const std::string& filename, const std::string& base_dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::string pkg_prefix = "package://", file_prefix = "file://";
  if (filename.rfind(pkg_prefix, 0) == 0) {
    const std::string rest = filename.substr(pkg_prefix.size());
    const size_t slash = rest.find('/');
    if (slash == std::string::npos) return "";
    const std::string pkg = rest.substr(0, slash), rel = rest.substr(slash + 1);
    const char* env = std::getenv("ROS_PACKAGE_PATH");
    std::stringstream dirs(env ? env : "");
    for (std::string dir; std::getline(dirs, dir, ':');) {
      if (dir.empty()) continue;
      // a directory holding the package, or the package directory itself
      if (fs::is_regular_file(fs::path(dir) / pkg / rel, ec)) return (fs::path(dir) / pkg / rel).string();
      if (fs::path(dir).filename() == pkg && fs::is_regular_file(fs::path(dir) / rel, ec))
        return (fs::path(dir) / rel).string();
    }
    return "";
  }
  fs::path p = filename.rfind(file_prefix, 0) == 0 ? fs::path(filename.substr(file_prefix.size())) : fs::path(filename);
  if (p.is_relative() && !base_dir.empty()) p = fs::path(base_dir) / p;
  return fs::is_regular_file(p, ec) ? p.string() : "";
}

std::string moments(const SimTK::Vec3& l) { return "(" + num(l[0]) + ", " + num(l[1]) + ", " + num(l[2]) + ")"; }

LinkSpec convertLink(const urdf::Link& link, const std::string& source, const std::string& base_dir,
                     const UrdfOptions& options, std::vector<std::string>& warnings,
                     std::vector<InertiaRepair>& repairs) {
  LinkSpec out;
  out.name = link.name;
  if (link.inertial) {
    const urdf::Inertial& in = *link.inertial;
    const std::string where = "link '" + link.name + "' <inertial>";
    if (!std::isfinite(in.mass) || in.mass <= 0)
      fail(source, where + "<mass value>: must be > 0, got " + num(in.mass));
    // I_Com in the inertial frame I, then re-expressed in the link frame L.
    for (double v : {in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz})
      if (!std::isfinite(v)) fail(source, where + "<inertia>: non-finite entry");
    SimTK::Mat33 I_I(in.ixx, in.ixy, in.ixz,
                     in.ixy, in.iyy, in.iyz,
                     in.ixz, in.iyz, in.izz);
    const std::string entries = "(ixx=" + num(in.ixx) + " iyy=" + num(in.iyy) + " izz=" + num(in.izz) +
                                " ixy=" + num(in.ixy) + " ixz=" + num(in.ixz) + " iyz=" + num(in.iyz) + ")";
    // principal moments λ: physical iff λ_i + λ_j ≥ λ_k (an all-zero tensor, a point mass, is)
    InertiaRepair rep;
    rep.link = link.name;
    const SimTK::Mat33 I_fixed = nearestPhysicalInertia(I_I, &rep.old_moments_kg_m2, &rep.new_moments_kg_m2);
    if (rep.new_moments_kg_m2 != rep.old_moments_kg_m2) {
      if (options.inertia == InertiaPolicy::Strict) {
        const double m1 = in.ixx, m2 = in.ixx * in.iyy - in.ixy * in.ixy, m3 = SimTK::det(I_I);
        if (!(m1 >= 0 && m2 >= 0 && m3 >= 0))
          fail(source, where + "<inertia>: tensor is not positive definite " + entries +
                           " (hand.inertia: repair makes it physical)");
        fail(source, where + "<inertia>: principal moments " + moments(rep.old_moments_kg_m2) +
                         " kg m^2 violate the triangle inequality " + entries + " (hand.inertia: repair makes it physical)");
      }
      rep.change_kg_m2 = (rep.new_moments_kg_m2 - rep.old_moments_kg_m2).norm();
      I_I = I_fixed;
      repairs.push_back(rep);
      warnings.push_back(source + ": " + where + "<inertia>: principal moments " + moments(rep.old_moments_kg_m2) +
                         " kg m^2 violate the triangle inequality; repaired to " + moments(rep.new_moments_kg_m2) +
                         " (nearest physical moments, same principal axes; change " + num(rep.change_kg_m2) + " kg m^2)");
    }
    const SimTK::Transform X_LI = toTransform(in.origin);
    const SimTK::Inertia I_Com_I{SimTK::SymMat33(I_I)};
    out.has_inertial = true;
    out.mass_kg = in.mass;
    out.p_LCom = X_LI.p();
    out.I_Com_L = I_Com_I.reexpress(~X_LI.R());
  }
  for (const auto& col : link.collision_array) {
    if (!col || !col->geometry) continue;
    CollisionShape s;
    s.X_LG = toTransform(col->origin);
    switch (col->geometry->type) {
      case urdf::Geometry::SPHERE:
        s.kind = CollisionShape::Kind::Sphere;
        s.radius_m = static_cast<const urdf::Sphere&>(*col->geometry).radius;
        break;
      case urdf::Geometry::BOX: {
        s.kind = CollisionShape::Kind::Box;
        const auto& d = static_cast<const urdf::Box&>(*col->geometry).dim;
        s.box_size_m = SimTK::Vec3(d.x, d.y, d.z);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        s.kind = CollisionShape::Kind::Cylinder;
        const auto& c = static_cast<const urdf::Cylinder&>(*col->geometry);
        s.radius_m = c.radius;
        s.length_m = c.length;
        break;
      }
      case urdf::Geometry::MESH: {
        s.kind = CollisionShape::Kind::Mesh;
        const auto& m = static_cast<const urdf::Mesh&>(*col->geometry);
        s.mesh_filename = m.filename;
        s.mesh_path = resolveMesh(s.mesh_filename, base_dir);
        s.mesh_scale = SimTK::Vec3(m.scale.x, m.scale.y, m.scale.z);
        break;
      }
    }
    // an unresolvable mesh: skipped (kinematics and dynamics do not need it)
    if (s.kind == CollisionShape::Kind::Mesh && s.mesh_path.empty()) {
      warnings.push_back(source + ": link '" + link.name + "' <collision><mesh filename='" + s.mesh_filename +
                         "'>: file not found, collision geometry skipped");
      continue;
    }
    out.collisions.push_back(s);
  }
  return out;
}

JointSpec convertJoint(const urdf::Joint& j, const std::string& source) {
  JointSpec out;
  out.name = j.name;
  out.parent = j.parent_link_name;
  out.child = j.child_link_name;
  out.X_PJ = toTransform(j.parent_to_joint_origin_transform);
  const std::string where = "joint '" + j.name + "'";
  switch (j.type) {
    case urdf::Joint::REVOLUTE: out.type = JointType::Revolute; break;
    case urdf::Joint::CONTINUOUS: out.type = JointType::Continuous; break;
    case urdf::Joint::PRISMATIC: out.type = JointType::Prismatic; break;
    case urdf::Joint::FIXED: out.type = JointType::Fixed; break;
    default:
      fail(source, where + ": type not supported (expected revolute, continuous, prismatic or fixed)");
  }
  if (out.type != JointType::Fixed) {
    SimTK::Vec3 a(j.axis.x, j.axis.y, j.axis.z);
    const double n = a.norm();
    if (!(n > 1e-12) || !std::isfinite(n)) fail(source, where + " <axis xyz>: must be a non-zero vector");
    out.axis_J = SimTK::UnitVec3(a / n, true);
  }
  if (j.limits && (out.type == JointType::Revolute || out.type == JointType::Prismatic)) {
    out.has_limits = true;
    out.lower = j.limits->lower;
    out.upper = j.limits->upper;
    if (!std::isfinite(out.lower) || !std::isfinite(out.upper))
      fail(source, where + " <limit>: lower/upper must be finite");
    if (out.lower > out.upper)
      fail(source, where + " <limit>: lower (" + num(out.lower) + ") > upper (" + num(out.upper) + ")");
  }
  if (j.limits) {
    out.effort = j.limits->effort;
    out.velocity = j.limits->velocity;
    if (out.effort < 0) fail(source, where + " <limit effort>: must be >= 0");
  }
  if (j.dynamics) {
    out.damping = j.dynamics->damping;
    out.friction = j.dynamics->friction;
    if (!(out.damping >= 0)) fail(source, where + " <dynamics damping>: must be >= 0");
  }
  if (j.mimic) {
    if (out.type == JointType::Fixed) fail(source, where + " <mimic>: a fixed joint cannot mimic");
    out.mimic.present = true;
    out.mimic.leader = j.mimic->joint_name;
    out.mimic.multiplier = j.mimic->multiplier;
    out.mimic.offset = j.mimic->offset;
    if (!std::isfinite(out.mimic.multiplier) || !std::isfinite(out.mimic.offset))
      fail(source, where + " <mimic>: multiplier/offset must be finite");
  }
  return out;
}


// The joints must form a tree: no joint whose parent is its child, no link with two parent
// joints, no chain of joints that comes back to a link (each named in the error).
void checkJointTree(const urdf::ModelInterface& model, const std::string& source) {
  // names reach CSV headers, JSON and the viewer's page: printable text only
  auto checkName = [&](const char* what, const std::string& name) {
    for (unsigned char c : name)
      if (c < 0x20 || c == 0x7f)
        fail(source, std::string(what) + " name with a control character (code " + std::to_string(c) + "): names must be printable text");
  };
  for (const auto& [name, l] : model.links_) checkName("link", name);
  for (const auto& [name, j] : model.joints_) checkName("joint", name);
  std::map<std::string, std::string> parent_joint_of;  // child link -> its joint
  for (const auto& [name, j] : model.joints_) {
    if (j->parent_link_name == j->child_link_name)
      fail(source, "joint '" + name + "': its parent and child are the same link '" + j->child_link_name + "'");
    const auto [it, fresh] = parent_joint_of.emplace(j->child_link_name, name);
    if (!fresh)
      fail(source, "link '" + j->child_link_name + "' has two parent joints, '" + it->second + "' and '" + name +
                       "': joints must form a tree");
  }
  // walk up from every link until a link known to reach a root; coming back to a link on
  // the walk is a loop (each link is walked over once: linear in the links)
  std::set<std::string> reaches_root;
  for (const auto& [start, first_joint] : parent_joint_of) {
    std::vector<std::string> walk{start};
    std::set<std::string> on_walk{start};
    std::string loop = first_joint;
    for (auto it = parent_joint_of.find(start); it != parent_joint_of.end() && !reaches_root.count(walk.back());) {
      const std::string& up = model.joints_.at(it->second)->parent_link_name;
      if (!on_walk.insert(up).second)
        fail(source, "joints form a loop through link '" + up + "' (joints " + loop + "): joints must form a tree");
      walk.push_back(up);
      it = parent_joint_of.find(up);
      if (it != parent_joint_of.end()) loop += ", " + it->second;
    }
    reaches_root.insert(walk.begin(), walk.end());
  }
}
}  // namespace

HandDescription parseUrdfString(const std::string& xml, const std::string& source, const std::string& base_dir,
                                const UrdfOptions& options) {
  urdf::ModelInterfaceSharedPtr model;
  {
    std::lock_guard<std::mutex> lock(g_parse_mutex);
    CapturingHandler handler;
    console_bridge::useOutputHandler(&handler);
    try {
      model = urdf::parseURDF(normaliseAttributeValues(xml));
    } catch (const std::exception& e) {
      console_bridge::restorePreviousOutputHandler();
      fail(source, std::string("invalid URDF: ") + e.what());
    }
    console_bridge::restorePreviousOutputHandler();
    if (!model)
      fail(source, "invalid URDF: " + (handler.messages.empty() ? std::string("parse failed")
                                                                 : handler.messages));
  }

  // urdfdom links hold their children by shared_ptr: a joint whose parent is its own
  // child makes a cycle that would never be freed. Break all links on the way out.
  struct TreeReleaser {
    urdf::ModelInterfaceSharedPtr& m;
    ~TreeReleaser() {
      for (auto& [name, l] : m->links_) {
        l->child_links.clear();
        l->child_joints.clear();
        l->parent_joint.reset();
      }
    }
  } releaser{model};

  // a bound on the size (a hand has tens of links; the checks below stay linear to quadratic)
  constexpr size_t kMaxLinks = 4096;
  if (model->links_.size() > kMaxLinks)
    fail(source, std::to_string(model->links_.size()) + " links: at most " + std::to_string(kMaxLinks) + " are accepted");
  HandDescription desc;
  desc.name = model->getName();
  desc.source = source;
  if (!model->getRoot()) fail(source, "no root link");
  desc.root_link = model->getRoot()->name;

  checkJointTree(*model, source);
  // Links and joints in tree order (parents first), depth-first from the root; an explicit
  // stack (no recursion), so a long chain cannot overflow ours.
  std::vector<std::pair<const urdf::Joint*, const urdf::Link*>> todo{{nullptr, model->getRoot().get()}};
  while (!todo.empty()) {
    const auto [joint, link] = todo.back();
    todo.pop_back();
    if (joint) desc.joints.push_back(convertJoint(*joint, source));
    desc.links.push_back(convertLink(*link, source, base_dir, options, desc.warnings, desc.inertia_repairs));
    for (auto j = link->child_joints.rbegin(); j != link->child_joints.rend(); ++j) {
      const auto child = model->getLink((*j)->child_link_name);
      if (!child) fail(source, "joint '" + (*j)->name + "': child link '" + (*j)->child_link_name + "' not found");
      todo.emplace_back(j->get(), child.get());
    }
  }
  // every link hangs from the root (a joint loop, e.g. parent == child, leaves some out)
  if (desc.links.size() != model->links_.size()) {
    for (const auto& [name, l] : model->links_) {
      if (desc.findLink(name) >= 0) continue;
      std::string via;
      if (const auto pj = l->parent_joint) via = " (its parent joint '" + pj->name + "' has parent link '" + pj->parent_link_name + "')";
      fail(source, "link '" + name + "' is not connected to the root link '" + desc.root_link + "'" + via +
                       ": joints must form a tree");
    }
  }

  // Mimic: leader must exist and be movable; no cycles.
  for (const auto& j : desc.joints) {
    if (!j.mimic.present) continue;
    std::set<std::string> seen{j.name};
    std::string cur = j.mimic.leader;
    while (true) {
      const int li = desc.findJoint(cur);
      if (li < 0)
        fail(source, "joint '" + j.name + "' <mimic joint='" + j.mimic.leader +
                         "'>: no joint of that name (mimic chain via '" + cur + "')");
      if (desc.joints[li].type == JointType::Fixed)
        fail(source, "joint '" + j.name + "' <mimic joint='" + cur + "'>: the leader is a fixed joint");
      if (!seen.insert(cur).second) fail(source, "joint '" + j.name + "' <mimic>: cycle through '" + cur + "'");
      if (!desc.joints[li].mimic.present) break;
      cur = desc.joints[li].mimic.leader;
    }
  }

  // Massless links: only where the mass matrix stays regular. mass_beyond[L]: L or a link
  // below it has an <inertial>; joints are in preorder, so in reverse each child is final
  // before its parent takes it up (linear, no recursion).
  std::map<std::string, bool> mass_beyond;
  for (const LinkSpec& l : desc.links) mass_beyond[l.name] = l.has_inertial;
  for (auto j = desc.joints.rbegin(); j != desc.joints.rend(); ++j)
    if (mass_beyond[j->child]) mass_beyond[j->parent] = true;
  const auto massBeyond = [&](const std::string& link) { return mass_beyond.at(link); };
  for (const auto& j : desc.joints) {
    if (j.type == JointType::Fixed) continue;
    if (!massBeyond(j.child))
      fail(source, "link '" + j.child + "' has no <inertial> and moves on joint '" + j.name +
                       "' with no mass beyond it (singular mass matrix): add an <inertial>");
    if (j.type != JointType::Revolute && j.type != JointType::Continuous) continue;
    bool mass_further = false;
    for (const auto& c : desc.joints)
      if (c.parent == j.child && massBeyond(c.child)) mass_further = true;
    if (mass_further) continue;
    // inertia about the joint axis a (child frame = joint frame): aᵀ I_Com a + m |a × p_Com|²
    const LinkSpec& l = desc.links[desc.findLink(j.child)];
    const SimTK::Vec3 a = j.axis_J;
    const SimTK::Mat33 I = l.I_Com_L.toMat33();
    const double I_axis = ~a * (I * a) + l.mass_kg * (a % l.p_LCom).normSqr();
    const double scale = I(0, 0) + I(1, 1) + I(2, 2) + l.mass_kg * l.p_LCom.normSqr();
    if (!(I_axis > 1e-12 * scale) || scale == 0)
      fail(source, "link '" + j.child + "' has no inertia about the axis of joint '" + j.name +
                       "' and no mass beyond it (singular mass matrix): a point mass on the axis or a rod along it");
  }
  return desc;
}

HandDescription loadUrdfFile(const std::string& path, const UrdfOptions& options) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ModelError(path + ": is a folder, expected a URDF file");
  constexpr std::uintmax_t kMaxUrdfBytes = 64u << 20;  // vendor URDFs are kilobytes to a few megabytes
  if (const std::uintmax_t bytes = std::filesystem::file_size(path, ec); !ec && bytes > kMaxUrdfBytes)
    throw ModelError(path + ": " + std::to_string(bytes) + " bytes: a URDF is at most " + std::to_string(kMaxUrdfBytes) + " bytes");
  std::ifstream in(path);
  if (!in) throw ModelError(path + ": cannot open URDF file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseUrdfString(ss.str(), path, std::filesystem::path(path).parent_path().string(), options);
}

}  // namespace handsim
