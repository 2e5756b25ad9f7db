#include "contact/contact_object.h"

#include "contact/broad_phase.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace handsim {

namespace {

std::string objectLabel(const ContactObjectSpec& spec) {
  return "contact object '" + spec.name + "'";
}

void requirePositive(const std::string& label, const char* key, double value) {
  if (!(value > 0))
    throw std::invalid_argument(label + ": " + key + " must be > 0, got " + std::to_string(value));
}

void requirePositive(const ContactObjectSpec& spec, const char* key, double value) {
  requirePositive(objectLabel(spec), key, value);
}

void requireNonNegative(const ContactObjectSpec& spec, const char* key, double value) {
  if (!(value >= 0))
    throw std::invalid_argument(objectLabel(spec) + ": " + key + " must be >= 0, got " +
                                std::to_string(value));
}

// The size checks of one convex solid G (a ContactObjectSpec or a ContactObjectPart).
template <class G>
void validateSolid(const std::string& label, const G& g) {
  switch (g.shape) {
    case ObjectShape::Box:
      for (int i = 0; i < 3; ++i) requirePositive(label, "box_half_extents_m", g.box_half_extents_m[i]);
      return;
    case ObjectShape::Sphere:
      requirePositive(label, "radius_m", g.radius_m);
      return;
    case ObjectShape::Cylinder:
      requirePositive(label, "radius_m", g.radius_m);
      requirePositive(label, "cylinder_half_length_m", g.cylinder_half_length_m);
      return;
    case ObjectShape::ConvexMesh:
      if (!g.mesh) throw std::invalid_argument(label + ": mesh: shape 'mesh' needs a convex mesh (null pointer)");
      if (g.mesh->normals_O.empty() || g.mesh->normals_O.size() != g.mesh->offsets_m.size() || !(g.mesh->volume_m3 > 0))
        throw std::invalid_argument(label + ": mesh: the convex mesh from '" + g.mesh->source +
                                    "' has no hull planes or no volume");
      return;
    default:
      throw std::invalid_argument(label + ": not a convex solid (shape " + objectShapeName(g.shape) + ")");
  }
}

// Nearest-feature signed distance from per-axis gaps g_i = |p_i| - h_i and
// the outward direction of each axis (box: 3 axes; cylinder: radial + axial).
template <int N>
SurfaceQuery gapsToQuery(const double (&gap)[N], const SimTK::Vec3 (&dir)[N]) {
  SurfaceQuery out;
  double outside_sq = 0;
  SimTK::Vec3 outside_dir(0);
  int nearest = 0;
  for (int i = 0; i < N; ++i) {
    if (gap[i] > 0) {
      outside_sq += gap[i] * gap[i];
      outside_dir += gap[i] * dir[i];
    }
    if (gap[i] > gap[nearest]) nearest = i;
  }
  if (outside_sq > 0) {
    // outside: distance to the nearest face, edge or corner
    out.signed_distance_m = std::sqrt(outside_sq);
    out.n_O = SimTK::UnitVec3(outside_dir);
  } else {
    // inside (or on the surface): the nearest face
    out.signed_distance_m = gap[nearest];
    out.n_O = SimTK::UnitVec3(dir[nearest]);
  }
  return out;
}

}  // namespace

ObjectShape objectShapeFromName(const std::string& name) {
  if (name == "halfspace" || name == "wall" || name == "plane") return ObjectShape::HalfSpace;
  if (name == "box") return ObjectShape::Box;
  if (name == "sphere") return ObjectShape::Sphere;
  if (name == "cylinder") return ObjectShape::Cylinder;
  if (name == "mesh") return ObjectShape::ConvexMesh;
  if (name == "union") return ObjectShape::Union;
  throw std::invalid_argument("unknown contact object shape '" + name +
                              "' (expected halfspace|wall|plane|box|sphere|cylinder|mesh|union)");
}

const char* objectShapeName(ObjectShape shape) {
  switch (shape) {
    case ObjectShape::HalfSpace: return "halfspace";
    case ObjectShape::Box: return "box";
    case ObjectShape::Sphere: return "sphere";
    case ObjectShape::Cylinder: return "cylinder";
    case ObjectShape::ConvexMesh: return "mesh";
    case ObjectShape::Union: return "union";
  }
  return "?";
}

