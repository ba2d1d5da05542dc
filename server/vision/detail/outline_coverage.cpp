// graspd/server/vision/detail/outline_coverage.cpp
#include "server/vision/detail/outline_coverage.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "server/geometry/triangle_geometry.h"

namespace graspd::vision::detail {
namespace {

constexpr int kLeafTriangles = 4;
constexpr int kMaxDepth = 128;  // median splits: depth about log2(n / 4)

// Rounds outward to float with a margin, so float boxes still hold their double corners.
float Down(double x) {
  return std::nextafter(static_cast<float>(x - 1e-7 * (1.0 + std::abs(x))),
                        -std::numeric_limits<float>::infinity());
}
float Up(double x) {
  return std::nextafter(static_cast<float>(x + 1e-7 * (1.0 + std::abs(x))),
                        std::numeric_limits<float>::infinity());
}

// The ray prepared for slab tests: a zero direction component becomes tiny instead (its slabs
// then span (-huge, huge) or nothing, as the limit says), which keeps the test free of NaNs.
struct SlabRay {
  float origin[3];
  float inverse[3];

  explicit SlabRay(const PixelRay& ray) {
    for (int k = 0; k < 3; ++k) {
      double d = ray.direction_O[k];
      if (std::abs(d) < 1e-30) d = std::copysign(1e-30, d);
      origin[k] = static_cast<float>(ray.origin_O[k]);
      inverse[k] = static_cast<float>(1.0 / d);
    }
  }
  // Entry parameter into the box (lo x y z, hi x y z), or +inf if the ray (parameter >= 0)
  // misses it.
  float Entry(const std::array<float, 6>& box) const {
    float t_near = 0.0f, t_far = std::numeric_limits<float>::infinity();
    for (std::size_t k = 0; k < 3; ++k) {
      const float t0 = (box[k] - origin[k]) * inverse[k];
      const float t1 = (box[k + 3] - origin[k]) * inverse[k];
      t_near = std::max(t_near, std::min(t0, t1));
      t_far = std::min(t_far, std::max(t0, t1));
    }
    return t_near <= t_far ? t_near : std::numeric_limits<float>::infinity();
  }
};

}  // namespace

PixelRay RayThroughPixel(const CameraIntrinsics& camera, const Eigen::Isometry3d& X_O_C,
                         const Eigen::Vector2i& pixel) {
  const Eigen::Vector2d xy = camera.UndistortPixel(pixel.cast<double>());
  return {X_O_C.translation(), X_O_C.linear() * Eigen::Vector3d(xy.x(), xy.y(), 1.0)};
}

OutlineCoverage::OutlineCoverage(const geometry::TriangleMesh& mesh, bool closed)
    : closed_(closed) {
  if (mesh.triangles.empty()) return;
  std::vector<Entry> entries(mesh.triangles.size());
  for (std::size_t f = 0; f < entries.size(); ++f) {
    entries[f] = {(mesh.corner(f, 0) + mesh.corner(f, 1) + mesh.corner(f, 2)) / 3.0,
                  static_cast<int>(f)};
  }
  nodes_.reserve(entries.size() / kLeafTriangles + 1);
  leaves_.reserve(entries.size() / kLeafTriangles + 2);
  corners_.reserve(3 * entries.size());
  planes_.reserve(entries.size());
  root_ = Build(mesh, entries, 0, static_cast<int>(entries.size()), root_box_);
}

OutlineCoverage::Ref OutlineCoverage::Build(const geometry::TriangleMesh& mesh,
                                            std::vector<Entry>& entries, int begin, int end,
                                            std::array<float, 6>& box) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo, centroid_lo = lo, centroid_hi = hi;
  for (int k = begin; k < end; ++k) {
    const Entry& entry = entries[static_cast<std::size_t>(k)];
    for (int j = 0; j < 3; ++j) {
      lo = lo.cwiseMin(mesh.corner(static_cast<std::size_t>(entry.triangle), j));
      hi = hi.cwiseMax(mesh.corner(static_cast<std::size_t>(entry.triangle), j));
    }
    centroid_lo = centroid_lo.cwiseMin(entry.centroid);
    centroid_hi = centroid_hi.cwiseMax(entry.centroid);
  }
  box = {Down(lo.x()), Down(lo.y()), Down(lo.z()), Up(hi.x()), Up(hi.y()), Up(hi.z())};
  if (end - begin <= kLeafTriangles) {
    leaves_.push_back({static_cast<int>(planes_.size()), end - begin});
    for (int k = begin; k < end; ++k) {
      const auto f = static_cast<std::size_t>(entries[static_cast<std::size_t>(k)].triangle);
      const Eigen::Vector3d n = geometry::TriangleNormal(mesh, f);
      planes_.emplace_back(n.x(), n.y(), n.z(), n.dot(mesh.corner(f, 0)));
      for (int j = 0; j < 3; ++j)
        corners_.push_back(mesh.corner(f, j));
    }
    return -static_cast<int>(leaves_.size());
  }
  int axis = 0;
  (centroid_hi - centroid_lo).maxCoeff(&axis);
  const int mid = begin + (end - begin) / 2;
  std::nth_element(
      entries.begin() + begin, entries.begin() + mid, entries.begin() + end,
      [axis](const Entry& a, const Entry& b) { return a.centroid[axis] < b.centroid[axis]; });
  const auto index = static_cast<std::size_t>(nodes_.size());
  nodes_.push_back({});
  Node node;
  node.child[0] = Build(mesh, entries, begin, mid, node.box[0]);
  node.child[1] = Build(mesh, entries, mid, end, node.box[1]);
  nodes_[index] = node;
  return static_cast<int>(index);
}

