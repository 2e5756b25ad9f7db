#include "experiments/kinds/arm.h"

#include <cmath>
#include <map>
#include <optional>

#include "contact/contact_object.h"
#include "contact/grasp_wrench_space.h"
#include "control/arm_servo.h"
#include "control/auto_grasp.h"
#include "perception/pose_estimation.h"
#include "perception/visual_servo.h"
#include "experiments/config_schema.h"
#include "experiments/experiment.h"
#include "experiments/kinds/common.h"
#include "experiments/kinds/grip.h"
#include "experiments/object_config.h"
#include "experiments/vision.h"
#include "model/puma560.h"
#include "model/units.h"

using nlohmann::ordered_json;

namespace handsim {

namespace {

constexpr double kTableSlack_m = 1e-3;  // a hand box may reach this far below the table top

struct PoseConfig {
  Vec3d position_m{0, 0, 0}, rpy_rad{0, 0, 0};
  SimTK::Transform X() const { return poseOf(position_m, rpy_rad); }
};

struct HandCloseConfig {
  std::map<std::string, double> velocity_rad_per_s;  ///< config: velocity_deg_per_s (motors not listed: close_time_s)
  double close_time_s = 1;  ///< each motor closes toward its far limit over this time (defaultClosingVelocity)
  double kp_Nm_per_rad = 2, kd_Nms_per_rad = 0.05, torque_limit_Nm = 1, grip_torque_Nm = 0.2;
};

struct TableConfig {
  double stiffness_N_per_m = 2e4, damping_N_s_per_m = 100;
  double rot_stiffness_Nm_per_rad = 50, rot_damping_Nms_per_rad = 1;
  double release_s = 0.2;  ///< the support fades linearly to zero over this time after the close
};

struct ServoConfig {
  std::vector<PoseConfig> goals;  ///< object poses in World, or displacements from the lifted pose (goals_from: lift)
  std::string goals_from = "world";
  double gain_per_s = 1.5;        ///< λ
  double frame_rate_hz = 30;
  double pixel_noise_px = 0;
  long seed = 1;
  double goal_tolerance_px = 0.5;
  double damping = 0.01;          ///< μ of the damped least-squares joint rate
  double max_joint_rate_rad_per_s = 1;  ///< config: max_joint_rate_deg_per_s
};

struct MonitorConfig {
  double slip_m = 5e-3, slip_rad = 5 * kDeg, drop_m = 30e-3;
};

struct ArmConfig : KindConfig {
  std::vector<std::string> joints;
  std::string flange_link = "puma_flange", hand_link = "palm";
  PoseConfig grasp;                          ///< X_OH: the planned hand pose in the object frame
  std::optional<PoseConfig> object_estimate; ///< X_WO the grasp is planned on (default: the true pose)
  double approach_m = 0.06, lift_m = 0.1;
  double move_s = 1.5, approach_s = 0.5, close_s = 1, lift_s = 1;
  double wn_rad_per_s = 20, zeta = 1;
  HandCloseConfig auto_grasp;
  std::optional<GripForceConfig> grip_force;  ///< regulate each finger's normal force (experiments/kinds/grip.h)
  TableConfig table;
  CameraConfig camera;
  ServoConfig servo;
  MonitorConfig monitor;
};

Section<PoseConfig> poseSection() {
  Section<PoseConfig> p;
  p.vec3("position_mm", &PoseConfig::position_m, {0, 0, 0}, kMm).vec3("rpy_deg", &PoseConfig::rpy_rad, {0, 0, 0}, kDeg);
  return p;
}

Section<ArmConfig> armSection() {
  using H = HandCloseConfig;
  Section<H> h;
  h.numberMap("velocity_deg_per_s", &H::velocity_rad_per_s, kDeg)
      .num("close_time_s", &H::close_time_s, 1, Check::Positive)
      .num("kp_Nm_per_rad", &H::kp_Nm_per_rad, 2, Check::NonNegative)
      .num("kd_Nms_per_rad", &H::kd_Nms_per_rad, 0.05, Check::NonNegative)
      .num("torque_limit_Nm", &H::torque_limit_Nm, 1, Check::Positive)
      .num("grip_torque_Nm", &H::grip_torque_Nm, 0.2, Check::NonNegative);
  using T = TableConfig;
  Section<T> t;
  t.num("stiffness_N_per_m", &T::stiffness_N_per_m, 2e4, Check::Positive)
      .num("damping_N_s_per_m", &T::damping_N_s_per_m, 100, Check::NonNegative)
      .num("rot_stiffness_Nm_per_rad", &T::rot_stiffness_Nm_per_rad, 50, Check::Positive)
      .num("rot_damping_Nms_per_rad", &T::rot_damping_Nms_per_rad, 1, Check::NonNegative)
      .num("release_s", &T::release_s, 0.2, Check::Positive);
  using S = ServoConfig;
  Section<S> s;
  s.list("goals", &S::goals, poseSection())
      .choice("goals_from", &S::goals_from, "world", {"world", "lift"})
      .num("gain_per_s", &S::gain_per_s, 1.5, Check::NonNegative)
      .num("frame_rate_hz", &S::frame_rate_hz, 30, Check::Positive)
      .num("pixel_noise_px", &S::pixel_noise_px, 0, Check::NonNegative)
      .integer("seed", &S::seed, 1, 0)
      .num("goal_tolerance_px", &S::goal_tolerance_px, 0.5, Check::Positive)
      .num("damping", &S::damping, 0.01, Check::NonNegative)
      .num("max_joint_rate_deg_per_s", &S::max_joint_rate_rad_per_s, 1 / kDeg, Check::Positive, kDeg);
  using M = MonitorConfig;
  Section<M> m;
  m.num("slip_mm", &M::slip_m, 5, Check::Positive, kMm)
      .num("slip_deg", &M::slip_rad, 5, Check::Positive, kDeg)
      .num("drop_mm", &M::drop_m, 30, Check::Positive, kMm);
  using A = ArmConfig;
  Section<A> a;
  a.names("joints", &A::joints, {"puma_j1", "puma_j2", "puma_j3", "puma_j4", "puma_j5", "puma_j6"})
      .text("flange_link", &A::flange_link, "puma_flange")
      .text("hand_link", &A::hand_link, "palm")
      .sub("grasp", &A::grasp, poseSection())
      .optSub("object_estimate", &A::object_estimate, poseSection())
      .num("approach_mm", &A::approach_m, 60, Check::NonNegative, kMm)
      .num("lift_mm", &A::lift_m, 100, Check::Any, kMm)
      .num("move_s", &A::move_s, 1.5, Check::Positive)
      .num("approach_s", &A::approach_s, 0.5, Check::Positive)
      .num("close_s", &A::close_s, 1, Check::Positive)
      .num("lift_s", &A::lift_s, 1, Check::Positive)
      .num("wn_rad_per_s", &A::wn_rad_per_s, 20, Check::Positive)
      .num("zeta", &A::zeta, 1, Check::Positive)
      .sub("auto_grasp", &A::auto_grasp, h)
      .optSub("grip_force", &A::grip_force, gripForceSection())
      .sub("table", &A::table, t)
      .sub("camera", &A::camera, cameraSection())
      .sub("servo", &A::servo, s)
      .sub("monitor", &A::monitor, m);
  return a;
}

// The table's weight w(t): 1 until t_release, then linearly to 0 over release_s.
double tableWeight(const TableConfig& c, double t_release_s, double t) {
  return std::clamp(1 - (t - t_release_s) / c.release_s, 0.0, 1.0);
}

// The table: F = -w(t) (K (p - p0) + B v), M = -w(t) (Kr θ + Br ω) on the object at O.
class TableSupport : public SimTK::Force::Custom::Implementation {
 public:
  TableSupport(const HandModel& model, SimTK::MobilizedBodyIndex body, const SimTK::Transform& X_WO0, const TableConfig& c,
               double t_release_s)
      : model_(model), body_(body), X_WO0_(X_WO0), c_(c), t_release_s_(t_release_s) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector&) const override {
    const double w = tableWeight(c_, t_release_s_, s.getTime());
    if (w == 0) return;
    const SimTK::MobilizedBody& b = model_.matter().getMobilizedBody(body_);
    const SimTK::Transform& X_WO = b.getBodyTransform(s);
    const SimTK::SpatialVec& V = b.getBodyVelocity(s);
    // θ: the rotation vector of R_WO R_WO0ᵀ
    const SimTK::Vec4 aa = (X_WO.R() * ~X_WO0_.R()).convertRotationToAngleAxis();
    const SimTK::Vec3 theta = aa[0] * SimTK::Vec3(aa[1], aa[2], aa[3]);
    const SimTK::Vec3 F = -w * (c_.stiffness_N_per_m * (X_WO.p() - X_WO0_.p()) + c_.damping_N_s_per_m * V[1]);
    const SimTK::Vec3 M = -w * (c_.rot_stiffness_Nm_per_rad * theta + c_.rot_damping_Nms_per_rad * V[0]);
    bodyForces[body_] += SimTK::SpatialVec(M, F);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const HandModel& model_;
  SimTK::MobilizedBodyIndex body_;
  SimTK::Transform X_WO0_;
  TableConfig c_;
  double t_release_s_;
};

struct ArmRun : ExperimentRun {
  const ArmConfig* ac = nullptr;
  std::unique_ptr<HandModel> plant;
  std::unique_ptr<ContactModel> contacts;
  ArmServoController* arm = nullptr;
  AutoGraspController* hand = nullptr;
  GripForceRegulator* grip = nullptr;       // arm.grip_force
  std::vector<std::string> point_link;      // per contact point: its link
  std::vector<int> point_finger;            // per contact point: index into arm.grip_force.motors, -1: none
  SimTK::State s0;
  PinholeCamera camera;
  std::vector<SimTK::Vec3> features_O;
  std::vector<SimTK::Transform> goals_WO;
  std::vector<double> point_mu;
  std::vector<std::pair<int, CollisionShape>> occluders;  // (link index, box) of the hand's boxes
  SimTK::Transform X_W0, X_TH;                             // arm base in World; hand frame in the flange
  double t_grasp = 0, t_closed = 0, t_lifted = 0, max_radius_m = 0;
  Eigen::Vector3d p_OCog{0, 0, 0};
  ArmJoints q_pre{}, q_grasp{}, q_lift{};
  // monitor (run scratch, filled by sample in time order)
  std::optional<SimTK::Transform> X_HO_closed;
  double max_slip_m = 0, max_slip_rad = 0, drop_time_s = NAN, slip_time_s = NAN, epsilon_closed = NAN;
  int min_contacts_held = 1 << 30, goals_reached = 0;
  std::vector<double> goal_times_s;

