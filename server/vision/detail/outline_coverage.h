// graspd/server/vision/detail/outline_coverage.h: whether the projection of a mesh covers a
// pixel, without rasterizing the whole mesh (the outer-contour test of contour.h).
//
// The estimator asks this for a few hundred pixels near the projected contour, while the mesh
// has tens of thousands of triangles. Rasterizing them all costs time in proportion to the
// mesh; casting the pixel's ray against a bounding-volume hierarchy of the mesh (built once)
// costs a few dozen box and triangle tests. The question is "any hit", not "which hit", so
// the walk stops at the first triangle hit, and its boxes are single-precision (padded
// outward, so a box never misses a ray its triangles meet) to halve the memory it reads;
// the triangle tests are exact (geometry::IntersectRayTriangle), and on a closed mesh only
// triangles facing the camera are tested. Most rays the estimator
// casts graze the surface just outside the outline and meet nothing; they visit the boxes
// along the silhouette.
//
// Coverage rule: the ray from the camera centre through the pixel centre (undistorted with
// the camera's model) meets the mesh in front of the camera. Without distortion this is the
// rule of RasterizeMesh (the pixel centre inside a projected triangle) up to ties on the
// triangles' edges; with distortion RasterizeMesh joins the distorted corners by straight
// lines, which differs only within a fraction of a pixel of the mesh's edges.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <vector>

#include "server/geometry/mesh.h"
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
  // `closed`: the mesh is closed and consistently oriented, so a ray from outside first meets
  // a triangle facing it and the others need no test.
  OutlineCoverage(const geometry::TriangleMesh& mesh, bool closed);

  // Whether the ray meets any triangle of the mesh (at a parameter >= 0).
  bool Covers(const PixelRay& ray) const;

 private:
  // A reference to a subtree: >= 0 an inner node's index, < 0 the leaf -(ref + 1).
  using Ref = int;
  // An inner node holds both children's boxes, so a visit reads one cache line.
  struct Node {
    std::array<float, 6> box[2];  // per child: lo x y z, hi x y z
    Ref child[2];
  };
  struct Leaf {
    int first;  // into corners_ / 3 and planes_
    int count;
  };
  struct Entry {
    Eigen::Vector3d centroid;
    int triangle;
  };
  // Builds the subtree of entries [begin, end); returns its reference and box.
  Ref Build(const geometry::TriangleMesh& mesh, std::vector<Entry>& entries, int begin, int end,
            std::array<float, 6>& box);
  bool LeafHit(const Leaf& leaf, const PixelRay& ray) const;

  std::array<float, 6> root_box_{};
  Ref root_ = 0;
  std::vector<Node> nodes_;
  std::vector<Leaf> leaves_;
  std::vector<Eigen::Vector3d> corners_;  // 3 per triangle, in tree order
  std::vector<Eigen::Vector4d> planes_;   // per triangle in tree order: unit normal, offset
  bool closed_ = false;
};

}  // namespace graspd::vision::detail
