// graspd/server/vision/detail/outline_coverage.cpp
#include "server/vision/detail/outline_coverage.h"

#include <limits>

namespace graspd::vision::detail {

PixelRay RayThroughPixel(const CameraIntrinsics& camera, const Eigen::Isometry3d& X_O_C,
                         const Eigen::Vector2i& pixel) {
  const Eigen::Vector2d xy = camera.UndistortPixel(pixel.cast<double>());
  return {X_O_C.translation(), X_O_C.linear() * Eigen::Vector3d(xy.x(), xy.y(), 1.0)};
}

OutlineCoverage::OutlineCoverage(const geometry::TriangleMesh& mesh) {
  if (!mesh.triangles.empty()) bvh_.emplace(mesh);
}

bool OutlineCoverage::Covers(const PixelRay& ray) const {
  return bvh_ &&
         bvh_->AnyHit(ray.origin_O, ray.direction_O, std::numeric_limits<double>::infinity());
}

}  // namespace graspd::vision::detail