  const HandModel& model() const override { return *plant; }
  SimTK::State& state() override { return s0; }
  EventFunctions events() const override;
  std::vector<std::string> columns() const override;
  void sample(const SimTK::State& s, double* row) override;
  void finish(const SimTK::State* final_state, RunResults& out) override;
  SimTK::Transform objectPose(const SimTK::State& s) const { return objectPoseInWorld(*plant, s, contacts->objects().front()); }
  SimTK::Transform handPose(const SimTK::State& s) const {
    const LinkInfo& l = plant->link(ac->hand_link);
    return plant->matter().getMobilizedBody(l.mobod).getBodyTransform(s) * l.X_BL;
  }
  bool occluded(const SimTK::State& s, const SimTK::Vec3& p_W) const;
  ServoCommand servo(const SimTK::State& s, const ServoCommand& last, long frame) const;
  double epsilon(const SimTK::State& s) const;
  InternalForceSplit contactForceSplit(const SimTK::State& s, const std::vector<ContactReport>& rep) const {
    return handsim::contactForceSplit(*plant, s, contacts->objects().front(), SimTK::Vec3(p_OCog[0], p_OCog[1], p_OCog[2]), rep);
  }
};

// Segment camera -> p_W through any hand box (slab test in the box frame), short of p_W itself.
bool ArmRun::occluded(const SimTK::State& s, const SimTK::Vec3& p_W) const {
  for (const auto& [l, c] : occluders) {
    const LinkInfo& li = plant->links()[l];
    const SimTK::Transform X_WG = plant->matter().getMobilizedBody(li.mobod).getBodyTransform(s) * li.X_BL * c.X_LG;
    const SimTK::Vec3 a = ~X_WG * camera.X_WC.p(), d = ~X_WG * p_W - a;
    double t0 = 0, t1 = 1 - 1e-9;
    for (int k = 0; k < 3 && t0 <= t1; ++k) {
      const double h = c.box_size_m[k] / 2;
      if (std::abs(d[k]) < 1e-15) {
        if (std::abs(a[k]) > h) t0 = 2;
        continue;
      }
      const double ta = (-h - a[k]) / d[k], tb = (h - a[k]) / d[k];
      t0 = std::max(t0, std::min(ta, tb));
      t1 = std::min(t1, std::max(ta, tb));
    }
    if (t0 <= t1) return true;
  }
  return false;
}

// The tracked pose as the servo's memory: R row by row, then p (12 numbers), and back.
std::vector<double> transformToMemory(const SimTK::Transform& X) {
  const SimTK::Mat33 R = X.R().asMat33();
  return {R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2), X.p()[0], X.p()[1], X.p()[2]};
}
SimTK::Transform transformFromMemory(const std::vector<double>& m) {
  SimTK::Transform X;
  X.updR().setRotationFromMat33TrustMe(SimTK::Mat33(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8]));
  X.updP() = SimTK::Vec3(m[9], m[10], m[11]);
  return X;
}