void validateObject(const ContactObjectSpec& spec) {
  if (spec.name.empty()) throw std::invalid_argument("contact object: name must not be empty");
  const ContactMaterial& m = spec.material;
  requireNonNegative(spec, "stiffness_N_per_m", m.stiffness_N_per_m);
  requireNonNegative(spec, "damping_N_s_per_m", m.damping_N_s_per_m);
  requireNonNegative(spec, "mu_static", m.mu_static);
  requireNonNegative(spec, "mu_dynamic", m.mu_dynamic);
  if (m.mu_static < m.mu_dynamic)
    throw std::invalid_argument(objectLabel(spec) + ": mu_static (" + std::to_string(m.mu_static) +
                                ") must be >= mu_dynamic (" + std::to_string(m.mu_dynamic) + ")");
  switch (spec.shape) {
    case ObjectShape::HalfSpace:
      if (spec.free)
        throw std::invalid_argument(objectLabel(spec) + ": a halfspace cannot be free (infinite mass)");
      break;
    case ObjectShape::Box:
    case ObjectShape::Sphere:
    case ObjectShape::Cylinder:
    case ObjectShape::ConvexMesh:
      validateSolid(objectLabel(spec), spec);
      break;
    case ObjectShape::Union:
      if (spec.parts.empty())
        throw std::invalid_argument(objectLabel(spec) + ": parts: shape 'union' needs at least one part");
      for (size_t k = 0; k < spec.parts.size(); ++k) {
        const ContactObjectPart& part = spec.parts[k];
        const std::string label = objectLabel(spec) + " part " + std::to_string(k);
        if (part.shape == ObjectShape::Union)
          throw std::invalid_argument(label + ": shape: a part cannot be a union (no nested unions)");
        if (part.shape == ObjectShape::HalfSpace)
          throw std::invalid_argument(label + ": shape: a part must be a solid (box, sphere, cylinder, mesh), not a halfspace");
        validateSolid(label, part);
      }
      break;
    default:
      throw std::invalid_argument(objectLabel(spec) + ": unknown shape value " +
                                  std::to_string(static_cast<int>(spec.shape)));
  }
  if (spec.free) requirePositive(spec, "mass_kg", spec.mass_kg);
}

ContactObjectSpec makeWall(const std::string& name, const SimTK::Vec3& p_W,
                           const SimTK::UnitVec3& n_W, const ContactMaterial& material) {
  ContactObjectSpec spec;
  spec.name = name;
  spec.shape = ObjectShape::HalfSpace;
  // z_O = outward normal, origin on the surface
  spec.X_WO = SimTK::Transform(SimTK::Rotation(n_W, SimTK::ZAxis), p_W);
  spec.material = material;
  return spec;
}

