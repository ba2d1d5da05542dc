// graspd/server/geometry/object_model.h: the one interface every planner, metric and simulator
// sees for an object, whatever it was made from.
//
// Kinds and how to build them (each immutable once built, shared across threads):
//   parametric  ParametricObject::Create(surface)       parametric_object.h; surfaces from
//               surface_library.h, revolution_surface.h, expression_surface.h
//   mesh        MeshObject::Create(ValidatedMesh), LoadMeshObjectFromFile/Bytes  mesh_object.h
//   primitive   PrimitiveObject::Create(Sphere{...} | Box | Cylinder | Capsule)  primitive_object.h
//
// Centres: which is which, and who uses which.
//   paper_centre()    the paper's Cm (eq. 45), int int H ds dt over the parameter square: a
//                     parameter-space mean that moves when the parametrisation is re-spaced.
//                     Meshes have no (s, t); their paper_centre is the surface centroid (the
//                     same mean for a parametrisation uniform in area). Use it only to
//                     reproduce the paper literally (e.g. a "paper" mode of three_point, eq. 46).
//   centre_of_mass()  the solid's centroid at uniform density (closed objects only). Use it for
//                     physics and for every equilibrium computation: three_point's eq. 46 by
//                     default, the moment sums of eq. 44 and of the metrics, the simulator's
//                     body frame, the base_plane/parallel fits through "the middle".
//   reference_centre() centre_of_mass() when closed, else the surface centroid: what a
//                     consumer that must also accept open surfaces should use.
// principal_axes(): of the solid inertia (closed), else of the surface's area second moment
// (a thin shell); the paper's principal axis L_p is the axis of the smallest moment (the long
// axis) of these, R_OP.col(0).
// Mass: MassFromDensity(rho) or MassFromTotalMass(m), closed objects only.
//
// Queries (all const, thread-safe, deterministic):
//   SampleSurface  area-uniform with an explicit seed, or a fixed (s, t) grid (parametric
//                  views only); outward unit normals.
//   ClosestPoint   nearest surface point, outward normal and signed distance (geometry_types.h)
//   CastRay        first hit along a ray.
//   parametric()   H(s, t) for planners that search parameter space (primitives too; null for
//                  meshes).
//   surface_mesh() a triangle mesh of the surface, closed when the object is: the validated
//                  mesh itself, or a welded tessellation (parametric, primitive).
//   planning_mesh() the same within a triangle budget (simplified), for collision shapes and
//                  coarse searches; samples and distances always use the full surface.
//
// Frame O, SI units (m, m^2, m^3, kg, kg m^2).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "server/geometry/geometry_types.h"
#include "server/geometry/mass_properties.h"
#include "server/geometry/mesh.h"
#include "server/geometry/parametric_surface.h"

namespace graspd::geometry {

enum class ObjectKind { kParametric, kMesh, kPrimitive };

// What a concrete object computes once when built and hands to ObjectModel.
struct ObjectSummary {
  Aabb bounding_box;
  BoundingSphere bounding_sphere;
  MomentIntegrals surface;               // int dA, int p dA, int p p^T dA
  std::optional<MomentIntegrals> solid;  // int dV, ... for closed objects
  Eigen::Vector3d paper_centre = Eigen::Vector3d::Zero();
};

class ObjectModel {
 public:
  ObjectModel(const ObjectModel&) = delete;
  ObjectModel& operator=(const ObjectModel&) = delete;
  virtual ~ObjectModel();

  ObjectKind kind() const { return kind_; }
  const std::string& name() const { return name_; }

  const Aabb& bounding_box() const { return summary_.bounding_box; }
  const BoundingSphere& bounding_sphere() const { return summary_.bounding_sphere; }
  double surface_area_m2() const { return summary_.surface.measure; }
  const MomentIntegrals& surface_integrals() const { return summary_.surface; }
  bool is_closed() const { return summary_.solid.has_value(); }
  // Unit-density volume integrals; empty for open surfaces.
  const std::optional<MomentIntegrals>& volume_integrals() const { return summary_.solid; }
  double volume_m3() const { return summary_.solid ? summary_.solid->measure : 0.0; }

  const Eigen::Vector3d& paper_centre() const { return summary_.paper_centre; }
  // @throws std::invalid_argument if the object is not closed.
  Eigen::Vector3d centre_of_mass() const;
  Eigen::Vector3d reference_centre() const;
  const PrincipalAxes& principal_axes() const { return axes_; }

  // @throws std::invalid_argument if the object is not closed or the value is not a positive
  //         finite number.
  MassProperties MassFromDensity(double density_kg_m3) const;
  MassProperties MassFromTotalMass(double mass_kg) const;

  // @throws std::invalid_argument if options.count is outside [1, kMaxSamples] or the method
  //         does not apply to this object (kParameterGrid on a mesh).
  virtual std::vector<SurfaceSample> SampleSurface(const SamplingOptions& options) const = 0;
  virtual SurfaceQuery ClosestPoint(const Eigen::Vector3d& p_OQ) const = 0;
  double SignedDistance(const Eigen::Vector3d& p_OQ) const {
    return ClosestPoint(p_OQ).signed_distance_m;
  }
  // nullopt when the ray misses. @throws std::invalid_argument if d_O is not a unit vector.
  virtual std::optional<RayHit> CastRay(const Ray& ray) const = 0;

  virtual const ParametricSurface* parametric() const { return nullptr; }
  virtual const TriangleMesh& surface_mesh() const = 0;
  virtual const TriangleMesh& planning_mesh() const = 0;

 protected:
  ObjectModel(ObjectKind kind, std::string name, ObjectSummary summary);
  // @throws std::invalid_argument for a count outside [1, kMaxSamples].
  static void CheckSamplingOptions(const SamplingOptions& options);
  // @throws std::invalid_argument unless the ray is finite with a unit direction.
  static void CheckRay(const Ray& ray);

 private:
  ObjectKind kind_;
  std::string name_;
  ObjectSummary summary_;
  PrincipalAxes axes_;
};

}  // namespace graspd::geometry
