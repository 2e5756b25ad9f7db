// The shared operational-space quantities (control/operational_space.h):
//  - on the planar finger, Λ = (J M⁻¹ Jᵀ)⁻¹ from Simbody equals the closed form
//    from the planar J and M ([Barrett2013] secs. IV-V) up to the orthogonal change
//    of task axes (its trace and determinant), and b_a = C q̇ + G the closed form;
//  - on the coupled Barrett finger (S not the identity): J_a J̄ = I, N J_aᵀ = 0
//    (the null-space torque makes no task force) and J̄ᵀ N = 0, to ε-scaled bounds;
//  - operationalTorque is J_aᵀ F + N (b_a - c q̇) term by term.
#include "control/operational_space.h"

#include <gtest/gtest.h>

#include <limits>

#include "control/task_space_control.h"
#include "model/planar_dynamics.h"
#include "model/planar_kinematics.h"
#include "model/urdf_loader.h"
#include "tests/control_test_util.h"
#include "tests/planar_finger_inertia.h"

using namespace handsim;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

std::string hand(const std::string& f) { return std::string(HANDSIM_SOURCE_DIR) + "/model/hands/" + f; }

Eigen::MatrixXd axes(const StationTask& t) {
  Eigen::MatrixXd P(t.axes_W.size(), 3);
  for (size_t i = 0; i < t.axes_W.size(); ++i)
    for (int c = 0; c < 3; ++c) P(i, c) = t.axes_W[i][c];
  return P;
}

struct Fingers {
  HandModel model;
  ControllerModel cm;
  SimTK::State s;
  explicit Fingers(const std::string& urdf) : model(loadUrdfFile(hand(urdf))), cm(model, ModelMismatch{}) {
    model.finalize();
    s = model.makeState();
  }
  int na() const { return cm.actuation().na(); }
  void setState(const SimTK::Vector& q_a, const SimTK::Vector& u_a) {
    setActuatedQ(model, s, q_a);
    setActuatedU(model, s, u_a);
    model.system().realize(s, SimTK::Stage::Velocity);
  }
  OperationalSpace compute(const StationTask& task, const SimTK::Vector& qdot_a) {
    const Eigen::MatrixXd P = axes(task);
    const LinkInfo& li = model.link(task.link);
    OperationalSpace os(InverseDynamicsWorkspace(model, cm.actuation()), na(), static_cast<int>(P.rows()));
    computeOperationalSpace(model, cm.actuation(), s, li.mobod, li.X_BL * task.p_L, P, qdot_a, os);
    return os;
  }
};

}  // namespace

TEST(OperationalSpace, PlanarLambdaAndBiasMatchTheClosedForm) {
  const SimTK::Vector q = test::vec({0.5, 0.9}), u = test::vec({0.7, -1.3});
  Fingers su("planar_finger.urdf");
  su.setState(q, u);
  const StationTask task = fingertipTask(su.model, "tip");
  ASSERT_EQ(task.axes_W.size(), 2u);
  const OperationalSpace os = su.compute(task, u);
  // closed form: Λ_plane = (J M⁻¹ Jᵀ)⁻¹ in the plane's (x, y) axes
  const PlanarFingerInertia pi = handsim::testing::planarFingerInertia();
  const Eigen::Vector2d qe(q[0], q[1]), ue(u[0], u[1]);
  const Eigen::Matrix2d J = planarJacobian(PlanarFingerGeometry{}, qe), M = planarMassMatrix(pi, qe);
  const Eigen::Matrix2d Lambda_cf = (J * M.inverse() * J.transpose()).inverse();
  // the task axes are the plane's axes up to an orthogonal map Q: Λ = Q Λ_plane Qᵀ keeps trace and det
  const double scale = Lambda_cf.norm();
  constexpr double kInertiaTol = 1e-6;  // the URDF's inertias are given to 8 digits
  EXPECT_NEAR(os.Lambda.trace(), Lambda_cf.trace(), kInertiaTol * scale);
  EXPECT_NEAR(os.Lambda.determinant(), Lambda_cf.determinant(), kInertiaTol * scale * scale);
  // b_a = C q̇ + G (the closed form's C q̇ is the whole velocity term)
  const Eigen::Vector2d b_cf = planarCoriolis(pi, qe, ue) + planarGravity(pi, qe);
  EXPECT_NEAR(os.b[0], b_cf[0], kInertiaTol * b_cf.norm());
  EXPECT_NEAR(os.b[1], b_cf[1], kInertiaTol * b_cf.norm());
  // J̇u: the planar closed form's acceleration bias has the same length
  const Eigen::Vector2d Jdotu_cf = planarJdotQdot(PlanarFingerGeometry{}, qe, ue);
  constexpr double kGeometryTol = 1e-12;  // the link lengths are exact
  EXPECT_NEAR(os.Jdotu.norm(), Jdotu_cf.norm(), kGeometryTol * Jdotu_cf.norm());
}

TEST(OperationalSpace, CoupledFingerProjectorsAreConsistent) {
  // the coupled Barrett finger F1 (spread + coupled flexion), one task axis given
  Fingers su("barrett_bh8.urdf");
  const int na = su.na();
  ASSERT_GE(na, 2);
  SimTK::Vector q_a(na), u_a(na), qdot_a(na);
  for (int i = 0; i < na; ++i) {
    q_a[i] = 0.2 + 0.1 * i;
    u_a[i] = qdot_a[i] = 0.3 - 0.2 * i;
  }
  su.setState(q_a, u_a);
  const StationTask task{"f1_tip", SimTK::Vec3(0), {SimTK::UnitVec3(0, 0, 1)}};
  const OperationalSpace os = su.compute(task, qdot_a);
  const Eigen::MatrixXd P = axes(task);
  const int k = static_cast<int>(P.rows());
  const double tol = 100 * kEps * na;
  // J_a J̄ = I (k x k)
  EXPECT_LE((os.Ja * os.Jbar - Eigen::MatrixXd::Identity(k, k)).norm(), tol);
  // N J_aᵀ = 0 and J̄ᵀ N = 0, relative to |J_a|
  EXPECT_LE((os.Nt * os.Ja.transpose()).norm(), tol * os.Ja.norm());
  EXPECT_LE((os.Jbar.transpose() * os.Nt).norm(), tol * os.Jbar.norm());
  // operationalTorque = J_aᵀ F + N (b - c q̇), term by term
  Eigen::VectorXd F(k), tau;
  F << 1.5;
  const double c = 0.01;
  operationalTorque(os, F, c, tau);
  Eigen::VectorXd expected = os.Ja.transpose() * F;
  for (int i = 0; i < na; ++i)
    for (int j = 0; j < na; ++j) expected[i] += os.Nt(i, j) * (os.b[j] - c * qdot_a[j]);
  EXPECT_LE((tau - expected).norm(), tol * (expected.norm() + os.b.norm()));
}