namespace {

// Signed distance and outward normal of one convex solid G in its own frame
// (a ContactObjectSpec or a ContactObjectPart; shape Box, Sphere, Cylinder or ConvexMesh).
template <class G>
SurfaceQuery solidQuery(const G& g, const SimTK::Vec3& p) {
  SurfaceQuery out;
  switch (g.shape) {
    case ObjectShape::Sphere: {
      // d = |p| - R, n = p/|p|
      const double r = p.norm();
      out.signed_distance_m = r - g.radius_m;
      out.n_O = r > 0 ? SimTK::UnitVec3(p / r, true) : SimTK::UnitVec3(SimTK::ZAxis);
      return out;
    }
    case ObjectShape::Box: {
      // gaps g_i = |p_i| - h_i along ±x, ±y, ±z
      const SimTK::Vec3& h = g.box_half_extents_m;
      double gap[3];
      SimTK::Vec3 dir[3];
      for (int i = 0; i < 3; ++i) {
        gap[i] = std::abs(p[i]) - h[i];
        dir[i] = SimTK::Vec3(0);
        dir[i][i] = p[i] >= 0 ? 1 : -1;
      }
      return gapsToQuery(gap, dir);
    }
    case ObjectShape::Cylinder: {
      // gaps: radial rho - R, axial |z| - H
      const double rho = std::sqrt(p[0] * p[0] + p[1] * p[1]);
      const double gap[2] = {rho - g.radius_m, std::abs(p[2]) - g.cylinder_half_length_m};
      const SimTK::Vec3 dir[2] = {rho > 0 ? SimTK::Vec3(p[0] / rho, p[1] / rho, 0) : SimTK::Vec3(1, 0, 0),
                                  SimTK::Vec3(0, 0, p[2] >= 0 ? 1 : -1)};
      return gapsToQuery(gap, dir);
    }
    case ObjectShape::ConvexMesh: {
      // s = max_i (n_i·p − d_i), n = n_i of the maximising plane
      int plane = 0;
      out.signed_distance_m = meshPlaneDistance(*g.mesh, p, &plane);
      out.n_O = g.mesh->normals_O[static_cast<size_t>(plane)];
      return out;
    }
    default: break;
  }
  throw std::invalid_argument(std::string("surfaceQuery: not a convex solid (shape ") + objectShapeName(g.shape) + ")");
}

// Uniform-solid mass properties of one convex solid about its own frame's origin.
template <class G>
SimTK::MassProperties solidMassProperties(const G& g, double m) {
  SimTK::Inertia I;
  switch (g.shape) {
    case ObjectShape::Box: {
      // I_xx = m (hy² + hz²) / 3 (half extents)
      const SimTK::Vec3& h = g.box_half_extents_m;
      I = SimTK::Inertia(m * (h[1] * h[1] + h[2] * h[2]) / 3, m * (h[0] * h[0] + h[2] * h[2]) / 3,
                         m * (h[0] * h[0] + h[1] * h[1]) / 3);
      break;
    }
    case ObjectShape::Sphere:
      // I = 2/5 m R²
      I = SimTK::Inertia(0.4 * m * g.radius_m * g.radius_m);
      break;
    case ObjectShape::Cylinder: {
      // I_zz = m R²/2, I_xx = m (R²/4 + H²/3) (H half length)
      const double R2 = g.radius_m * g.radius_m, H2 = g.cylinder_half_length_m * g.cylinder_half_length_m;
      I = SimTK::Inertia(m * (R2 / 4 + H2 / 3), m * (R2 / 4 + H2 / 3), m * R2 / 2);
      break;
    }
    case ObjectShape::ConvexMesh:
      // signed-volume tetrahedra of the hull (contact/convex_mesh.h), centre of mass off the origin
      return convexMeshMassProperties(*g.mesh, m);
    default:
      throw std::invalid_argument(std::string("mass properties: not a convex solid (shape ") + objectShapeName(g.shape) + ")");
  }
  return SimTK::MassProperties(m, SimTK::Vec3(0), I);
}

// Largest distance from point g_P (in the part's frame) to the part's surface (closed forms).
double farthestSurfaceDistance(const ContactObjectPart& part, const SimTK::Vec3& g_P) {
  switch (part.shape) {
    case ObjectShape::Box: {
      // the farthest point of a box is a corner: per axis the corner on the far side, |g_i| + h_i
      const SimTK::Vec3& h = part.box_half_extents_m;
      return SimTK::Vec3(std::abs(g_P[0]) + h[0], std::abs(g_P[1]) + h[1], std::abs(g_P[2]) + h[2]).norm();
    }
    case ObjectShape::Sphere:
      // |g - c| + R
      return g_P.norm() + part.radius_m;
    case ObjectShape::Cylinder: {
      // the farther rim circle: sqrt((rho_g + R)² + (|z_g| + H)²)
      const double rho = std::hypot(g_P[0], g_P[1]);
      return std::hypot(rho + part.radius_m, std::abs(g_P[2]) + part.cylinder_half_length_m);
    }
    case ObjectShape::ConvexMesh: {
      // max over the hull vertices |v - g|
      double r = 0;
      for (const SimTK::Vec3& v : part.mesh->vertices_O) r = std::max(r, (v - g_P).norm());
      return r;
    }
    default: break;
  }
  throw std::invalid_argument(std::string("max radius: not a convex solid (shape ") + objectShapeName(part.shape) + ")");
}

// Union: Σ V_K c_K / Σ V_K in O (the mass-weighted centre with m_K ∝ V_K).
SimTK::Vec3 unionCenterOfMass(const ContactObjectSpec& spec) {
  double volume = 0;
  SimTK::Vec3 moment(0);
  for (const ContactObjectPart& part : spec.parts) {
    const double v = partVolume(part);
    volume += v;
    moment += v * (part.X_OP * solidMassProperties(part, 1.0).getMassCenter());
  }
  return moment / volume;
}

}  // namespace

double partVolume(const ContactObjectPart& part) {
  switch (part.shape) {
    case ObjectShape::Box: {
      // 8 hx hy hz
      const SimTK::Vec3& h = part.box_half_extents_m;
      return 8 * h[0] * h[1] * h[2];
    }
    case ObjectShape::Sphere:
      // 4/3 π R³
      return 4.0 / 3.0 * M_PI * part.radius_m * part.radius_m * part.radius_m;
    case ObjectShape::Cylinder:
      // π R² (2H)
      return 2 * M_PI * part.radius_m * part.radius_m * part.cylinder_half_length_m;
    case ObjectShape::ConvexMesh:
      return part.mesh ? part.mesh->volume_m3 : 0.0;
    default: break;
  }
  throw std::invalid_argument(std::string("partVolume: not a convex solid (shape ") + objectShapeName(part.shape) + ")");
}

SurfaceQuery partSurfaceQuery(const ContactObjectPart& part, const SimTK::Vec3& p_P) { return solidQuery(part, p_P); }

SurfaceQuery surfaceQuery(const ContactObjectSpec& spec, const SimTK::Vec3& p_O) {
  return spec.bound ? surfaceQueryPruned(spec, *spec.bound, p_O) : surfaceQueryExhaustive(spec, p_O);
}

