// graspd/server/geometry/primitive_object.h: an ObjectModel for a sphere, box, cylinder or
// capsule, exactly.
//
// What. Everything that has a closed form uses it (primitives.h): volume moments, area,
// bounding box and sphere, closest point, signed distance, ray hits, area-uniform sampling.
// The equivalent parametric surface (PrimitiveAsParametric) serves parametric() and
// kParameterGrid sampling, and its integrals give the paper centre Cm (zero for all four, by
// symmetry) and the area moments; surface_mesh() is its welded tessellation.
#pragma once

#include <memory>

#include "server/geometry/object_model.h"
#include "server/geometry/primitives.h"

namespace graspd::geometry {

struct PrimitiveObjectOptions {
  int tessellation_cells = 64;
  int planning_cells = 24;
};

class PrimitiveObject final : public ObjectModel {
 public:
  // @throws std::invalid_argument naming the field if a size is out of range.
  static std::shared_ptr<const PrimitiveObject> Create(const Primitive& primitive,
                                                       const PrimitiveObjectOptions& options = {});

  const Primitive& primitive() const { return primitive_; }
  const ParametricSurface* parametric() const override { return surface_.get(); }

  std::vector<SurfaceSample> SampleSurface(const SamplingOptions& options) const override;
  SurfaceQuery ClosestPoint(const Eigen::Vector3d& p_OQ) const override;
  std::optional<RayHit> CastRay(const Ray& ray) const override;
  const TriangleMesh& surface_mesh() const override { return surface_mesh_; }
  const TriangleMesh& planning_mesh() const override { return planning_mesh_; }

  ~PrimitiveObject() override;

 private:
  PrimitiveObject(const Primitive& primitive, std::shared_ptr<const ParametricSurface> surface,
                  ObjectSummary summary, TriangleMesh surface_mesh, TriangleMesh planning_mesh);

  Primitive primitive_;
  std::shared_ptr<const ParametricSurface> surface_;
  TriangleMesh surface_mesh_;
  TriangleMesh planning_mesh_;
};

}  // namespace graspd::geometry
