// Joint computed torque ([Barrett2013] eqs. 14-16) against closed forms:
//  - exact model, no contact: e(t) follows the solution of ë + Kd ė + Kp e = 0
//    from its initial error (planar finger; coupled Barrett hand, all fingers);
//  - Table II targets reached (uncoupled Barrett model, as the paper);
//  - global mass mismatch α: the error obeys ë + αKd ė + αKp e = -(α-1)(q̈d + M⁻¹n),
//    bounded by a derived bound (closed-form planar dynamics as the oracle);
//  (gain checks and saturation: tests/hand_controller_test.cpp)
#include "control/computed_torque.h"

#include <gtest/gtest.h>

#include "tests/control_test_util.h"
#include "tests/planar_finger_inertia.h"

#include <cmath>
#include <cstdio>
#include <functional>

#include "model/planar_dynamics.h"
#include "model/urdf_loader.h"
#include "model/units.h"

using namespace handsim;

namespace {

constexpr double kIntegratorAccuracy = 1e-10;
constexpr double kConstraintTol = 1e-12;
constexpr double kClosedFormTol_rad = 1e-6;   // acceptance bound: max deviation over 2 s
constexpr double kTableIITol_deg = 0.01;      // acceptance bound on the Table II targets
constexpr double kSample_s = 1e-3;

std::string hand(const std::string& f) { return std::string(HANDSIM_SOURCE_DIR) + "/model/hands/" + f; }

// Closed-form e(t) of ë + kd ė + kp e = 0 from (e0, ė0).
double closedFormError(double kp, double kd, double e0, double ed0, double t) {
  const double wn = std::sqrt(kp), zeta = kd / (2 * wn);
  if (std::abs(zeta - 1) < 1e-12) return std::exp(-wn * t) * (e0 + (ed0 + wn * e0) * t);
  if (zeta < 1) {
    const double wd = wn * std::sqrt(1 - zeta * zeta);
    return std::exp(-zeta * wn * t) * (e0 * std::cos(wd * t) + (ed0 + zeta * wn * e0) / wd * std::sin(wd * t));
  }
  const double r1 = -zeta * wn + wn * std::sqrt(zeta * zeta - 1), r2 = -zeta * wn - wn * std::sqrt(zeta * zeta - 1);
  // A + B = e0, r1 A + r2 B = ė0
  const double A = (ed0 - r2 * e0) / (r1 - r2), B = e0 - A;
  return A * std::exp(r1 * t) + B * std::exp(r2 * t);
}

void simulate(HandModel& model, SimTK::State& state, double t_end, const std::function<void(const SimTK::State&)>& f) {
  test::simulateSampled(model, state, t_end, kSample_s, kIntegratorAccuracy, kConstraintTol, f);
}

using test::sci;
using test::vec;

// Runs the closed-form oracle: initial error e0 = q_d(0) - q(0) (q̇(0) = 0),
// returns the max |e(t) - e_closed(t)| over all DOFs and samples.
double maxClosedFormDeviation(HandModel& model, std::shared_ptr<const JointReference> ref, const JointGains& gains,
                              const SimTK::Vector& q_start, double t_end) {
  JointComputedTorque& ct = addJointComputedTorque(model, ref, gains);
  model.finalize();
  SimTK::State s = model.makeState();
  setActuatedQ(model, s, q_start);
  const int na = model.numActuated();
  SimTK::Vector qd0, qdd0, qddd0;
  ref->evaluate(0, qd0, qdd0, qddd0);
  double worst = 0;
  simulate(model, s, t_end, [&](const SimTK::State& st) {
    const ControlSample cs = ct.sample(st);
    for (int a = 0; a < na; ++a) {
      const double e = cs.q_des[a] - cs.q[a];
      const double e_cf = closedFormError(gains.kp_per_s2[a], gains.kd_per_s[a], qd0[a] - q_start[a], qdd0[a], st.getTime());
      worst = std::max(worst, std::abs(e - e_cf));
    }
  });
  return worst;
}

}  // namespace