bool OutlineCoverage::LeafHit(const Leaf& leaf, const PixelRay& ray) const {
  for (int i = leaf.first; i < leaf.first + leaf.count; ++i) {
    const Eigen::Vector4d& plane = planes_[static_cast<std::size_t>(i)];
    if (closed_ && !(plane.head<3>().dot(ray.origin_O) > plane.w())) continue;
    const std::size_t base = 3 * static_cast<std::size_t>(i);
    if (geometry::IntersectRayTriangle(ray.origin_O, ray.direction_O,
                                       std::numeric_limits<double>::max(), corners_[base],
                                       corners_[base + 1], corners_[base + 2])) {
      return true;
    }
  }
  return false;
}

bool OutlineCoverage::Covers(const PixelRay& ray) const {
  if (planes_.empty()) return false;
  const SlabRay slab(ray);
  constexpr float kMiss = std::numeric_limits<float>::infinity();
  if (slab.Entry(root_box_) == kMiss) return false;
  std::array<Ref, kMaxDepth> stack;
  int top = 0;
  stack[static_cast<std::size_t>(top++)] = root_;
  while (top > 0) {
    const Ref ref = stack[static_cast<std::size_t>(--top)];
    if (ref < 0) {
      if (LeafHit(leaves_[static_cast<std::size_t>(-ref - 1)], ray)) return true;
      continue;
    }
    // Visit the nearer child first: a ray inside the outline then finds a hit sooner.
    const Node& node = nodes_[static_cast<std::size_t>(ref)];
    const float t0 = slab.Entry(node.box[0]);
    const float t1 = slab.Entry(node.box[1]);
    const int near_child = t0 <= t1 ? 0 : 1;
    const float t_near = near_child == 0 ? t0 : t1, t_far = near_child == 0 ? t1 : t0;
    if (t_far != kMiss) stack[static_cast<std::size_t>(top++)] = node.child[1 - near_child];
    if (t_near != kMiss) stack[static_cast<std::size_t>(top++)] = node.child[near_child];
  }
  return false;
}

}  // namespace graspd::vision::detail
