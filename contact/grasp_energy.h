// Grasp-planning energies of a hand posture near an object: the contact
// energy and the potential-quality energy of the eigengrasp planner
// ([EigenGrasp2009]), evaluated on preset virtual contacts of the hand's links.
//
// Frames and sign convention: everything is in the object frame O (the
// caller maps the links' virtual contacts through the hand pose). A virtual
// contact's normal n_link points out of the link, toward where the object
// should be (the direction the link would push). The object's normal n_O from
// surfaceQuery (contact/contact_object.h) points out of the object. The pair
// is perfectly aligned when n_link = −n_O, so the alignment used here is
// cos θ = n_link · (−n_O) (1 aligned, −1 opposite).
//
// Units: SI in and out, except where the planner's formulas are in mm (the
// distance and the 50 mm constants): those names end in _mm.
#pragma once
#include <cmath>
#include <vector>

#include "contact/contact_object.h"
#include "contact/friction_cone.h"
#include "contact/grasp_wrench_space.h"

#include "model/simbody.h"

namespace handsim {

/// A preset contact point on a hand link, already in the object frame O.
struct VirtualContact {
  SimTK::Vec3 p_O{0};             ///< m, frame O
  SimTK::UnitVec3 n_link_O{0, 0, 1};  ///< unit, out of the link toward the object, frame O
};

/// Weight of the normal-alignment term (mm of distance per unit of 1 − cos θ).
constexpr double kContactEnergyNormalWeight_mm = 50.0;
/// Distance at which a contact's potential-quality scale reaches 0.
constexpr double kPotentialQualityRange_mm = 50.0;
/// Largest angle between n_link and −n_O for a non-zero scale (about 45°).
constexpr double kPotentialQualityMaxAngle_rad = M_PI / 4.0;
/// A contact counts as valid for the potential quality when its scale exceeds this.
constexpr double kPotentialQualityValidScale = 0.25;
/// Fewest valid contacts for which the potential quality is −ε (else +1).
constexpr int kPotentialQualityMinContacts = 3;

/// One virtual contact against the object: d = signed distance of p_O from the
/// surface (mm, < 0 inside), n_O the outward surface normal at the nearest
/// surface point, cos θ = n_link · (−n_O).
struct VirtualContactMeasure {
  double signed_distance_mm = 0;
  SimTK::UnitVec3 n_O;
  double cos_angle = 0;
};

/// surfaceQuery(object, p_O) with the distance in mm and the alignment above.
VirtualContactMeasure measureVirtualContact(const ContactObjectSpec& object,
                                            const VirtualContact& contact);
/// The same measure from a query already made: q = surfaceQuery(object, contact.p_O).
VirtualContactMeasure measureVirtualContact(const SurfaceQuery& q, const VirtualContact& contact);

/// Contact energy ([EigenGrasp2009]), mm:
///   E_c = (1/n) Σ_i [ |d_i| + 50 (1 − n_link,i · (−n_O,i)) ],
/// d_i in mm, the alignment term in [0, 100] mm (0 when aligned).
/// Throws std::invalid_argument if contacts is empty.
double contactEnergy_mm(const ContactObjectSpec& object, const std::vector<VirtualContact>& contacts);

/// Potential-quality scale of one contact's friction cone ([EigenGrasp2009]):
///   f = cos(π |d| / 50 mm) + 1 for |d| <= 50 mm and θ <= 45°, else 0;
/// f = 2 on the surface, 1 at 25 mm, 0 at 50 mm. |d|: a penetration counts
/// as its depth. cos_angle = n_link · (−n_O).
double potentialQualityScale(double distance_mm, double cos_angle);

struct PotentialQualityOptions {
  double mu = 0.5;                  ///< friction coefficient of every virtual contact, >= 0
  int num_edges = kDefaultConeEdges;  ///< friction-pyramid sides
  /// Only the energy is needed: when every scaled wrench lies in a closed half-space
  /// through the origin along one of a few trial normals (±each wrench axis, the mean
  /// wrench), or provesNotForceClosure (contact/grasp_wrench_space.h) finds a direction c
  /// with max_i c·w_i <= 1e-10, the grasp is not force closure (ε = 0, energy −0, the
  /// value the hull gives with its 1e-9 force-closure margin) and no hull is built;
  /// `quality` then holds only force_closure = false, epsilon = 0 and num_wrenches.
  bool energy_only = false;
};

struct PotentialQualityResult {
  double energy = 1.0;      ///< −ε of the scaled grasp, or +1 with too few valid contacts
  int valid_contacts = 0;   ///< contacts with f > kPotentialQualityValidScale
  int used_contacts = 0;    ///< contacts with f > 0 (their scaled cones form the grasp)
  GwsResult quality;        ///< of the scaled grasp (default when energy = +1)
  std::vector<double> scales;  ///< f per contact, in order
};

/// Potential-quality energy ([EigenGrasp2009]): each contact i gets a friction
/// cone at p_O,i along its own normal n_link,i (GraspContact n_O: pushes into
/// the object), mu from options, scaled by f_i = potentialQualityScale(...):
/// its edge wrenches (about the object's centre of mass, torques / the
/// object's max radius ρ, contact/friction_cone.h) are multiplied by f_i, and
/// contacts with f_i = 0 are left out. Then
///   E_q = −ε(∪_i f_i W_i)   if #{i : f_i > 0.25} >= 3,   else E_q = +1,
/// ε from computeGwsQuality (contact/grasp_wrench_space.h; 0 when not force
/// closure). ε is the distance from the origin to the hull's nearest facet, so
/// scaling every wrench by s scales ε by s: f = 2 on every contact gives
/// E_q = −2 ε of the unit-scale grasp. Needs an object with a centre of mass
/// and a max radius (not a half-space: std::invalid_argument, as for bad
/// options or contacts).
PotentialQualityResult potentialQualityEnergy(const ContactObjectSpec& object,
                                              const std::vector<VirtualContact>& contacts,
                                              const PotentialQualityOptions& options = {});

/// The same energy from measures already taken: measures[i] is
/// measureVirtualContact(object, contacts[i]) (e.g. by a pruned query, the same
/// bits), p_OCog = objectCenterOfMass(object), max_radius_m = objectMaxRadius(object).
/// A contact known to be farther than kPotentialQualityRange_mm (scale 0) may be
/// left out of both lists: it adds nothing but a 0 to `scales`, so the energy,
/// valid_contacts, used_contacts and quality are the same bits. Throws
/// std::invalid_argument on bad options or lists of different lengths.
PotentialQualityResult potentialQualityEnergy(const std::vector<VirtualContact>& contacts,
                                              const std::vector<VirtualContactMeasure>& measures,
                                              const SimTK::Vec3& p_OCog, double max_radius_m,
                                              const PotentialQualityOptions& options = {});

}  // namespace handsim
