// graspd/server/geometry/mesh_bvh.h: a bounding-volume hierarchy over a triangle mesh for
// closest-point and ray queries.
//
// What. A binary tree of axis-aligned boxes, built top-down by splitting each node's triangles
// at the median centroid along the longest axis of the centroid box, down to leaves of at most
// kLeafSize triangles. Queries walk it depth-first, nearer child first, and skip any box that
// cannot beat the best answer so far; on a 65k-triangle YCB mesh a closest-point query visits
// a few dozen triangles instead of all of them (bench/geometry/).
// The tree owns a copy of the triangle corners (packed per triangle for locality), so it does
// not depend on the mesh's lifetime. Immutable after construction; queries are const and
// thread-safe.
// Units: metres; frame: the mesh's (object frame O).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "server/geometry/mesh.h"
#include "server/geometry/triangle_geometry.h"

namespace graspd::geometry {

struct BvhClosest {
  Eigen::Vector3d point;
  Eigen::Vector3d barycentric;
  double distance_squared;
  std::int32_t triangle;
  TriangleFeature feature;
};

struct BvhHit {
  double distance;
  std::int32_t triangle;
  Eigen::Vector3d barycentric;
};

class TriangleBvh {
 public:
  static constexpr int kLeafSize = 4;

  // @throws std::invalid_argument if the mesh has no triangles.
  explicit TriangleBvh(const TriangleMesh& mesh);

  // The mesh point nearest to q (ties: the lowest-numbered triangle found first).
  BvhClosest ClosestPoint(const Eigen::Vector3d& q) const;
  // The nearest hit along origin + lambda direction, lambda in [0, max_distance].
  std::optional<BvhHit> CastRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                double max_distance) const;
  // Whether the ray meets any triangle within [0, max_distance]: CastRay's walk, stopped at
  // the first hit (a visibility or coverage test needs no more).
  bool AnyHit(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
              double max_distance) const;

  std::size_t triangle_count() const { return corners_.size() / 3; }
  std::size_t node_count() const { return nodes_.size(); }

 private:
  struct Node {
    Eigen::Vector3d lo, hi;
    std::int32_t first;  // leaf: first entry in order_; inner: index of the right child
    std::int32_t count;  // leaf: number of triangles (> 0); inner: 0 (left child is next)
  };
  struct BuildEntry {
    Eigen::Vector3d centroid;
    std::int32_t triangle;
  };
  std::int32_t Build(std::int32_t begin, std::int32_t end, std::vector<BuildEntry>& entries);
  // Depth-first, nearer child first, over the boxes the ray enters within `limit`; calls
  // on_hit(tree position, hit) for each triangle hit within `limit` (which on_hit may lower)
  // and stops when it returns true.
  template <typename OnHit>
  void WalkRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double& limit,
               OnHit&& on_hit) const;

  std::vector<Eigen::Vector3d> corners_;  // 3 per triangle, in tree order
  std::vector<std::int32_t> order_;       // tree position -> original triangle index
  std::vector<Node> nodes_;
};

// Reference implementations that test every triangle: the baselines the tests and benchmarks
// compare the tree with.
BvhClosest ClosestPointBruteForce(const TriangleMesh& mesh, const Eigen::Vector3d& q);
std::optional<BvhHit> CastRayBruteForce(const TriangleMesh& mesh, const Eigen::Vector3d& origin,
                                        const Eigen::Vector3d& direction, double max_distance);

}  // namespace graspd::geometry
