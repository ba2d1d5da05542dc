// graspd/server/geometry/parametric_object.h: an ObjectModel for a parametric surface H(s, t).
//
// What. Wraps a ParametricSurface and precomputes, once:
//  * the integrals of parametric_surface.h (paper centre Cm, area moments, and for closed
//    surfaces the solid's volume moments by the divergence theorem, Gauss-Legendre);
//  * a grid tessellation (tessellation_cells per direction plus the breaks) with its (s, t)
//    and a TriangleBvh over it, which gives queries a starting point;
//  * a table of cell areas for area-uniform sampling.
// Queries then refine on the exact surface:
//  * ClosestPoint: the tree's nearest tessellation point, mapped to (s, t) by barycentric
//    weights, then Newton on the gradient of |H(s, t) - q|^2 (second derivatives by
//    differences of frames; Gauss-Newton where the Hessian is not positive definite), steps
//    halved until the distance drops; t and s wrap where the surface is periodic, else are
//    clamped to [0, 1]. It finds the nearest point near the tessellation's answer, which is
//    the global one unless two far-apart parts of the surface are within the chord error of
//    the same distance.
//    The sign is that of (q - H) . N at the answer.
//  * CastRay: the tree's hit, then Newton on H(s, t) = o + lambda d.
//  * SampleSurface kAreaUniform: a cell drawn by area from the table (area_table_cells^2
//    cells, each measured with a 2x2 Gauss rule), then (s, t) uniform in the cell: uniform by
//    area up to the variation of |N| inside one cell. kParameterGrid: cell centres of an
//    n x n grid, n = ceil(sqrt(count)).
// The paper's particle has no area: its samples are the point with a zero normal, and its
// closest point is the point itself (distance >= 0).
// Bounding box and sphere come from the tessellation vertices: exact at the grid (which has
// lines at every break, so box corners are exact), but a curved surface may bulge past them
// by the chord error, about (pi / cells)^2 / 2 of the radius (1.2e-3 R at 64 cells).
#pragma once

#include <memory>
#include <vector>

#include "server/geometry/mesh_bvh.h"
#include "server/geometry/object_model.h"
#include "server/geometry/parametric_surface.h"

namespace graspd::geometry {

struct ParametricObjectOptions {
  int tessellation_cells = 64;  // per direction, plus the surface's breaks
  QuadratureOptions quadrature{32, 5};
  int area_table_cells = 64;
  std::size_t planning_max_triangles = 4096;
  double max_extent_m = 10.0;  // the tessellation's largest bounding-box side (as ExpressionLimits)
};

class ParametricObject final : public ObjectModel {
 public:
  // @throws std::invalid_argument if the surface is null, not finite somewhere the integrals
  //         or the tessellation look, a closed surface does not tessellate into a closed
  //         manifold (e.g. it pinches itself), its tessellation is more than max_extent_m
  //         across, or the options are out of range.
  static std::shared_ptr<const ParametricObject> Create(
      std::shared_ptr<const ParametricSurface> surface,
      const ParametricObjectOptions& options = {});

  const ParametricSurface& surface() const { return *surface_; }
  const ParametricSurface* parametric() const override { return surface_.get(); }

  std::vector<SurfaceSample> SampleSurface(const SamplingOptions& options) const override;
  SurfaceQuery ClosestPoint(const Eigen::Vector3d& p_OQ) const override;
  std::optional<RayHit> CastRay(const Ray& ray) const override;
  const TriangleMesh& surface_mesh() const override { return surface_mesh_; }
  const TriangleMesh& planning_mesh() const override { return planning_mesh_; }

  ~ParametricObject() override;

 private:
  struct Parts;
  explicit ParametricObject(Parts parts);

  std::shared_ptr<const ParametricSurface> surface_;
  SurfaceTessellation tessellation_;
  std::unique_ptr<TriangleBvh> bvh_;  // null for a particle
  TriangleMesh surface_mesh_;
  TriangleMesh planning_mesh_;
  std::vector<double> area_cdf_;  // cumulative, row-major over (s cell, t cell)
  int area_cells_ = 0;
};

// Tessellation welded and checked: a closed manifold mesh for closed surfaces, an open one
// otherwise (empty for a particle).
// @throws std::invalid_argument as ValidateAndRepairMesh when a closed surface's tessellation
//         is not a closed manifold.
TriangleMesh TessellateAndWeld(const ParametricSurface& surface, int n_s, int n_t);

}  // namespace graspd::geometry