// One camera frame: measure, track, servo (the header's step 5).
ServoCommand ArmRun::servo(const SimTK::State& s, const ServoCommand& last, long frame) const {
  const ServoConfig& sc = ac->servo;
  ServoCommand c;
  c.goal = last.goal;
  const SimTK::Transform X_WO = objectPose(s), &X_WG = goals_WO[c.goal];
  std::mt19937_64 rng(static_cast<std::uint64_t>(sc.seed) * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(frame));
  std::vector<SimTK::Vec3> p_O;
  std::vector<Eigen::Vector2d> xy, xy_goal;
  std::vector<double> depth_goal;
  double err2_px = 0;
  for (const SimTK::Vec3& p : features_O) {
    const double nu = standardNormal(rng), nv = standardNormal(rng);  // drawn for every feature: same draws per frame
    const SimTK::Vec3 p_W = X_WO * p;
    const ImagePoint ip = projectPoint(camera, p_W), ig = projectPoint(camera, X_WG * p);
    if (!ip.visible || !ig.visible || occluded(s, p_W)) continue;
    const Eigen::Vector2d uv = ip.uv_px + sc.pixel_noise_px * Eigen::Vector2d(nu, nv);
    p_O.push_back(p);
    xy.push_back(normalisedFromPixel(camera, uv));
    xy_goal.push_back(ig.xy);
    depth_goal.push_back(ig.depth_m);
    err2_px += (uv - ig.uv_px).squaredNorm();
  }
  c.visible = static_cast<int>(p_O.size());
  if (c.visible < kPositMinPoints) {
    c.lost = true;
    return c;
  }
  c.error_px = std::sqrt(err2_px / c.visible);
  // track: from the last frame's pose (POSIT when there is none), refined on this frame
  const SimTK::Transform X_CO0 = last.memory.size() == 12 ? transformFromMemory(last.memory) : posit(p_O, xy).X_CO;
  const SimTK::Transform X_CO = refinePose(p_O, xy, X_CO0).X_CO;
  c.memory = transformToMemory(X_CO);
  std::vector<double> depth;
  for (const SimTK::Vec3& p : p_O) depth.push_back(std::max((X_CO * p)[2], 1e-3));
  // V_C = -λ L⁺ (s - s*) is the camera's twist for a still object: the object's twist about C's origin is -V_C
  const Eigen::Matrix<double, 6, 1> V_C = ibvsTwist(xy, xy_goal, depth, sc.gain_per_s);
  const SimTK::Rotation& R_WC = camera.X_WC.R();
  const SimTK::Vec3 v_W = R_WC * -SimTK::Vec3(V_C[0], V_C[1], V_C[2]), w_W = R_WC * -SimTK::Vec3(V_C[3], V_C[4], V_C[5]);
  // the flange (rigidly holding the object) moves with it: v_T = v + ω × (p_T - p_C)
  const ArmJoints q = arm->armQ(s);
  const SimTK::Transform X_0T = puma560Fk(q);
  const SimTK::Vec3 p_WT = X_W0 * X_0T.p();
  const SimTK::Vec3 w_0 = ~X_W0.R() * w_W, v_0 = ~X_W0.R() * (v_W + w_W % (p_WT - camera.X_WC.p()));
  // q̇ = Jᵀ (J Jᵀ + μ² I)⁻¹ V, scaled so that no joint exceeds the rate limit
  const SimTK::Mat66 J = puma560Jacobian(q);
  Eigen::Matrix<double, 6, 6> Je;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) Je(i, j) = J(i, j);
  Eigen::Matrix<double, 6, 1> V;
  V << w_0[0], w_0[1], w_0[2], v_0[0], v_0[1], v_0[2];
  const Eigen::Matrix<double, 6, 6> A = Je * Je.transpose() + sc.damping * sc.damping * Eigen::Matrix<double, 6, 6>::Identity();
  Eigen::Matrix<double, 6, 1> qdot = Je.transpose() * A.ldlt().solve(V);
  const double peak = qdot.cwiseAbs().maxCoeff();
  if (peak > sc.max_joint_rate_rad_per_s) qdot *= sc.max_joint_rate_rad_per_s / peak;
  for (int i = 0; i < 6; ++i) c.qdot_rad_per_s[i] = qdot[i];
  if (c.error_px < sc.goal_tolerance_px && c.goal + 1 < static_cast<int>(goals_WO.size())) ++c.goal;
  return c;
}