TEST(ComputedTorque, PlanarFingerErrorFollowsClosedForm) {
  HandModel model(loadUrdfFile(hand("planar_finger.urdf")));
  // Exponential reference (eq. 17) and a min-jerk one, critically damped and under-damped gains.
  auto ref = makeJointExponential(vec({0.2, 0.4}), vec({0.9, 1.2}), 0.15);
  JointGains g = gainsFromNaturalFrequency({20, 30}, {1.0, 0.7});
  const double dev = maxClosedFormDeviation(model, ref, g, vec({0.25, 0.3}), 2.0);
  RecordProperty("max_deviation_rad", sci(dev));
  EXPECT_LE(dev, kClosedFormTol_rad);
}

TEST(ComputedTorque, PlanarFingerMinimumJerkFollowsClosedForm) {
  HandModel model(loadUrdfFile(hand("planar_finger.urdf")));
  auto ref = makeJointMinimumJerk(vec({0.0, 0.5}), vec({1.0, -0.5}), 0.0, 1.0);
  const double dev = maxClosedFormDeviation(model, ref, uniformGains(2, 25, 1.0), vec({-0.1, 0.6}), 2.0);
  RecordProperty("max_deviation_rad", sci(dev));
  EXPECT_LE(dev, kClosedFormTol_rad);
}

// Coupled Barrett model (the real hand: distal joints follow f*_j2 at 1/3,
// F2's spread follows F1's): 4 actuated DOFs, f1_spread, f1_j2, f2_j2, f3_j2.
TEST(ComputedTorque, CoupledBarrettEachFingerFollowsClosedForm) {
  HandModel model(loadUrdfFile(hand("barrett_bh8.urdf")));
  ASSERT_EQ(model.numActuated(), 4);
  auto ref = makeJointExponential(vec({0.3, 0.4, 0.5, 0.6}), vec({0.6, 1.2, 0.9, 1.4}), 0.2);
  JointGains g = gainsFromNaturalFrequency({15, 20, 25, 30}, {1.0, 1.0, 0.8, 1.2});
  const double dev = maxClosedFormDeviation(model, ref, g, vec({0.35, 0.45, 0.55, 0.65}), 2.0);
  RecordProperty("max_deviation_rad", sci(dev));
  EXPECT_LE(dev, kClosedFormTol_rad);
}

// Table II of [Barrett2013] drives joints 2 and 3 of each finger to independent
// targets, which the real hand's 1/3 coupling forbids (the paper drives each
// joint by its own torque): this uses the UNCOUPLED Barrett model
// (ModelOptions.enforce_mimic = false), with the spreads held at 0.
TEST(ComputedTorque, TableIITargetsReachedWithUncoupledBarrett) {
  ModelOptions opt;
  opt.enforce_mimic = false;
  HandModel model(loadUrdfFile(hand("barrett_bh8.urdf")), opt);
  ASSERT_EQ(model.numActuated(), 8);
  const std::map<std::string, double> target_deg{{"f1_j2", 25}, {"f1_j3", 35}, {"f2_j2", 10},
                                                 {"f2_j3", 25}, {"f3_j2", 15}, {"f3_j3", 30}};
  SimTK::Vector q0(8, 0.0), qf(8, 0.0);
  for (int a = 0; a < 8; ++a) {
    const std::string& name = model.joints()[model.actuatedJoints()[a]].name;
    auto it = target_deg.find(name);
    qf[a] = it == target_deg.end() ? 0.0 : it->second * kDeg;
  }
  const double T = 0.1;      // eq. 17 time constant
  const double t_settle = 1.5;  // e^(-15) * 35° ≈ 1e-5°: the reference has settled
  auto ref = makeJointExponential(q0, qf, T);
  JointComputedTorque& ct = addJointComputedTorque(model, ref, uniformGains(8, 20, 1.0));
  model.finalize();
  SimTK::State s = model.makeState();
  double worst_deg = 0;
  simulate(model, s, 2.0, [&](const SimTK::State& st) {
    if (st.getTime() < t_settle) return;
    const ControlSample cs = ct.sample(st);
    for (int a = 0; a < 8; ++a) worst_deg = std::max(worst_deg, std::abs(cs.q[a] - qf[a]) / kDeg);
  });
  RecordProperty("max_error_deg", sci(worst_deg));
  EXPECT_LE(worst_deg, kTableIITol_deg);
}

