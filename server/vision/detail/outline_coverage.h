// graspd/server/vision/detail/outline_coverage.h: whether the projection of a mesh covers a
// pixel, without rasterizing the whole mesh (the outer-contour test of contour.h).
//
// The estimator asks this for a few hundred pixels near the projected contour, while the mesh
// has tens of thousands of triangles. Rasterizing them all costs time in proportion to the
// mesh; casting the pixel's ray through the mesh's TriangleBvh (geometry/mesh_bvh.h, built
// once) costs a few dozen box and triangle tests, and the question is "any hit", so the walk
// stops at the first triangle hit (TriangleBvh::AnyHit). Most rays the estimator casts graze
// the surface just outside the outline and meet nothing; they visit the boxes along the
// silhouette.
//
// Coverage rule: the ray from the camera centre through the pixel centre (undistorted with
// the camera's model) meets the mesh in front of the camera. Without distortion this is the
// rule of RasterizeMesh (the pixel centre inside a projected triangle) up to ties on the
// triangles' edges; with distortion RasterizeMesh joins the distorted corners by straight
// lines, which differs only within a fraction of a pixel of the mesh's edges.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

#include "server/geometry/mesh.h"
#include "server/geometry/mesh_bvh.h"
#include "server/vision/stereo_calibration.h"

namespace graspd::vision::detail {

// A pixel's ray in the object frame: origin the camera centre, direction (x, y, 1) in C, so
// the ray parameter is the depth and any hit lies in front of the camera.
struct PixelRay {
  Eigen::Vector3d origin_O;
  Eigen::Vector3d direction_O;
};
PixelRay RayThroughPixel(const CameraIntrinsics& camera, const Eigen::Isometry3d& X_O_C,
                         const Eigen::Vector2i& pixel);

class OutlineCoverage {
 public:
  OutlineCoverage() = default;  // covers nothing
  explicit OutlineCoverage(const geometry::TriangleMesh& mesh);

  // Whether the ray meets any triangle of the mesh (at a parameter >= 0).
  bool Covers(const PixelRay& ray) const;

 private:
  std::optional<geometry::TriangleBvh> bvh_;  // none for a mesh without triangles
};

}  // namespace graspd::vision::detail