double ArmRun::epsilon(const SimTK::State& s) const {
  const std::vector<GraspContact> g = activeGraspContacts(*plant, s, contacts->objects().front(), contacts->report(s), point_mu);
  return evaluateGrasp(g, p_OCog, max_radius_m, kDefaultConeEdges, GwsMeasures{false}).epsilon;
}

// The arm's waypoints by IK (model/puma560.h) from home; ConfigError naming arm.grasp when out of reach.
void planArm(const Config& cfg, ArmRun& run, const ArmJoints& q_home) {
  const ArmConfig& a = *run.ac;
  const SimTK::Transform X_WOest = a.object_estimate ? a.object_estimate->X() : poseOf(cfg.objects[0].position_m, cfg.objects[0].rpy_rad);
  // the goals: World poses, or displacements of the planned lifted pose X_WOlift = Tz(lift) X_WOest
  // (position added in World, rotation applied in World: X_WG = (R_Δ R_lift, p_lift + p_Δ))
  const SimTK::Transform X_WOlift = SimTK::Transform(SimTK::Vec3(0, 0, a.lift_m)) * X_WOest;
  for (const PoseConfig& g : a.servo.goals)
    run.goals_WO.push_back(a.servo.goals_from == "world"
                               ? g.X()
                               : SimTK::Transform(g.X().R() * X_WOlift.R(), X_WOlift.p() + g.X().p()));
  const SimTK::Transform X_WH = X_WOest * a.grasp.X();
  const SimTK::Transform X_WHpre = X_WH * SimTK::Transform(SimTK::Vec3(0, 0, -a.approach_m));
  const SimTK::Transform X_WHlift = SimTK::Transform(SimTK::Vec3(0, 0, a.lift_m)) * X_WH;
  const auto solve = [&](const SimTK::Transform& X_WHt, const ArmJoints& from, ArmJoints& q, const char* what) {
    if (!puma560Ik(~run.X_W0 * X_WHt * ~run.X_TH, from, q, 1e-10))
      configFail(cfg, "arm.grasp", std::string("the ") + what + " pose is out of the arm's reach (no IK solution from the home posture)");
    for (int i = 0; i < 6; ++i) {
      // the turn nearest the previous posture, or the next one when that is outside the limits (|range| > 2π)
      const JointInfo& j = run.plant->joints()[run.plant->jointIndex(a.joints[i])];
      q[i] = from[i] + std::remainder(q[i] - from[i], 2 * M_PI);
      if (j.has_limits && q[i] < j.lower && q[i] + 2 * M_PI <= j.upper) q[i] += 2 * M_PI;
      if (j.has_limits && q[i] > j.upper && q[i] - 2 * M_PI >= j.lower) q[i] -= 2 * M_PI;
      if (j.has_limits && (q[i] < j.lower || q[i] > j.upper))
        configFail(cfg, "arm.grasp", std::string("the ") + what + " pose needs " + a.joints[i] + " = " + degText(q[i]) +
                                         ", outside its limits");
    }
  };
  solve(X_WHpre, q_home, run.q_pre, "pre-grasp");
  solve(X_WH, run.q_pre, run.q_grasp, "grasp");
  solve(X_WHlift, run.q_grasp, run.q_lift, "lift");
}

