// Contact forces between points/spheres on the hand and rigid objects, as a
// Simbody Force::Custom. Each configured contact point (a station
// p_L on a link, optionally a sphere of radius r around it) is tested against
// each object; in contact the normal law (contact/spring_damper.h) and
// regularised friction give F on the hand at the contact point, entering the
// dynamics as a body force, i.e. τ = -Jᵀ Fe ([Barrett2013] eq. 13, Fe = force on
// the object). A free object receives -F at the same World point (third law).
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "contact/contact_object.h"
#include "contact/hand_hand_contact.h"
#include "contact/spring_damper.h"
#include "model/hand_model.h"
#include "model/simbody.h"
#include "sim/events.h"

namespace handsim {

/// A contact point on the hand: station p_L in link frame L, sphere radius r (0 = point).
struct ContactPointSpec {
  std::string name;
  std::string link;
  SimTK::Vec3 p_L{0};
  double radius_m = 0;
  /// Outward unit normal, in L, of the box face or mesh facet the point was sampled
  /// on (contact/link_contact_points.h: the face point is p_L + radius_m n_L); 0 for
  /// spheres, cylinders and points given by hand.
  SimTK::Vec3 n_L{0};
  /// Coulomb coefficients of this point's pairs (e.g. from the material
  /// friction table for the link's and the object's materials); < 0: the
  /// object's material mu_static / mu_dynamic.
  double mu_static = -1;
  double mu_dynamic = -1;
};

struct ContactOptions {
  NormalForceLaw law;
  bool friction = true;
  double friction_transition_velocity_m_per_s = 1e-3;  ///< v_tr of regularizedCoulombFriction
  /// checkInitialState(): a point penetrating deeper than this at t0 is an error (m).
  double initial_penetration_tolerance_m = 0;
  /// Integrate the dissipated contact energy as a Simbody z variable (J).
  bool track_dissipated_energy = true;
  /// Skip the pairs whose bound proves them apart and evaluate only a union's parts that
  /// can be nearest (contact/broad_phase.h): the same forces; false is the brute force.
  bool broad_phase = true;
  /// Contact between the hand's own links (contact/hand_hand_contact.h); off by default.
  /// Its pairs are not switching functions: λ follows the sign of δ (Auto mode).
  HandHandOptions hand_hand;
};

/// One point-object pair at one instant.
struct ContactReport {
  std::string point, object;
  bool active = false;                  ///< penetration > 0
  double penetration_m = 0;             ///< δ = -(signed distance); < 0 when apart
  double penetration_rate_m_per_s = 0;  ///< δ̇ = -n_W · v_rel (v of hand point relative to object)
  double normal_force_N = 0;            ///< Fe >= 0 pushes the hand out (eq. 11)
  SimTK::Vec3 tangential_force_W{0};    ///< friction on the hand, World (N)
  SimTK::Vec3 F_Hand_W{0};              ///< total contact force on the hand, World (N)
  SimTK::Vec3 p_WContact{0};            ///< deepest point of the hand sphere (station if r = 0), World (m)
  SimTK::Vec3 n_W{0};                   ///< outward object normal, World
};

class ContactModel {
 public:
  /// Places the objects (free ones become MobilizedBody::Free), resolves the
  /// points and adds the contact Force::Custom to model. Call before
  /// model.finalize(). Throws std::invalid_argument (bad object, law, point
  /// radius, duplicate names, finalized model) or ModelError (unknown link).
  ContactModel(HandModel& model, const std::vector<ContactObjectSpec>& objects,
               const std::vector<ContactPointSpec>& points, const ContactOptions& options = {});

  /// Pairs are indexed p * numObjects() + o.
  int numPairs() const;
  int numObjects() const;
  int numPoints() const;
  const std::vector<PlacedObject>& objects() const;
  const std::vector<ContactPointSpec>& points() const;

  /// Signed distance (m, > 0 apart) of every pair; state realized to Position.
  std::vector<double> signedDistances(const SimTK::State& state) const;

  /// Per-pair report; state realized to Velocity.
  std::vector<ContactReport> report(const SimTK::State& state) const;

  /// Before a run: throws std::invalid_argument naming the point and the
  /// object if any point penetrates deeper than initial_penetration_tolerance_m,
  /// and the two links if a hand-hand pair does.
  void checkInitialState(const SimTK::State& state) const;

  /// ∫ Σ [(Fn - F_el) δ̇ - F_t · v_t] dt (J): energy removed by contact damping,
  /// clamping and friction since t0 (the z variable). 0 if not tracked.
  double dissipatedEnergy(const SimTK::State& state) const;

  /// f = Jᵀ F_hand (nu entries, N·m or N per mobility): the generalized
  /// forces of the contact forces on the hand alone (the objects' reactions
  /// left out; both sides of a hand-hand contact kept), i.e. the joint torques a
  /// contact produces; 0 in free motion.
  /// State realized to Velocity.
  SimTK::Vector handGeneralizedForces(const SimTK::State& state) const;

  /// ∫ Σ min(Fn, 0) dt (N·s, <= 0) since t0: the impulse by which the
  /// unclamped law (clamp_nonnegative = false, the Barrett paper's eq. 11)
  /// pulled the hand toward the objects, e.g. while a damped contact
  /// separates. A Simbody z variable, so every integrator resolves it on its
  /// continuous solution, not on the samples. 0 for a clamped law.
  double pullingImpulse(const SimTK::State& state) const;

  /// Σ elastic contact energy (J), also reported as potential energy to Simbody.
  double elasticEnergy(const SimTK::State& state) const;

  /// The pairs' signed distances as switching functions (CVODE root finding).
  /// Each pair has a contact mode in the State (a discrete variable): Auto
  /// (λ = 1 iff δ > 0, eq. 12; the default, used by the Simbody integrators)
  /// or latched On/Off. The hooks latch On at onset (g falls through 0) and
  /// Off at release; a latched-On pair keeps the law's extension Ke δ + Be δ̇
  /// beyond δ = 0 until CVODE locates the crossing, so no step straddles the
  /// jump of the paper's law (Be δ̇ at δ = 0).
  EventFunctions eventFunctions() const;

  /// eventFunctions() with every pair's normal force monitored: `on_force(t_s,
  /// pair, Fn_N)` receives each new running maximum the integrator locates and
  /// the forces at every onset/release (before the switch: e.g. the pull of the
  /// paper's unclamped law just before release). CVODE only; the Simbody
  /// integrators see the samples alone.
  EventFunctions eventFunctionsWithForceMonitor(std::function<void(double t_s, int pair, double fn_N)> on_force) const;

  /// The hand-hand pairs in contact (δ > 0), object "link:<link>": the link whose solid
  /// the point penetrates; F_Hand_W acts on the point's link, −F_Hand_W on that one. Empty
  /// unless options.hand_hand.enabled. State realized to Velocity.
  std::vector<ContactReport> handHandReport(const SimTK::State& state) const;

  /// The number of (point, link solid) pairs hand-hand contact tests (0 when off).
  int numHandHandPairs() const;

  /// Normal force Fn of every pair (N, the law's value in the pair's current
  /// mode: may be < 0 for the paper's unclamped law); state realized to Velocity.
  std::vector<double> normalForces(const SimTK::State& state) const;

  struct Data;

 private:
  std::shared_ptr<Data> data_;
};

/// Sphere-tipped station helper for the fingertip link ("tip", "f1_tip", ...).
ContactPointSpec fingertipPoint(const std::string& link, double radius_m = 0);

}  // namespace handsim
