// Rigid objects of simple shape that the hand can touch, and their
// signed distance / contact normal. Generalises the Barrett paper's fixed
// rectangular object at x = xe ([Barrett2013] eqs. 11-12).
//
// Object frame O: half-space: surface z_O = 0, material at z_O < 0, outward
// normal +z_O. Box: centred at O, axes along O. Sphere: centre O. Cylinder:
// axis z_O, centred at O. Convex mesh: the hull of a mesh file's vertices in
// the file's frame (scaled to m) = O (contact/convex_mesh.h); its centre of mass
// need not be at O. Union: one rigid body made of convex parts (box, sphere,
// cylinder, convex mesh), part P at X_OP in O, each part in its own frame P as
// above (a non-convex object, e.g. a phone handset: [GraspIt] §4.1). A fixed
// object sits at X_WO; a free one is a MobilizedBody::Free (body frame = O)
// starting at X_WO.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "contact/convex_mesh.h"

#include "model/hand_model.h"
#include "model/simbody.h"

namespace handsim {

enum class ObjectShape { HalfSpace, Box, Sphere, Cylinder, ConvexMesh, Union };

struct ObjectBound;  // contact/broad_phase.h

/// "halfspace" (alias "wall", "plane"), "box", "sphere", "cylinder", "mesh", "union" -> shape.
/// Throws std::invalid_argument naming the unknown shape and the accepted names.
ObjectShape objectShapeFromName(const std::string& name);
const char* objectShapeName(ObjectShape shape);

/// Contact material of an object (the hand side is rigid, as in the paper).
struct ContactMaterial {
  std::string name = "metal";
  double stiffness_N_per_m = 1e5;    ///< Ke (eq. 11)
  double damping_N_s_per_m = 0;      ///< Be (eq. 11)
  double mu_static = 0.2;            ///< Coulomb, static ([GraspIt] Table 1: metal-metal 0.2)
  double mu_dynamic = 0.2;           ///< Coulomb, sliding
};

/// One convex part of a Union object: its shape (Box, Sphere, Cylinder or
/// ConvexMesh), sizes as in ContactObjectSpec, and its pose X_OP in the object
/// frame O (the part's own frame P is the shape frame described above).
struct ContactObjectPart {
  ObjectShape shape = ObjectShape::Box;
  SimTK::Transform X_OP;                 ///< part frame P in the object frame O
  SimTK::Vec3 box_half_extents_m{0.01};  ///< box: half edge lengths along x_P, y_P, z_P
  double radius_m = 0.01;                ///< sphere, cylinder
  double cylinder_half_length_m = 0.01;  ///< cylinder: half length along z_P
  std::shared_ptr<const ConvexMesh> mesh;  ///< ConvexMesh: the hull in P
};

struct ContactObjectSpec {
  std::string name;
  ObjectShape shape = ObjectShape::HalfSpace;
  SimTK::Transform X_WO;                 ///< pose in World (initial pose if free)
  SimTK::Vec3 box_half_extents_m{0.01};  ///< box: half edge lengths along x_O, y_O, z_O
  double radius_m = 0.01;                ///< sphere, cylinder
  double cylinder_half_length_m = 0.01;  ///< cylinder: half length along z_O
  std::shared_ptr<const ConvexMesh> mesh;  ///< ConvexMesh: the hull in O (immutable, shared)
  std::vector<ContactObjectPart> parts;  ///< Union: its convex parts (>= 1); other shapes ignore it
  ContactMaterial material;
  bool free = false;                     ///< false: welded to Ground; true: MobilizedBody::Free
  double mass_kg = 0.1;                  ///< free objects: mass (uniform solid of the shape)
  /// Optional, immutable: objectBound(*this) (contact/broad_phase.h). With it surfaceQuery
  /// evaluates only the parts and facets that can be nearest, the same bits; it must be
  /// rebuilt if the shape is changed.
  std::shared_ptr<const ObjectBound> bound;
};

/// Volume of a part's solid (m³): 8 hx hy hz (box), 4/3 π R³ (sphere),
/// 2 π R² H (cylinder, H half length), the hull volume (ConvexMesh; 0 without
/// a mesh). Throws std::invalid_argument for another shape.
double partVolume(const ContactObjectPart& part);

/// Throws std::invalid_argument naming the object and the key on: empty name,
/// negative stiffness or damping, negative friction or mu_static < mu_dynamic,
/// non-positive sizes, a free half-space, non-positive mass of a free object,
/// a ConvexMesh without a mesh (null pointer or no planes); a Union without
/// parts, with a part that is a half-space or a union (no nested unions), or
/// with an invalid part (the message names "part K" and the key).
void validateObject(const ContactObjectSpec& spec);

/// Wall helper: a fixed half-space through point p_W with outward normal n_W
/// (the paper's wall at x = xe facing the finger: p_W = (xe,0,0), n_W = -x).
ContactObjectSpec makeWall(const std::string& name, const SimTK::Vec3& p_W,
                           const SimTK::UnitVec3& n_W, const ContactMaterial& material);

/// Signed distance of a point from the surface, and the outward normal, in O.
struct SurfaceQuery {
  double signed_distance_m = 0;  ///< > 0 outside, < 0 inside (penetration = -signed distance)
  SimTK::UnitVec3 n_O;           ///< outward surface normal at the nearest surface point, in O
};

/// Exact signed distance and outward normal for a point p_O (in O, m).
/// Inside a box the nearest face decides; on an axis/centre the normal
/// falls back to +z_O (sphere) or +x_O (cylinder side). Requires a valid spec.
/// ConvexMesh: s(p) = max_i (n_i·p − d_i) over the hull planes, n = n_i of the
/// maximising plane (meshPlaneDistance). Exact inside and in the face regions
/// outside; outside near an edge or vertex s is a lower bound of the Euclidean
/// distance, but its sign is exact (s > 0 iff outside). Contact onset roots
/// (s = 0) and the penetration depth −s (all the spring-damper law uses) are
/// therefore exact for penetrations shallower than the distance to the
/// nearest other face plane.
/// Union (CSG union of the parts): s(p) = min_K s_K(p_P) with p_P = X_PO p_O,
/// n = R_OP n_K of the minimising part K (first one on ties). Outside every
/// part s is the exact Euclidean distance wherever each part's own s is exact
/// (box, sphere, cylinder; a mesh part in its face regions). Inside, s is an
/// upper bound of the true signed distance: −s is the deepest single part's
/// penetration, and the true penetration of the union (distance to the union's
/// surface) is at least that; the two agree where the deepest part's nearest
/// face is on the union's surface (not buried in another part).
SurfaceQuery surfaceQuery(const ContactObjectSpec& spec, const SimTK::Vec3& p_O);

/// surfaceQuery evaluating every part and facet (what spec.bound accelerates).
SurfaceQuery surfaceQueryExhaustive(const ContactObjectSpec& spec, const SimTK::Vec3& p_O);

/// One union part's signed distance and normal in its own frame P (p_P = X_PO p_O): the
/// term s_K of the union's min. Throws std::invalid_argument for a part that is not a
/// convex solid.
SurfaceQuery partSurfaceQuery(const ContactObjectPart& part, const SimTK::Vec3& p_P);

/// Uniform-solid mass properties of a (free) object about its origin O (kg, m,
/// kg m²): centre of mass objectCenterOfMass(spec), inertia about O.
/// Union: part K gets m_K = m V_K / Σ V (partVolume; a volume shared by two
/// overlapping parts is counted in each, so the density is uniform only for
/// disjoint parts), its own uniform-solid mass properties moved from P to O
/// (MassProperties::calcTransformedMassProps, the parallel-axis theorem), then
/// m = Σ m_K, c = Σ m_K c_K / m, I_O = Σ I_K,O (all about the one point O).
/// Throws std::invalid_argument for a half-space.
SimTK::MassProperties objectMassProperties(const ContactObjectSpec& spec);

/// Centre of mass of the uniform solid in O (m): O itself for box, sphere and
/// cylinder, the hull centroid for a ConvexMesh, Σ V_K c_K / Σ V_K for a Union
/// (the combined centre of objectMassProperties). Throws for a half-space.
SimTK::Vec3 objectCenterOfMass(const ContactObjectSpec& spec);

/// Largest distance from the centre of mass to the surface (m), GraspIt!'s
/// torque scale ρ: |h| (box), R (sphere), √(R² + H²) (cylinder), the largest
/// centroid-to-vertex distance (ConvexMesh). Union: with g = the combined
/// centre of mass in each part's frame P, the largest over the parts of
/// max over the 8 corners |corner − g| (box), |g| + R (sphere),
/// √((ρ_g + R)² + (|z_g| + H)²) (cylinder: the farther rim circle, ρ_g the
/// distance of g from the axis), max over the hull vertices |v − g| (mesh).
/// Throws for a half-space.
double objectMaxRadius(const ContactObjectSpec& spec);

/// Where an object lives once added to a model.
struct PlacedObject {
  ContactObjectSpec spec;
  SimTK::MobilizedBodyIndex mobod;  ///< Ground for fixed objects
  SimTK::Transform X_BO;            ///< object frame in that body (X_WO if fixed, identity if free)
};

/// Validates spec and, for a free object, adds a MobilizedBody::Free with the
/// shape's mass properties to model.matter() (default pose X_WO). Call before
/// model.finalize(); throws std::invalid_argument if the model is finalized.
PlacedObject placeObject(HandModel& model, const ContactObjectSpec& spec);

/// Pose of the object frame in World; state realized to Position.
SimTK::Transform objectPoseInWorld(const HandModel& model, const SimTK::State& state,
                                   const PlacedObject& object);

}  // namespace handsim