// Mismatch: the controller believes every link is α times heavier (masses and
// inertias). Then M̂ = αM, Ĉ = αC, Ĝ = αG exactly, and with τ = M̂v + n̂ the
// plant gives q̈ = αv + (α-1)M⁻¹n, i.e.
//   ë + αKd ė + αKp e = w(t),  w = -(α-1)(q̈d + M⁻¹ n(q, q̇)).
// Per joint e = ẽ_h + h̃ * w with ẽ_h the homogeneous solution for the scaled
// gains and h̃ the impulse response of 1/(s² + αKd s + αKp). For ζ√α >= 1,
// h̃ >= 0 and ‖h̃‖₁ = 1/(αKp), so
//   |e_i(t) - ẽ_h,i(t)| <= (α-1)/(αKp) sup_{s<=t} |q̈d,i + (M⁻¹n)_i|,
// evaluated with the closed-form planar dynamics (model/planar_dynamics.h).
TEST(ComputedTorque, MassMismatchErrorStaysWithinDerivedBound) {
  HandModel model(loadUrdfFile(hand("planar_finger.urdf")));
  const double alpha = 1.3, wn = 20, zeta = 1.0;
  ControllerOptions opt;
  opt.mismatch.mass_scale = alpha;
  JointGains g = uniformGains(2, wn, zeta);
  auto ref = makeJointMinimumJerk(vec({0.2, 0.4}), vec({1.2, 1.4}), 0.0, 0.8);
  const SimTK::Vector q_start = vec({0.1, 0.5});
  JointComputedTorque& ct = addJointComputedTorque(model, ref, g, opt);
  model.finalize();
  SimTK::State s = model.makeState();
  setActuatedQ(model, s, q_start);
  // Plant parameters from planar_finger.urdf (uniform rods).
  const PlanarFingerInertia p = handsim::testing::planarFingerInertia();
  constexpr double kSlack_rad = 1e-8;  // integration error allowance (accuracy 1e-10)
  double sup_w[2] = {0, 0}, worst_ratio = 0, nominal_dev = 0;
  simulate(model, s, 2.0, [&](const SimTK::State& st) {
    const ControlSample cs = ct.sample(st);
    const Eigen::Vector2d q(cs.q[0], cs.q[1]), qd(cs.qdot[0], cs.qdot[1]);
    // M⁻¹ n, n = C q̇ + G (closed form)
    const Eigen::Vector2d Minv_n =
        planarMassMatrix(p, q).ldlt().solve(planarCoriolis(p, q, qd) + planarGravity(p, q));
    const double t = st.getTime();
    for (int i = 0; i < 2; ++i) {
      sup_w[i] = std::max(sup_w[i], std::abs(cs.qddot_des[i] + Minv_n[i]));
      const double e = cs.q_des[i] - cs.q[i];
      const double e0 = 0.2 * (i == 0) + 0.4 * (i == 1) - q_start[i];
      const double e_h = closedFormError(alpha * g.kp_per_s2[i], alpha * g.kd_per_s[i], e0, 0.0, t);
      const double bound = (alpha - 1) / (alpha * g.kp_per_s2[i]) * sup_w[i] + kSlack_rad;
      EXPECT_LE(std::abs(e - e_h), bound) << "joint " << i << " t=" << t;
      worst_ratio = std::max(worst_ratio, std::abs(e - e_h) / bound);
      nominal_dev = std::max(nominal_dev, std::abs(e - closedFormError(g.kp_per_s2[i], g.kd_per_s[i], e0, 0.0, t)));
    }
  });
  // The mismatch is real: the error leaves the nominal closed form.
  EXPECT_GT(nominal_dev, 100 * kClosedFormTol_rad);
  RecordProperty("bound_use_ratio", sci(worst_ratio));
  RecordProperty("deviation_from_nominal_rad", sci(nominal_dev));
}
