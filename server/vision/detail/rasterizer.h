// graspd/server/vision/detail/rasterizer.h: z-buffered triangle coverage on a sample grid, for
// the synthetic renderer (supersampled) and the estimator's model masks (low resolution).
//
// Grid coordinates: sample (i, j) has its centre at (i, j); callers map camera pixels to the
// grid (renderer: s = (u + 0.5) n - 0.5 for n samples per pixel side). A sample belongs to a
// triangle when its centre lies inside or on an edge. Depth: 1/z interpolated linearly in
// the grid (exact for a pinhole without distortion); the nearest label wins.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "server/geometry/mesh.h"
#include "server/vision/stereo_calibration.h"

namespace graspd::vision::detail {

struct LabelGrid {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> label;   // 0 empty
  std::vector<float> inverse_depth;  // 1/z of the nearest surface, 0 where empty

  void Reset(int w, int h);
};

// Vertices already in the camera frame C (metres); `to_grid` maps a camera pixel (u, v) to
// grid coordinates as grid = scale * (u, v) + offset. Triangles with a vertex at z <= near_m
// are skipped.
struct GridMapping {
  double scale = 1.0;
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
};

void RasterizeMesh(const geometry::TriangleMesh& mesh,
                   const std::vector<Eigen::Vector3d>& vertices_C, const CameraIntrinsics& camera,
                   const GridMapping& mapping, std::uint8_t label, LabelGrid& grid,
                   double near_m = 1e-3);

}  // namespace graspd::vision::detail