// The hand's motors close (auto-grasp) from t_grasp; the arm's motors are the arm controller's (zero gains here).
AutoGraspOptions handOptions(const Config& cfg, const ArmRun& run, const SimTK::Vector& q0, const std::vector<int>& arm_act) {
  const HandCloseConfig& h = run.ac->auto_grasp;
  AutoGraspOptions o;
  o.motors.resize(run.plant->numActuated());
  for (int k = 0; k < run.plant->numActuated(); ++k) {
    if (std::find(arm_act.begin(), arm_act.end(), k) != arm_act.end()) continue;
    AutoGraspMotor& m = o.motors[k];
    m.kp = h.kp_Nm_per_rad;
    m.kd = h.kd_Nms_per_rad;
    m.torque_limit = h.torque_limit_Nm;
    m.grip_torque = h.grip_torque_Nm;
    const std::pair<double, double> range = motorRange(*run.plant, k);
    m.velocity = defaultClosingVelocity(range.first, range.second, q0[k], h.close_time_s);
  }
  for (const auto& [name, v] : h.velocity_rad_per_s) {
    const int k = actuatedIndex(cfg, *run.plant, "arm.auto_grasp.velocity_deg_per_s", name);
    if (std::find(arm_act.begin(), arm_act.end(), k) != arm_act.end())
      configFail(cfg, "arm.auto_grasp.velocity_deg_per_s." + name, "an arm joint: the arm controller drives it");
    o.motors[k].velocity = v;
  }
  o.start_s = run.t_grasp;
  const ArmRun* rp = &run;
  o.contact_status = [rp](const SimTK::State& s, std::vector<bool>& in_contact) {
    const std::vector<ContactReport> rep = rp->contacts->report(s);
    for (size_t i = 0; i < rep.size(); ++i)
      if (rep[i].active) in_contact[rp->plant->description().findLink(rp->contacts->points()[i].link)] = true;
  };
  return o;
}

// Whether `link` is `ancestor` or below it in the URDF tree.
bool isAtOrAfter(const HandDescription& desc, std::string link, const std::string& ancestor) {
  for (size_t guard = 0; guard <= desc.joints.size(); ++guard) {
    if (link == ancestor) return true;
    const auto j = std::find_if(desc.joints.begin(), desc.joints.end(), [&](const JointSpec& js) { return js.child == link; });
    if (j == desc.joints.end()) return false;
    link = j->parent;
  }
  return false;
}

// The hand stays above the table (the object's lowest feature point) at the pre-grasp and the grasp.
void checkAboveTable(const Config& cfg, const ArmRun& run, const SimTK::Transform& X_WO) {
  double z_table_m = INFINITY;
  for (const SimTK::Vec3& p : run.features_O) z_table_m = std::min(z_table_m, (X_WO * p)[2]);
  for (const auto& [what, q] : {std::pair{"pre-grasp", run.q_pre}, {"grasp", run.q_grasp}}) {
    SimTK::State s = run.s0;
    for (int i = 0; i < 6; ++i) s.updQ()[run.plant->joints()[run.plant->jointIndex(run.ac->joints[i])].q_index] = q[i];
    run.plant->system().realize(s, SimTK::Stage::Position);
    for (const auto& [l, c] : run.occluders) {
      const LinkInfo& li = run.plant->links()[l];
      const SimTK::Transform X_WG = run.plant->matter().getMobilizedBody(li.mobod).getBodyTransform(s) * li.X_BL * c.X_LG;
      for (int k = 0; k < 8; ++k) {
        const SimTK::Vec3 corner((k & 1 ? 0.5 : -0.5) * c.box_size_m[0], (k & 2 ? 0.5 : -0.5) * c.box_size_m[1],
                                 (k & 4 ? 0.5 : -0.5) * c.box_size_m[2]);
        const double z_m = (X_WG * corner)[2];
        if (z_m < z_table_m - kTableSlack_m)
          configFail(cfg, "arm.grasp", std::string("the hand passes through the table at the ") + what + ": link '" + li.name +
                                           "' reaches z = " + formatDouble(std::round(z_m / kMm * 10) / 10) +
                                           " mm, below the table top at " + formatDouble(std::round(z_table_m / kMm * 10) / 10) +
                                           " mm (the lowest point of objects.0)");
      }
    }
  }
}

