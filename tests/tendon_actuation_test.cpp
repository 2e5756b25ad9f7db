// Tendon actuation (control/tendon_actuation.h) on the JAMIA hand, and the
// envelope grasp (experiments/tendon_grasp.h) against the seed 003 statics
// (model/tendon_statics.h): at equilibrium the simulated phalanx contact forces
// satisfy the moment balances about every joint.
#include "control/tendon_actuation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "contact/integrators.h"
#include "experiments/tendon_grasp.h"
#include "model/urdf_loader.h"

namespace handsim {
namespace {

const std::string kUrdf = std::string(HANDSIM_SOURCE_DIR) + "/model/hands/jamia_hand.urdf";

// Relative tolerance of the moment balances at equilibrium (issue 7).
constexpr double kBalanceRelTol = 1e-6;
// "Settled": joint speeds below this (rad/s). Damping c θ̇ is then < 1e-3 × 1e-9
// N m, far below kBalanceRelTol × T b (~1e-7 N m).
constexpr double kSettledSpeed_rad_per_s = 1e-9;
// Free finger: θ = T b / K reached to this (rad) after settling.
constexpr double kFreeEquilibriumTol_rad = 1e-7;
// Torques applied by the force element equal tendonJointTorques (same arithmetic).
constexpr double kTorqueTol_Nm = 1e-15;

// Per-joint moment arms with every phalanx pressing on the 20 mm cylinder
// (with the seed's uniform b the middle phalanx pulls away: f2 < 0).
TendonFinger envelopeFinger() {
  TendonFinger f = jamiaFinger();
  f.tendon_moment_arm_m = Eigen::Vector3d(0.025, 0.010, 0.004);
  return f;
}

TEST(TendonActuation, TorquesAreTbMinusKTheta) {
  HandModel model(loadUrdfFile(kUrdf), ModelOptions{});
  TendonActuation& ta = addTendonActuation(model, jamiaTendons(envelopeFinger(), jamiaThumb(), TensionProfile::constant(7)));
  model.finalize();
  SimTK::State s = model.makeState();
  for (int i = 0; i < s.getNQ(); ++i) s.updQ()[i] = 0.1 * (i + 1);
  model.system().realize(s, SimTK::Stage::Dynamics);
  ASSERT_EQ(ta.tendons().size(), 4u);
  for (int k = 0; k < 4; ++k) {
    const Eigen::VectorXd th = ta.jointAngles(s, k);
    const Eigen::VectorXd expect = tendonJointTorques(ta.tendons()[k].finger, th, 7);
    EXPECT_LE((ta.jointTorques(s, k) - expect).cwiseAbs().maxCoeff(), kTorqueTol_Nm);
  }
  // what Simbody receives as mobility forces
  SimTK::Vector_<SimTK::SpatialVec> bf(model.matter().getNumBodies(), SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
  SimTK::Vector_<SimTK::Vec3> pf;
  SimTK::Vector mf(s.getNU(), 0.0);
  ta.calcForce(s, bf, pf, mf);
  const Eigen::VectorXd t0 = ta.jointTorques(s, 0);
  EXPECT_EQ(mf[model.joints()[model.jointIndex("index_j2")].q_index], t0[1]);
}

TEST(TendonActuation, RampProfile) {
  const TensionProfile p = TensionProfile::ramp(2, 12, 1, 0.5);
  EXPECT_EQ(p.at(0.5), 2);
  EXPECT_DOUBLE_EQ(p.at(1.25), 7);
  EXPECT_EQ(p.at(3), 12);
  EXPECT_EQ(TensionProfile::constant(4).at(-1), 4);
}

TEST(TendonActuation, FreeFingerSettlesAtTbOverK) {
  // gravity off, no contact: each joint balances T bj = Kj θj on its own
  ModelOptions mo;
  mo.gravity_W = SimTK::Vec3(0);
  HandModel model(loadUrdfFile(kUrdf), mo);
  const double T = 1;  // θ = T b / K stays inside the 0-90° range
  TendonActuation& ta = addTendonActuation(model, jamiaTendons(envelopeFinger(), jamiaThumb(), TensionProfile::constant(T)));
  model.finalize();
  SimTK::State s = model.makeState();
  SimulationOptions so;
  so.t_final_s = 6;
  so.sample_dt_s = 1;
  so.accuracy = 1e-9;
  ASSERT_EQ(simulate(model, s, so, [](const SimTK::State&) {}).status, RunStatus::Ok);
  for (int k = 0; k < 4; ++k) {
    const TendonFinger& f = ta.tendons()[k].finger;
    const Eigen::VectorXd th = ta.jointAngles(s, k);
    for (int j = 0; j < f.phalanges(); ++j)
      EXPECT_NEAR(th[j], T * f.tendon_moment_arm_m[j] / f.spring_stiffness_Nm_per_rad[j], kFreeEquilibriumTol_rad)
          << ta.tendons()[k].name << " joint " << j;
  }
}

TEST(TendonActuation, BadTendonsNameTheJoint) {
  HandModel model(loadUrdfFile(kUrdf), ModelOptions{});
  auto err = [&](std::vector<TendonSpec> t) {
    try {
      TendonActuation a(model, t);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::vector<TendonSpec> t = jamiaTendons(jamiaFinger(), jamiaThumb(), TensionProfile::constant(1));
  t[0].joints[1] = "index_j9";
  EXPECT_NE(err(t).find("tendon 'index': no joint 'index_j9'"), std::string::npos) << err(t);
  t = jamiaTendons(jamiaFinger(), jamiaThumb(), TensionProfile::constant(1));
  t[1].joints[0] = "index_j1";
  EXPECT_NE(err(t).find("tendon 'middle': joint 'index_j1' is driven by two tendons"), std::string::npos) << err(t);
  t = jamiaTendons(jamiaFinger(), jamiaThumb(), TensionProfile::constant(1));
  t[3].joints.push_back("ring_j3");
  EXPECT_NE(err(t).find("tendon 'thumb': 3 joints for a finger of 2 phalanges"), std::string::npos) << err(t);
  t = jamiaTendons(jamiaFinger(), jamiaThumb(), TensionProfile::ramp(0, 1, 0, -1));
  EXPECT_NE(err(t).find("tendon 'index': tension"), std::string::npos) << err(t);
}

TEST(TendonGrasp, EquilibriumSatisfiesSeedMomentBalances) {
  TendonGraspSetup su;
  su.urdf = kUrdf;
  su.fingers = {"index"};
  su.finger = envelopeFinger();
  su.tension = TensionProfile::ramp(0, 20, 0, 0.3);
  su.duration_s = 1.2;
  su.sample_interval_s = 0.05;
  const std::string out = (std::filesystem::temp_directory_path() / "handsim_tendon_grasp_test").string();
  std::filesystem::remove_all(out);
  const TendonGraspResult r = runTendonGrasp(su, out);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_TRUE(std::filesystem::exists(out + "/tendon_grasp.csv"));
  EXPECT_TRUE(std::filesystem::exists(out + "/tendon_grasp.json"));
  const TendonFinger& f = su.finger;
  const double T = r.tension_N;
  const double scale = T * f.tendon_moment_arm_m.cwiseAbs().maxCoeff();  // N m
  const Eigen::VectorXd& th = r.theta_rad[0];
  EXPECT_LE(r.thetadot_rad_per_s[0].cwiseAbs().maxCoeff(), kSettledSpeed_rad_per_s);
  for (int j = 0; j < 3; ++j) {
    EXPECT_GT(th[j], 0) << j;
    EXPECT_LT(th[j], M_PI / 2) << j;  // no joint on its stop
  }
  // every phalanx presses on the cylinder
  Eigen::Vector3d fsim, rsim;
  for (int i = 0; i < 3; ++i) {
    const PhalanxContact& pc = r.phalanges[0][i];
    EXPECT_GT(pc.active_points, 0) << "phalanx " << i + 1;
    EXPECT_GT(pc.normal_force_N, 0) << "phalanx " << i + 1;
    fsim[i] = pc.normal_force_N;
    rsim[i] = pc.r_m;
  }
  // 1. exact statics of the simulation: τ_tendon + τ_contact = 0 at every joint
  const Eigen::VectorXd total = r.tendon_torque_Nm[0] + r.contact_torque_Nm[0];
  EXPECT_LE(total.cwiseAbs().maxCoeff(), kBalanceRelTol * scale) << total.transpose();
  // 2. seed 003 eq. 3 and siblings with the simulated θ, r, f: Σ a_ji f_i + Kθ − T b equals
  //    the tangential contacts' torque (zero in the seed's idealisation of normal forces)
  const Eigen::VectorXd seed = momentBalanceResiduals(f, th, rsim, T, fsim);
  const Eigen::VectorXd& tan = r.tangential_torque_Nm[0];
  EXPECT_LE((seed - tan).cwiseAbs().maxCoeff(), kBalanceRelTol * scale) << seed.transpose() << " vs " << tan.transpose();
  // 3. closed form: A (f_sim − f_closed) = τ_tan, i.e. f_sim = f_closed + A⁻¹ τ_tan
  const Eigen::VectorXd fclosed = contactForcesClosedForm(f, th, rsim, T);
  const Eigen::MatrixXd A = contactMomentArms(f, th, rsim);
  const Eigen::VectorXd fcorr = fclosed + A.triangularView<Eigen::Upper>().solve(tan);
  EXPECT_LE((fsim - fcorr).cwiseAbs().maxCoeff(), kBalanceRelTol * fsim.cwiseAbs().maxCoeff())
      << fsim.transpose() << " vs " << fcorr.transpose();
  std::cout << "[ tendon ] T = " << T << " N, theta = " << th.transpose() << " rad, f_sim = " << fsim.transpose()
            << " N, r = " << rsim.transpose() << " m, f_closed(normal only) = " << fclosed.transpose()
            << " N, tangential torque / (T b_max) = " << (tan / scale).transpose()
            << ", balance residual / (T b_max) = " << (total / scale).transpose() << "\n"
            << "[ tendon ] force closure: frictionless " << r.quality_frictionless.force_closure << " ("
            << r.quality_frictionless.degenerate_reason << "), mu = " << su.grasp_mu << ": "
            << r.quality_with_friction.force_closure << " eps " << r.quality_with_friction.epsilon << " ("
            << r.quality_with_friction.degenerate_reason << ")\n";
}

TEST(TendonGrasp, UniformSeedArmLosesTheMiddlePhalanx) {
  // the earlier finding: with the seed's uniform arm (jamiaFinger: b = 8 mm at every joint) the
  // closed form gives f2 < 0 at the envelope pose reached with the per-joint arms
  TendonGraspSetup su;
  su.urdf = kUrdf;
  su.fingers = {"index"};
  su.finger = envelopeFinger();
  su.tension = TensionProfile::ramp(0, 20, 0, 0.3);
  su.duration_s = 1.2;
  su.sample_interval_s = 0.1;
  const TendonGraspResult r = runTendonGrasp(su);
  ASSERT_TRUE(r.ok) << r.reason;
  Eigen::Vector3d rr;
  for (int i = 0; i < 3; ++i) rr[i] = r.phalanges[0][i].r_m;
  const TendonFinger seed = TendonFinger::seedUniformArm(su.finger.length_m, su.finger.spring_stiffness_Nm_per_rad,
                                                         jamiaFinger().tendon_moment_arm_m[0]);
  const Eigen::VectorXd f = contactForcesClosedForm(seed, r.theta_rad[0], rr, r.tension_N);
  EXPECT_LT(f[1], 0) << f.transpose();
}

}  // namespace
}  // namespace handsim

namespace handsim {
namespace {

TEST(TendonGrasp, ThreeFingerEnvelopeBalancesAndClosure) {
  TendonGraspSetup su;
  su.urdf = kUrdf;
  su.finger = envelopeFinger();
  su.tension = TensionProfile::ramp(0, 20, 0, 0.3);
  su.duration_s = 1.2;
  su.sample_interval_s = 0.1;
  const TendonGraspResult r = runTendonGrasp(su);
  ASSERT_TRUE(r.ok) << r.reason;
  ASSERT_EQ(r.fingers.size(), 3u);
  const double scale = r.tension_N * su.finger.tendon_moment_arm_m.cwiseAbs().maxCoeff();
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_LE((r.tendon_torque_Nm[k] + r.contact_torque_Nm[k]).cwiseAbs().maxCoeff(), kBalanceRelTol * scale) << k;
    for (const PhalanxContact& pc : r.phalanges[k]) EXPECT_GT(pc.normal_force_N, 0) << r.fingers[k] << pc.phalanx;
  }
  // Theory: frictionless contacts on a cylinder have normals through its axis and
  // perpendicular to it, so no contact resists a force along the axis (or a torque
  // about it): never force closure.
  EXPECT_FALSE(r.quality_frictionless.force_closure);
  std::cout << "[ tendon ] 3 fingers: " << r.quality_frictionless.num_wrenches << " frictionless wrenches, closure "
            << r.quality_frictionless.force_closure << " (" << r.quality_frictionless.degenerate_reason << ", rank "
            << r.quality_frictionless.affine_rank << "); mu = " << su.grasp_mu << ": closure "
            << r.quality_with_friction.force_closure << ", eps " << r.quality_with_friction.epsilon << ", volume "
            << r.quality_with_friction.volume << " (" << r.quality_with_friction.degenerate_reason << ")\n";
}

}  // namespace
}  // namespace handsim

namespace handsim {
namespace {

TEST(TendonGraspConfig, ShippedConfigParsesAndBadKeysNameFileLineKey) {
  const std::string cfg = std::string(HANDSIM_SOURCE_DIR) + "/experiments/configs/jamia_envelope_grasp.yaml";
  const TendonGraspSetup su = loadTendonGraspConfig(cfg);
  EXPECT_DOUBLE_EQ(su.finger.tendon_moment_arm_m[0], 0.025);
  EXPECT_DOUBLE_EQ(su.tension.end_N, 20);
  EXPECT_EQ(su.fingers.size(), 3u);
  auto err = [&](const std::string& text) {
    try {
      parseTendonGraspConfig(YAML::Load(text), cfg);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string hand = "hand:\n  urdf: ../../model/hands/jamia_hand.urdf\n";
  std::string e = err(hand + "cylinder:\n  radius: 3\n");
  EXPECT_NE(e.find("jamia_envelope_grasp.yaml:4: cylinder.radius: unknown key; did you mean 'radius_mm'"), std::string::npos) << e;
  e = err(hand + "tendon:\n  moment_arms_mm: [1, 2]\n");
  EXPECT_NE(e.find(":4: tendon.moment_arms_mm: expected a list of 3 numbers"), std::string::npos) << e;
  e = err(hand + "fingers: [index, pinky]\n");
  EXPECT_NE(e.find(":3: fingers: 'pinky' is not one of"), std::string::npos) << e;
  e = err(hand + "tendon:\n  tension_N: {from: 0, to: 5, ramp_s: -1}\n");
  EXPECT_NE(e.find("tendon.tension_N.ramp_s: must be >= 0"), std::string::npos) << e;
}

}  // namespace
}  // namespace handsim