SurfaceQuery surfaceQueryExhaustive(const ContactObjectSpec& spec, const SimTK::Vec3& p_O) {
  switch (spec.shape) {
    case ObjectShape::HalfSpace: {
      // d = z_O, n = +z_O
      SurfaceQuery out;
      out.signed_distance_m = p_O[2];
      out.n_O = SimTK::UnitVec3(SimTK::ZAxis);
      return out;
    }
    case ObjectShape::Union: {
      // CSG union: s = min_K s_K(X_PO p), n = R_OP n_K of the minimising part
      SurfaceQuery best;
      best.signed_distance_m = INFINITY;
      for (const ContactObjectPart& part : spec.parts) {
        const SurfaceQuery q = solidQuery(part, ~part.X_OP * p_O);
        if (q.signed_distance_m < best.signed_distance_m) {
          best.signed_distance_m = q.signed_distance_m;
          best.n_O = part.X_OP.R() * q.n_O;
        }
      }
      if (spec.parts.empty()) throw std::invalid_argument(objectLabel(spec) + ": a union without parts");
      return best;
    }
    default: return solidQuery(spec, p_O);
  }
}

SimTK::MassProperties objectMassProperties(const ContactObjectSpec& spec) {
  switch (spec.shape) {
    case ObjectShape::HalfSpace:
      throw std::invalid_argument(objectLabel(spec) + ": a halfspace has no finite mass properties");
    case ObjectShape::Union: {
      // m_K = m V_K / Σ V; each part's props moved to O (parallel axes), then summed about O
      double volume = 0;
      for (const ContactObjectPart& part : spec.parts) volume += partVolume(part);
      if (!(volume > 0)) throw std::invalid_argument(objectLabel(spec) + ": parts: a union needs parts with volume > 0");
      double mass = 0;
      SimTK::Vec3 moment(0);
      SimTK::Inertia I_O(0);
      for (const ContactObjectPart& part : spec.parts) {
        const double m_K = spec.mass_kg * partVolume(part) / volume;
        const SimTK::MassProperties mp_O = solidMassProperties(part, m_K).calcTransformedMassProps(~part.X_OP);
        mass += m_K;
        moment += m_K * mp_O.getMassCenter();
        I_O += mp_O.calcInertia();
      }
      return SimTK::MassProperties(mass, moment / mass, I_O);
    }
    default: return solidMassProperties(spec, spec.mass_kg);
  }
}

SimTK::Vec3 objectCenterOfMass(const ContactObjectSpec& spec) {
  switch (spec.shape) {
    case ObjectShape::Box:
    case ObjectShape::Sphere:
    case ObjectShape::Cylinder: return SimTK::Vec3(0);
    case ObjectShape::ConvexMesh: return spec.mesh->centroid_O;
    case ObjectShape::Union: return unionCenterOfMass(spec);
    case ObjectShape::HalfSpace: break;
  }
  throw std::invalid_argument(objectLabel(spec) + ": a halfspace has no centre of mass");
}

double objectMaxRadius(const ContactObjectSpec& spec) {
  switch (spec.shape) {
    case ObjectShape::Box: return spec.box_half_extents_m.norm();
    case ObjectShape::Sphere: return spec.radius_m;
    case ObjectShape::Cylinder: return std::hypot(spec.radius_m, spec.cylinder_half_length_m);
    case ObjectShape::ConvexMesh: return spec.mesh->max_radius_m;
    case ObjectShape::Union: {
      // max over the parts of the farthest surface point from the combined COG g (in each part's frame)
      const SimTK::Vec3 g_O = unionCenterOfMass(spec);
      double r = 0;
      for (const ContactObjectPart& part : spec.parts) r = std::max(r, farthestSurfaceDistance(part, ~part.X_OP * g_O));
      return r;
    }
    case ObjectShape::HalfSpace: break;
  }
  throw std::invalid_argument(objectLabel(spec) + ": a halfspace has no finite radius");
}

PlacedObject placeObject(HandModel& model, const ContactObjectSpec& spec) {
  validateObject(spec);
  if (model.finalized())
    throw std::invalid_argument(objectLabel(spec) + ": placeObject() after HandModel::finalize()");
  PlacedObject placed;
  placed.spec = spec;
  if (!spec.free) {
    placed.mobod = SimTK::GroundIndex;
    placed.X_BO = spec.X_WO;
    return placed;
  }
  SimTK::Body::Rigid body(objectMassProperties(spec));
  SimTK::MobilizedBody::Free mobod(model.matter().updGround(), SimTK::Transform(), body, SimTK::Transform());
  mobod.setDefaultTransform(spec.X_WO);
  placed.mobod = mobod.getMobilizedBodyIndex();
  placed.X_BO = SimTK::Transform();
  return placed;
}

SimTK::Transform objectPoseInWorld(const HandModel& model, const SimTK::State& state,
                                   const PlacedObject& object) {
  const SimTK::MobilizedBody& mb = model.matter().getMobilizedBody(object.mobod);
  return mb.getBodyTransform(state) * object.X_BO;
}

}  // namespace handsim