std::unique_ptr<ArmRun> buildRun(const Config& cfg) {
  auto run = std::make_unique<ArmRun>();
  run->ac = &cfg.ownAs<ArmConfig>();
  const ArmConfig& a = *run->ac;
  if (cfg.objects.size() != 1 || cfg.objects[0].fixed) configFail(cfg, "objects", "kind arm: exactly one free object (fixed: false)");
  if (cfg.integrator.name != "cvode") configFail(cfg, "integrator.name", "kind arm needs root finding (contacts, camera frames): use cvode");
  run->t_grasp = a.move_s + a.approach_s;
  run->t_closed = run->t_grasp + a.close_s;
  run->t_lifted = run->t_closed + a.lift_s;
  if (!(cfg.duration_s > run->t_lifted))
    configFail(cfg, "duration_s", "must exceed the lift's end, " + formatDouble(run->t_lifted) + " s (arm.move_s + approach_s + close_s + lift_s)");
  if (a.servo.goals.empty()) configFail(cfg, "arm.servo.goals", "at least one goal pose of the object is needed");
  const auto desc = handDescription(cfg);
  run->plant = std::make_unique<HandModel>(*desc, modelOptions(cfg.hand));
  HandModel& model = *run->plant;
  std::vector<int> arm_act;
  for (const std::string& j : a.joints) arm_act.push_back(actuatedIndex(cfg, model, "arm.joints", j));
  for (const char* key : {"flange_link", "hand_link"}) {
    const std::string& name = std::string(key) == "flange_link" ? a.flange_link : a.hand_link;
    if (desc->findLink(name) < 0) configFail(cfg, std::string("arm.") + key, "no link '" + name + "' in " + cfg.hand.urdf);
  }
  run->X_W0 = model.options().X_WRoot;
  run->X_TH = ~model.link(a.flange_link).X_BL * model.link(a.hand_link).X_BL;
  SimTK::Vector q0, u0;
  initialActuatedState(cfg, model, q0, u0);
  ArmJoints q_home;
  for (int i = 0; i < 6; ++i) q_home[i] = q0[arm_act[i]];
  planArm(cfg, *run, q_home);
  run->camera = makeCamera(cfg, "arm.camera", a.camera);
  run->features_O = objectFeatures(cfg.objects[0], cfg, "objects.0");
  // the hand's boxes: the links at or after arm.hand_link (the arm's own boxes are for the viewer only)
  for (size_t l = 0; l < model.links().size(); ++l)
    if (isAtOrAfter(*desc, model.links()[l].name, a.hand_link))
      for (const CollisionShape& c : desc->links[desc->findLink(model.links()[l].name)].collisions)
        if (c.kind == CollisionShape::Kind::Box) run->occluders.emplace_back(static_cast<int>(l), c);
  std::vector<ContactPointSpec> points =
      sampledContactPoints(cfg, *desc, [](const std::string&) { return -1.0; }, &run->point_link);
  run->point_mu.assign(points.size(), cfg.objects[0].mu);
  const ContactObjectSpec obj = toContactObjectSpec(cfg.objects[0]);
  run->max_radius_m = objectMaxRadius(obj);
  const SimTK::Vec3 cog = objectCenterOfMass(obj);
  run->p_OCog = {cog[0], cog[1], cog[2]};
  ArmServoOptions ao;
  ao.joints = a.joints;
  ao.waypoints = {{0, q_home}, {a.move_s, run->q_pre}, {run->t_grasp, run->q_grasp}, {run->t_closed, run->q_grasp}, {run->t_lifted, run->q_lift}};
  ao.wn_rad_per_s = a.wn_rad_per_s;
  ao.zeta = a.zeta;
  ao.frame_period_s = 1 / a.servo.frame_rate_hz;
  const ArmRun* rp = run.get();
  ao.servo = [rp](const SimTK::State& s, const ServoCommand& last, long frame) { return rp->servo(s, last, frame); };
  try {
    run->contacts = std::make_unique<ContactModel>(model, std::vector<ContactObjectSpec>{obj}, points, contactOptions(cfg.contact_model));
    run->arm = &addArmServo(model, ao);
    const AutoGraspOptions ho = handOptions(cfg, *run, q0, arm_act);
    run->hand = &addAutoGrasp(model, ho);
    if (a.grip_force) {
      std::vector<double> closing;
      for (const AutoGraspMotor& m : ho.motors) closing.push_back(m.velocity);
      run->grip = &addGripForce(cfg, "arm.grip_force", model, *a.grip_force, run->contacts.get(), run->point_link, closing,
                                run->point_finger);
    }
  } catch (const std::invalid_argument& e) {
    configFail(cfg, run->arm ? "arm.auto_grasp" : "arm", e.what());
  }
  SimTK::Force::Custom(model.forces(), new TableSupport(model, run->contacts->objects().front().mobod, obj.X_WO, a.table, run->t_closed));
  model.finalize();
  run->s0 = model.makeState();
  setActuatedQ(model, run->s0, q0);
  setActuatedU(model, run->s0, u0);
  model.system().realize(run->s0, SimTK::Stage::Velocity);
  try {
    run->contacts->checkInitialState(run->s0);
  } catch (const std::invalid_argument& e) {
    configFail(cfg, "initial.q_deg", std::string("the hand touches the object at the home posture: ") + e.what());
  }
  checkAboveTable(cfg, *run, obj.X_WO);
  return run;
}

