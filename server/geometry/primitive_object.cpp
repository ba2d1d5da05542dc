#include "server/geometry/primitive_object.h"

#include "server/common/check.h"
#include "server/geometry/parametric_object.h"

namespace graspd::geometry {

std::shared_ptr<const PrimitiveObject> PrimitiveObject::Create(
    const Primitive& primitive, const PrimitiveObjectOptions& options) {
  ValidatePrimitive(primitive);
  GRASPD_CHECK_ARG(options.tessellation_cells >= 4 && options.tessellation_cells <= 1024 &&
                       options.planning_cells >= 4 && options.planning_cells <= 1024,
                   "PrimitiveObjectOptions: cells must be in [4, 1024]");
  std::shared_ptr<const ParametricSurface> surface = PrimitiveAsParametric(primitive);
  const SurfaceIntegrals integrals = ComputeSurfaceIntegrals(*surface);
  ObjectSummary summary;
  summary.bounding_box = PrimitiveBoundingBox(primitive);
  summary.bounding_sphere = PrimitiveBoundingSphere(primitive);
  summary.surface = integrals.surface;
  summary.surface.measure = PrimitiveSurfaceArea(primitive);  // exact, same to ~1e-15
  summary.solid = PrimitiveVolumeIntegrals(primitive);
  summary.paper_centre = integrals.paper_centre;
  TriangleMesh mesh =
      TessellateAndWeld(*surface, options.tessellation_cells, options.tessellation_cells);
  TriangleMesh planning =
      TessellateAndWeld(*surface, options.planning_cells, options.planning_cells);
  return std::shared_ptr<const PrimitiveObject>(new PrimitiveObject(
      primitive, std::move(surface), std::move(summary), std::move(mesh), std::move(planning)));
}

PrimitiveObject::PrimitiveObject(const Primitive& primitive,
                                 std::shared_ptr<const ParametricSurface> surface,
                                 ObjectSummary summary, TriangleMesh surface_mesh,
                                 TriangleMesh planning_mesh)
    : ObjectModel(ObjectKind::kPrimitive, PrimitiveName(primitive), std::move(summary)),
      primitive_(primitive),
      surface_(std::move(surface)),
      surface_mesh_(std::move(surface_mesh)),
      planning_mesh_(std::move(planning_mesh)) {}

PrimitiveObject::~PrimitiveObject() = default;

std::vector<SurfaceSample> PrimitiveObject::SampleSurface(const SamplingOptions& options) const {
  CheckSamplingOptions(options);
  if (options.method == SamplingMethod::kParameterGrid) {
    return SampleParameterGrid(*surface_, options.count);
  }
  return SamplePrimitiveSurface(primitive_, options.count, options.seed);
}

SurfaceQuery PrimitiveObject::ClosestPoint(const Eigen::Vector3d& p_OQ) const {
  return PrimitiveClosestPoint(primitive_, p_OQ);
}

std::optional<RayHit> PrimitiveObject::CastRay(const Ray& ray) const {
  CheckRay(ray);
  return PrimitiveCastRay(primitive_, ray);
}

}  // namespace graspd::geometry
