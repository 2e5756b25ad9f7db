#include "contact/contact_object.h"

#include <cmath>
#include <stdexcept>

namespace handsim {

namespace {

std::string objectLabel(const ContactObjectSpec& spec) {
  return "contact object '" + spec.name + "'";
}

void requirePositive(const ContactObjectSpec& spec, const char* key, double value) {
  if (!(value > 0))
    throw std::invalid_argument(objectLabel(spec) + ": " + key + " must be > 0, got " +
                                std::to_string(value));
}

void requireNonNegative(const ContactObjectSpec& spec, const char* key, double value) {
  if (!(value >= 0))
    throw std::invalid_argument(objectLabel(spec) + ": " + key + " must be >= 0, got " +
                                std::to_string(value));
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
  throw std::invalid_argument("unknown contact object shape '" + name +
                              "' (expected halfspace|wall|plane|box|sphere|cylinder|mesh)");
}

const char* objectShapeName(ObjectShape shape) {
  switch (shape) {
    case ObjectShape::HalfSpace: return "halfspace";
    case ObjectShape::Box: return "box";
    case ObjectShape::Sphere: return "sphere";
    case ObjectShape::Cylinder: return "cylinder";
    case ObjectShape::ConvexMesh: return "mesh";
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
      for (int i = 0; i < 3; ++i) requirePositive(spec, "box_half_extents_m", spec.box_half_extents_m[i]);
      break;
    case ObjectShape::Sphere:
      requirePositive(spec, "radius_m", spec.radius_m);
      break;
    case ObjectShape::Cylinder:
      requirePositive(spec, "radius_m", spec.radius_m);
      requirePositive(spec, "cylinder_half_length_m", spec.cylinder_half_length_m);
      break;
    case ObjectShape::ConvexMesh:
      if (!spec.mesh) throw std::invalid_argument(objectLabel(spec) + ": mesh: shape 'mesh' needs a convex mesh (null pointer)");
      if (spec.mesh->normals_O.empty() || spec.mesh->normals_O.size() != spec.mesh->offsets_m.size() ||
          !(spec.mesh->volume_m3 > 0))
        throw std::invalid_argument(objectLabel(spec) + ": mesh: the convex mesh from '" + spec.mesh->source +
                                    "' has no hull planes or no volume");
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

SurfaceQuery surfaceQuery(const ContactObjectSpec& spec, const SimTK::Vec3& p_O) {
  SurfaceQuery out;
  switch (spec.shape) {
    case ObjectShape::HalfSpace:
      // d = z_O, n = +z_O
      out.signed_distance_m = p_O[2];
      out.n_O = SimTK::UnitVec3(SimTK::ZAxis);
      return out;
    case ObjectShape::Sphere: {
      // d = |p| - R, n = p/|p|
      const double r = p_O.norm();
      out.signed_distance_m = r - spec.radius_m;
      out.n_O = r > 0 ? SimTK::UnitVec3(p_O / r, true) : SimTK::UnitVec3(SimTK::ZAxis);
      return out;
    }
    case ObjectShape::Box: {
      // gaps g_i = |p_i| - h_i along ±x_O, ±y_O, ±z_O
      const SimTK::Vec3& h = spec.box_half_extents_m;
      double gap[3];
      SimTK::Vec3 dir[3];
      for (int i = 0; i < 3; ++i) {
        gap[i] = std::abs(p_O[i]) - h[i];
        dir[i] = SimTK::Vec3(0);
        dir[i][i] = p_O[i] >= 0 ? 1 : -1;
      }
      return gapsToQuery(gap, dir);
    }
    case ObjectShape::Cylinder: {
      // gaps: radial rho - R, axial |z| - H
      const double rho = std::sqrt(p_O[0] * p_O[0] + p_O[1] * p_O[1]);
      const double gap[2] = {rho - spec.radius_m, std::abs(p_O[2]) - spec.cylinder_half_length_m};
      const SimTK::Vec3 dir[2] = {rho > 0 ? SimTK::Vec3(p_O[0] / rho, p_O[1] / rho, 0) : SimTK::Vec3(1, 0, 0),
                                  SimTK::Vec3(0, 0, p_O[2] >= 0 ? 1 : -1)};
      return gapsToQuery(gap, dir);
    }
    case ObjectShape::ConvexMesh: {
      // s = max_i (n_i·p − d_i), n = n_i of the maximising plane
      int plane = 0;
      out.signed_distance_m = meshPlaneDistance(*spec.mesh, p_O, &plane);
      out.n_O = spec.mesh->normals_O[static_cast<size_t>(plane)];
      return out;
    }
  }
  throw std::invalid_argument(objectLabel(spec) + ": unknown shape");
}

SimTK::MassProperties objectMassProperties(const ContactObjectSpec& spec) {
  const double m = spec.mass_kg;
  SimTK::Inertia I_O;
  switch (spec.shape) {
    case ObjectShape::Box: {
      // I_xx = m (hy² + hz²) / 3 (half extents)
      const SimTK::Vec3& h = spec.box_half_extents_m;
      I_O = SimTK::Inertia(m * (h[1] * h[1] + h[2] * h[2]) / 3, m * (h[0] * h[0] + h[2] * h[2]) / 3,
                           m * (h[0] * h[0] + h[1] * h[1]) / 3);
      break;
    }
    case ObjectShape::Sphere:
      // I = 2/5 m R²
      I_O = SimTK::Inertia(0.4 * m * spec.radius_m * spec.radius_m);
      break;
    case ObjectShape::Cylinder: {
      // I_zz = m R²/2, I_xx = m (R²/4 + H²/3) (H half length)
      const double R2 = spec.radius_m * spec.radius_m, H2 = spec.cylinder_half_length_m * spec.cylinder_half_length_m;
      I_O = SimTK::Inertia(m * (R2 / 4 + H2 / 3), m * (R2 / 4 + H2 / 3), m * R2 / 2);
      break;
    }
    case ObjectShape::ConvexMesh:
      // signed-volume tetrahedra of the hull (contact/convex_mesh.h), centre of mass off O
      return convexMeshMassProperties(*spec.mesh, m);
    case ObjectShape::HalfSpace:
      throw std::invalid_argument(objectLabel(spec) + ": a halfspace has no finite mass properties");
  }
  return SimTK::MassProperties(m, SimTK::Vec3(0), I_O);
}

SimTK::Vec3 objectCenterOfMass(const ContactObjectSpec& spec) {
  switch (spec.shape) {
    case ObjectShape::Box:
    case ObjectShape::Sphere:
    case ObjectShape::Cylinder: return SimTK::Vec3(0);
    case ObjectShape::ConvexMesh: return spec.mesh->centroid_O;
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
