// ControllerModel: the perturbed description (masses, inertias, lengths), the
// actuation map equals HandModel::couplingMatrix, the copy's state follows the
// plant, and inverse dynamics of an α-heavier model is α times the plant's.
#include "control/controller_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "control/computed_torque.h"
#include "model/urdf_loader.h"

using namespace handsim;

namespace {
std::string hand(const std::string& f) { return std::string(HANDSIM_SOURCE_DIR) + "/model/hands/" + f; }
constexpr double kRoundoff = 1e-12;
}  // namespace

TEST(ControllerModel, PerturbDescriptionScalesMassInertiaAndLengths) {
  const HandDescription d = loadUrdfFile(hand("barrett_bh8.urdf"));
  ModelMismatch mm;
  mm.mass_scale = 1.2;
  mm.link_mass_scale["f1_link3"] = 0.5;
  mm.length_scale = 1.1;
  const HandDescription p = perturbDescription(d, mm);
  for (size_t i = 0; i < d.links.size(); ++i) {
    const double f = d.links[i].name == "f1_link3" ? 0.6 : 1.2;
    EXPECT_NEAR(p.links[i].mass_kg, f * d.links[i].mass_kg, kRoundoff);
    EXPECT_NEAR(p.links[i].I_Com_L.getMoments()[1], f * d.links[i].I_Com_L.getMoments()[1], kRoundoff);
    EXPECT_EQ(p.links[i].p_LCom, d.links[i].p_LCom);
  }
  for (size_t j = 0; j < d.joints.size(); ++j)
    EXPECT_NEAR((p.joints[j].X_PJ.p() - 1.1 * d.joints[j].X_PJ.p()).norm(), 0.0, kRoundoff);
}

TEST(ControllerModel, BadMismatchIsNamed) {
  const HandDescription d = loadUrdfFile(hand("planar_finger.urdf"));
  ModelMismatch mm;
  mm.link_mass_scale["no_such_link"] = 2;
  try {
    perturbDescription(d, mm);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'no_such_link'"), std::string::npos) << e.what();
  }
  mm.link_mass_scale = {{"link1", -1.0}};
  try {
    perturbDescription(d, mm);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("link1"), std::string::npos) << e.what();
  }
  mm.link_mass_scale.clear();
  mm.length_scale = NAN;
  EXPECT_THROW(perturbDescription(d, mm), std::invalid_argument);
}

TEST(ControllerModel, ActuationMapIsTheCouplingMatrix) {
  HandModel plant(loadUrdfFile(hand("barrett_bh8.urdf")));
  ControllerModel cm(plant, ModelMismatch{});
  plant.finalize();
  cm.checkPlant();
  const SimTK::Matrix S = plant.couplingMatrix();
  const SimTK::Vector c = plant.couplingOffset();
  const ActuationMap& map = cm.actuation();
  ASSERT_EQ(map.na(), S.ncol());
  ASSERT_EQ(map.nu(), S.nrow());
  for (int u = 0; u < map.nu(); ++u) {
    EXPECT_EQ(map.offset_of_u[u], c[u]);
    for (int a = 0; a < map.na(); ++a) EXPECT_EQ(map.act_of_u[u] == a ? map.mult_of_u[u] : 0.0, S(u, a));
  }
  EXPECT_TRUE(cm.sharesPlant());
}

// With every mass and inertia × α, inverse dynamics scales by α exactly:
// τ̂ = α (M v + C + G).
TEST(ControllerModel, MassScaledCopyGivesScaledInverseDynamics) {
  HandModel plant(loadUrdfFile(hand("barrett_bh8.urdf")));
  const double alpha = 1.7;
  ModelMismatch mm;
  mm.mass_scale = alpha;
  ControllerModel exact(plant, ModelMismatch{}), heavy(plant, mm);
  plant.finalize();
  heavy.checkPlant();
  EXPECT_FALSE(heavy.sharesPlant());
  SimTK::State s = plant.makeState();
  SimTK::Vector qa(4), ua(4), v(4);
  for (int a = 0; a < 4; ++a) {
    qa[a] = 0.3 + 0.1 * a;
    ua[a] = -0.5 + 0.4 * a;
    v[a] = 2.0 - a;
  }
  setActuatedQ(plant, s, qa);
  setActuatedU(plant, s, ua);
  plant.system().realize(s, SimTK::Stage::Velocity);
  InverseDynamicsWorkspace w_exact(exact.dynamicsModel(), exact.actuation());
  InverseDynamicsWorkspace w_heavy(heavy.dynamicsModel(), heavy.actuation());
  SimTK::Vector tau(4), tau_heavy(4);
  SimTK::State exact_s = exact.makeState(), heavy_s = heavy.makeState();
  w_exact.computedTorque(exact.sync(s, exact_s), v, tau);
  w_heavy.computedTorque(heavy.sync(s, heavy_s), v, tau_heavy);
  const SimTK::State& hs = heavy.sync(s, heavy_s);
  for (int i = 0; i < s.getNQ(); ++i) {
    EXPECT_EQ(hs.getQ()[i], s.getQ()[i]);
    EXPECT_EQ(hs.getU()[i], s.getU()[i]);
  }
  for (int a = 0; a < 4; ++a) EXPECT_NEAR(tau_heavy[a], alpha * tau[a], kRoundoff * (1 + std::abs(tau[a])));
}
