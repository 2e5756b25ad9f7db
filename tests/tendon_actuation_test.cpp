// Tendon actuation (control/tendon_actuation.h) on the JAMIA hand: the joint
// torques τj = T bj − Kj θj, the tension profile, a free finger's equilibrium
// and bad tendon specs. The envelope grasp of kind `tendon` against the [JamiaHand]
// statics is tested in tests/tendon_kind_test.cpp.
#include "control/tendon_actuation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "sim/integrators.h"
#include "model/urdf_loader.h"

namespace handsim {
namespace {

const std::string kUrdf = std::string(HANDSIM_SOURCE_DIR) + "/model/hands/jamia_hand.urdf";

// Free finger: θ = T b / K reached to this (rad) after settling.
constexpr double kFreeEquilibriumTol_rad = 1e-7;
// Torques applied by the force element equal tendonJointTorques (same arithmetic).
constexpr double kTorqueTol_Nm = 1e-15;

// Per-joint moment arms with every phalanx pressing on the 20 mm cylinder
// (with the paper's uniform b the middle phalanx pulls away: f2 < 0).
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

}  // namespace
}  // namespace handsim
