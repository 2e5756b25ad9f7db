// Auto-grasp controller (control/auto_grasp.h): the GraspIt! stop rule on the
// planar finger touching a sphere, free closing of the BarrettHand (ramp
// tracked to the joint limit, clutch never slips, distal stays on 1/3), and
// bad input.
#include "control/auto_grasp.h"

#include <gtest/gtest.h>

#include <cmath>

#include "contact/contact_force.h"
#include "sim/integrators.h"
#include "contact/link_contact_points.h"
#include "model/model_error.h"
#include "tests/test_util.h"

namespace handsim {
namespace {

// Tracking of a ramp by the servo: steady lag Kd v / Kp-free PD plus transients (rad).
constexpr double kRampTrackingTolRad = 0.02;
// A stopped joint holds: drift after the stop (rad).
constexpr double kHoldTolRad = 0.01;
// Coupling residual of an engaged clutch (rad): constraint tolerance scale.
constexpr double kCouplingTolRad = 1e-6;

SimulationOptions cvodeOptions(double t_final, const EventFunctions& ev) {
  SimulationOptions so;
  so.integrator = IntegratorKind::Cvode;
  so.t_final_s = t_final;
  so.sample_dt_s = 0.01;
  so.accuracy = 1e-6;
  so.events = ev;
  return so;
}

// Contact events followed by the controller's.
EventFunctions combined(const EventFunctions& ce, const AutoGraspController& ag) {
  EventFunctions ev;
  const int nce = ce.count;
  ev.count = nce + ag.eventCount();
  ev.eval = [ce, &ag, nce](const SimTK::State& s, double* g) {
    if (nce) ce.eval(s, g);
    ag.evalEvents(s, g + nce);
  };
  ev.on_start = [ce, &ag](SimTK::State& s) {
    if (ce.on_start) ce.on_start(s);
    ag.onStart(s);
  };
  ev.on_root = [ce, &ag, nce](SimTK::State& s, const int* dirs) {
    if (ce.on_root) ce.on_root(s, dirs);
    ag.onRoot(s, dirs + nce);
  };
  ev.on_end = ce.on_end;
  return ev;
}

AutoGraspMotor motor(double v, double kp, double kd) {
  AutoGraspMotor m;
  m.velocity = v;
  m.kp = kp;
  m.kd = kd;
  m.torque_limit = 1.0;
  m.grip_torque = 0.05;
  return m;
}

TEST(AutoGrasp, LinkInContactStopsJointsBeforeItLaterJointsKeepClosing) {
  // Planar finger, no gravity; a fixed sphere above link1: contact at q1 ≈ 24°
  // (|c_x sin q1 - c_z cos q1| = r_sphere + r_link).
  ModelOptions mo;
  mo.gravity_W = SimTK::Vec3(0);
  HandModel model(test::planarDescription(), mo);
  ContactObjectSpec ball;
  ball.name = "ball";
  ball.shape = ObjectShape::Sphere;
  ball.radius_m = 0.01;
  ball.X_WO = SimTK::Transform(SimTK::Vec3(0.03, 0, 0.03));
  ball.material.stiffness_N_per_m = 1e4;
  ball.material.damping_N_s_per_m = 5;
  ball.material.mu_static = ball.material.mu_dynamic = 0;
  LinkContactSampling sampling;
  sampling.spacing_m = 0.005;
  std::vector<ContactPointSpec> pts = linkContactPoints(model.description(), "link1", sampling);
  for (const auto& p : linkContactPoints(model.description(), "link2", sampling)) pts.push_back(p);
  ContactModel contacts(model, {ball}, pts);
  AutoGraspOptions ao;
  const double v = 1.0;
  ao.motors = {motor(v, 1.0, 0.02), motor(v, 1.0, 0.02)};
  const int link1 = static_cast<int>(model.description().findLink("link1"));
  ao.contact_status = [&](const SimTK::State& s, std::vector<bool>& in) {
    const auto rep = contacts.report(s);
    for (size_t i = 0; i < rep.size(); ++i)
      if (rep[i].active) in[model.description().findLink(pts[i].link)] = true;
  };
  AutoGraspController& ag = addAutoGrasp(model, ao);
  model.finalize();
  SimTK::State s = model.makeState();
  ASSERT_EQ(ag.jointsBefore(link1), std::vector<int>{model.jointIndex("j1")});

  double q1_at_stop = NAN, t_stop = NAN;
  const int q1 = model.joints()[model.jointIndex("j1")].q_index, q2 = model.joints()[model.jointIndex("j2")].q_index;
  const double T = 0.6;
  const SimulationResult r = simulate(model, s, cvodeOptions(T, combined(contacts.eventFunctions(), ag)),
                                      [&](const SimTK::State& st) {
                                        const AutoGraspStatus a = ag.status(st);
                                        if (std::isnan(t_stop) && a.motors[0].mode == MotorMode::Stopped) {
                                          t_stop = a.motors[0].stop_time_s;
                                          q1_at_stop = st.getQ()[q1];
                                        }
                                      });
  ASSERT_EQ(r.status, RunStatus::Ok) << r.reason;
  const AutoGraspStatus a = ag.status(s);
  // j1 stopped by link1, at the predicted contact angle
  ASSERT_EQ(a.motors[0].mode, MotorMode::Stopped);
  EXPECT_EQ(a.motors[0].stopped_by_link, link1);
  const double q1_contact = M_PI / 4 - std::asin(0.5 / std::sqrt(2.0));  // sin q - cos q = -0.5
  EXPECT_NEAR(q1_at_stop, q1_contact, 0.05);
  EXPECT_NEAR(s.getQ()[q1], q1_at_stop, kHoldTolRad);
  // j2 kept closing at v: q2(T) = v T minus the servo lag
  EXPECT_EQ(a.motors[1].mode, MotorMode::Running);
  EXPECT_NEAR(s.getQ()[q2], v * T, kRampTrackingTolRad);
  EXPECT_GT(s.getQ()[q2], s.getQ()[q1] + 0.1);
  EXPECT_GT(t_stop, 0.2);
  EXPECT_LT(t_stop, 0.5);
}

TEST(AutoGrasp, BarrettFreeClosingTracksRampToLimitWithoutBreakaway) {
  HandModel model(test::barrettDescription());
  AutoGraspOptions ao;
  const double v = 3.0;
  ao.motors = {motor(0, 2, 0.05), motor(v, 2, 0.05), motor(v, 2, 0.05), motor(v, 2, 0.05)};
  for (auto& m : ao.motors) m.torque_limit = 1.0;
  ao.breakaway = {{"f1_j3", 0.4}, {"f2_j3", 0.4}, {"f3_j3", 0.4}};
  ao.contact_status = [](const SimTK::State&, std::vector<bool>&) {};
  AutoGraspController& ag = addAutoGrasp(model, ao);
  model.finalize();
  SimTK::State s = model.makeState();
  const double upper = model.joints()[model.jointIndex("f1_j2")].upper;
  double max_tau = 0, max_coupling_err = 0;
  std::vector<int> q2, q3;
  for (const char* f : {"f1", "f2", "f3"}) {
    q2.push_back(model.joints()[model.jointIndex(std::string(f) + "_j2")].q_index);
    q3.push_back(model.joints()[model.jointIndex(std::string(f) + "_j3")].q_index);
  }
  double q_mid = NAN;
  EventFunctions none;
  const SimulationResult r = simulate(model, s, cvodeOptions(1.0, combined(none, ag)), [&](const SimTK::State& st) {
    const AutoGraspStatus a = ag.status(st);
    for (int k = 1; k < 4; ++k) max_tau = std::max(max_tau, std::abs(a.motors[k].tau));
    for (int k = 0; k < 3; ++k)
      max_coupling_err = std::max(max_coupling_err, std::abs(st.getQ()[q3[k]] - st.getQ()[q2[k]] / 3));
    if (std::abs(st.getTime() - 0.4) < 1e-9) q_mid = st.getQ()[q2[0]];
  });
  ASSERT_EQ(r.status, RunStatus::Ok) << r.reason;
  const AutoGraspStatus a = ag.status(s);
  for (const auto& c : a.clutches) {
    EXPECT_TRUE(c.engaged) << c.follower;
    EXPECT_EQ(c.breakaways, 0) << c.follower;
  }
  // free closing needs less than the breakaway torque: gravity + inertia only
  EXPECT_LT(max_tau, 0.4);
  EXPECT_LT(max_coupling_err, kCouplingTolRad);
  // the ramp q = v t is tracked, then clipped at the proximal limit (140°)
  EXPECT_NEAR(q_mid, v * 0.4, kRampTrackingTolRad);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.getQ()[q2[k]], upper, kRampTrackingTolRad);
}

TEST(AutoGrasp, BadInputNamesTheKey) {
  HandModel model(test::barrettDescription());
  AutoGraspOptions ao;
  ao.contact_status = [](const SimTK::State&, std::vector<bool>&) {};
  auto message = [&](const AutoGraspOptions& o) {
    try {
      AutoGraspController c(model, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  ao.motors.assign(3, motor(1, 1, 0));
  EXPECT_NE(message(ao).find("motors"), std::string::npos);
  ao.motors.assign(4, motor(1, 1, 0));
  ao.motors[2].kp = -1;
  EXPECT_NE(message(ao).find("kp of joint 'f2_j2'"), std::string::npos) << message(ao);
  ao.motors[2].kp = 1;
  ao.breakaway = {{"f1_j2", 0.3}};
  EXPECT_NE(message(ao).find("breakaway follower 'f1_j2'"), std::string::npos) << message(ao);
  ao.breakaway = {{"f9_j3", 0.3}};
  EXPECT_NE(message(ao).find("f9_j3"), std::string::npos);
  ao.breakaway = {{"f1_j3", -0.3}};
  EXPECT_NE(message(ao).find("breakaway torque of 'f1_j3'"), std::string::npos) << message(ao);
  ao.breakaway.clear();
  ao.contact_status = nullptr;
  EXPECT_NE(message(ao).find("contact_status"), std::string::npos);
  EXPECT_THROW(model.coupler(model.jointIndex("f1_j2")), ModelError);
}

}  // namespace
}  // namespace handsim