EventFunctions ArmRun::events() const {
  // the contact pairs' signed distances, the auto-grasp's, the camera frames
  return concatenateEvents({contacts->eventFunctions(), controllerEvents(hand), controllerEvents(arm)});
}

std::vector<std::string> ArmRun::columns() const {
  std::vector<std::string> h{"phase"};
  for (const auto& j : ac->joints) h.push_back(j + "_qref_rad");
  for (const auto& j : ac->joints) h.push_back(j + "_tau_Nm");
  for (const char* c : {"object_x_m", "object_y_m", "object_z_m", "object_roll_rad", "object_pitch_rad", "object_yaw_rad",
                        "goal", "image_error_px", "visible_features", "goal_error_m", "goal_error_rad", "slip_m", "slip_rad",
                        "contacts", "lost_frames", "table_weight"})
    h.push_back(c);
  if (grip) {
    for (const auto& m : ac->grip_force->motors) h.push_back(m + "_grip_fn_N");
    for (const auto& m : ac->grip_force->motors) h.push_back(m + "_grip_tau_Nm");
    for (const char* c : {"internal_force_N", "balancing_force_N", "contact_fx_N", "contact_fy_N", "contact_fz_N"}) h.push_back(c);
  }
  return h;
}

// 0 move, 1 approach, 2 close, 3 lift, 4 servo
int phaseAt(const ArmRun& r, double t) {
  return t < r.ac->move_s ? 0 : t < r.t_grasp ? 1 : t < r.t_closed ? 2 : t < r.t_lifted ? 3 : 4;
}

void ArmRun::sample(const SimTK::State& s, double* row) {
  const double t = s.getTime();
  const ArmServoStatus st = arm->status(s);
  const SimTK::Transform X_WO = objectPose(s), X_HO = ~handPose(s) * X_WO;
  const std::vector<ContactReport> rep = contacts->report(s);
  int n_contacts = 0;
  for (const ContactReport& r : rep) n_contacts += r.active ? 1 : 0;
  // monitor: the object in the hand against its pose at the end of the close
  if (t >= t_closed && !X_HO_closed) {
    X_HO_closed = X_HO;
    epsilon_closed = epsilon(s);
  }
  double slip_m = 0, slip_rad = 0;
  if (X_HO_closed) {
    slip_m = (X_HO.p() - X_HO_closed->p()).norm();
    slip_rad = std::abs((~X_HO_closed->R() * X_HO.R()).convertRotationToAngleAxis()[0]);
    max_slip_m = std::max(max_slip_m, slip_m);
    max_slip_rad = std::max(max_slip_rad, slip_rad);
    if (std::isnan(slip_time_s) && (slip_m > ac->monitor.slip_m || slip_rad > ac->monitor.slip_rad)) slip_time_s = t;
    const bool released = t >= t_closed + ac->table.release_s;
    if (released) min_contacts_held = std::min(min_contacts_held, n_contacts);
    if (std::isnan(drop_time_s) && released && (slip_m > ac->monitor.drop_m || n_contacts == 0)) drop_time_s = t;
  }
  if (st.goal > goals_reached) {
    goals_reached = st.goal;
    goal_times_s.push_back(t);
  }
  const SimTK::Transform X_GO = ~goals_WO[st.goal] * X_WO;
  const Vec3d rpy = rpyOf(X_WO.R());
  size_t c = 0;
  row[c++] = phaseAt(*this, t);
  for (double q : st.q_ref_rad) row[c++] = q;
  for (double tau : st.tau_Nm) row[c++] = tau;
  for (int i = 0; i < 3; ++i) row[c++] = X_WO.p()[i];
  for (int i = 0; i < 3; ++i) row[c++] = rpy[i];
  for (double v : {static_cast<double>(st.goal), st.error_px, static_cast<double>(st.visible), X_GO.p().norm(),
                   std::abs(X_GO.R().convertRotationToAngleAxis()[0]), slip_m, slip_rad, static_cast<double>(n_contacts),
                   static_cast<double>(st.lost_frames),
                   tableWeight(ac->table, t_closed, t)})
    row[c++] = v;
  if (grip) {
    // each finger's normal force and added torque; the split of the contact forces on the object
    for (double F : grip->normalForces(s)) row[c++] = F;
    for (double tau : grip->torques(s)) row[c++] = tau;
    const InternalForceSplit split = contactForceSplit(s, rep);
    row[c++] = split.f_internal_N.norm();
    row[c++] = split.f_balancing_N.norm();
    for (int i = 0; i < 3; ++i) row[c++] = split.wrench[i];
  }
}

void ArmRun::finish(const SimTK::State* final_state, RunResults& out) {
  ordered_json mj;
  mj["pre_grasp_q_rad"] = q_pre;
  mj["grasp_q_rad"] = q_grasp;
  mj["lift_q_rad"] = q_lift;
  mj["times_s"] = {{"grasp", t_grasp}, {"closed", t_closed}, {"lifted", t_lifted}};
  mj["goal_reached_times_s"] = goal_times_s;
  ordered_json goals = ordered_json::array();
  for (const auto& g : goals_WO) goals.push_back(poseJson(g));
  mj["goals_X_WO"] = goals;
  mj["camera"] = cameraJson(camera);
  ordered_json fj = ordered_json::array();
  for (const SimTK::Vec3& p : features_O) fj.push_back({p[0], p[1], p[2]});
  mj["features_O_m"] = fj;
  const bool dropped = !std::isnan(drop_time_s), slipped = !std::isnan(slip_time_s);
  out.metrics = {{"epsilon_closed", numberOrNull(epsilon_closed)}, {"max_slip_mm", max_slip_m / kMm},
                 {"max_slip_deg", max_slip_rad / kDeg}, {"slipped", slipped ? 1 : 0}, {"dropped", dropped ? 1 : 0},
                 {"drop_time_s", numberOrNull(drop_time_s)}, {"goals_reached", goals_reached}};
  if (final_state) {
    const SimTK::State& s = *final_state;
    const ArmServoStatus st = arm->status(s);
    const SimTK::Transform X_GO = ~goals_WO.back() * objectPose(s);
    out.metrics["final_epsilon"] = numberOrNull(epsilon(s));
    out.metrics["final_goal_error_mm"] = X_GO.p().norm() / kMm;
    out.metrics["final_goal_error_deg"] = std::abs(X_GO.R().convertRotationToAngleAxis()[0]) / kDeg;
    out.metrics["final_image_error_px"] = numberOrNull(st.goal + 1 == static_cast<int>(goals_WO.size()) ? st.error_px : NAN);
    out.metrics["camera_frames"] = st.frames;
    out.metrics["lost_frames"] = st.lost_frames;
    mj["final_X_WO"] = poseJson(objectPose(s));
    if (grip) {
      // the fingers' final normal forces against the setpoint; the net contact force against the weight
      const std::vector<double> F = grip->normalForces(s);
      double worst = 0;
      for (size_t f = 0; f < F.size(); ++f) worst = std::max(worst, std::abs(F[f] - grip->setpoint(static_cast<int>(f))));
      const InternalForceSplit split = contactForceSplit(s, contacts->report(s));
      out.metrics["grip_fn_max_error_N"] = worst;
      out.metrics["internal_force_N"] = split.f_internal_N.norm();
      out.metrics["balancing_force_N"] = split.f_balancing_N.norm();
      out.metrics["contact_net_force_N"] = split.wrench.head<3>().norm();
    }
  }
  out.metrics["min_contacts_held"] = min_contacts_held == (1 << 30) ? 0 : min_contacts_held;
  out.files.emplace_back("monitor.json", mj.dump(2) + "\n");
  const long lost = out.metrics.contains("lost_frames") ? out.metrics["lost_frames"].get<long>() : 0;
  if (dropped)
    out.verdict = "dropped at t = " + formatDouble(drop_time_s) + " s (phase " + std::to_string(phaseAt(*this, drop_time_s)) +
                  "): the grasp did not hold the object (check objects.0.mu, arm.auto_grasp.grip_torque_Nm)";
  else if (out.metrics.contains("final_goal_error_mm"))
    out.verdict = std::string(slipped ? "held with slip" : "held") + ": " + std::to_string(goals_reached + 1) + " of " +
                  std::to_string(goals_WO.size()) + " goals servoed to, final error " +
                  formatDouble(std::round(out.metrics["final_goal_error_mm"].get<double>() * 100) / 100) + " mm, slip " +
                  formatDouble(std::round(max_slip_m / kMm * 100) / 100) + " mm" +
                  (lost > 0 ? ", lost track in " + std::to_string(lost) + " frames" : "");
}

class ArmKind : public ExperimentKind {
 public:
  std::string name() const override { return "arm"; }
  std::vector<std::string> sharedSections() const override {
    return {"hand", "initial", "objects", "contact_points", "contact_model", "integrator", "duration_s", "sample_interval_s", "output"};
  }
  std::shared_ptr<const KindConfig> parseOwn(const ConfigReader& r, const YAML::Node& section, YAML::Node& record) const override {
    if (!section) r.fail(YAML::Node(), "arm", "required section for kind 'arm' (arm.grasp, arm.servo.goals)");
    auto c = std::make_shared<ArmConfig>();
    record = armSection().parse(r, section, "arm", *c);
    return c;
  }
  std::vector<std::string> extraFiles() const override { return {"monitor.json"}; }
  std::unique_ptr<ExperimentRun> build(const Config& cfg) const override { return buildRun(cfg); }
  std::vector<std::string> plotCommand(const std::string& dir) const override { return {"vision_figures.py", dir}; }
};

}  // namespace

const ExperimentKind& armKind() {
  static const ArmKind kind;
  return kind;
}

}  // namespace handsim
