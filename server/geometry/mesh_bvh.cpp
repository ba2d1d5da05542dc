#include "server/geometry/mesh_bvh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "server/common/check.h"

namespace graspd::geometry {
namespace {

double BoxDistanceSquared(const Eigen::Vector3d& q, const Eigen::Vector3d& lo,
                          const Eigen::Vector3d& hi) {
  const Eigen::Vector3d d = (lo - q).cwiseMax(q - hi).cwiseMax(0.0);
  return d.squaredNorm();
}

// The reciprocal of a ray direction for slab tests, a zero component taken as a tiny one of
// the same sign: its slabs then span (-huge, huge) when the origin lies between the planes and
// nothing when it does not, as in the limit, with no 0 * inf = NaN to test for per slab.
Eigen::Vector3d SlabInverse(const Eigen::Vector3d& direction) {
  Eigen::Vector3d inv;
  for (int k = 0; k < 3; ++k) {
    const double d = direction[k];
    inv[k] = 1.0 / (std::abs(d) < 1e-300 ? std::copysign(1e-300, d) : d);
  }
  return inv;
}

// Slab test; returns the entry parameter or +inf when the box is missed within max_distance.
double RayBoxEntry(const Eigen::Vector3d& origin, const Eigen::Vector3d& inv_direction,
                   const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double max_distance) {
  double t_near = 0.0, t_far = max_distance;
  for (int k = 0; k < 3; ++k) {
    const double t0 = (lo[k] - origin[k]) * inv_direction[k];
    const double t1 = (hi[k] - origin[k]) * inv_direction[k];
    t_near = std::max(t_near, std::min(t0, t1));
    t_far = std::min(t_far, std::max(t0, t1));
  }
  return t_near <= t_far ? t_near : kInfinity;
}

}  // namespace

TriangleBvh::TriangleBvh(const TriangleMesh& mesh) {
  GRASPD_CHECK_ARG(!mesh.triangles.empty(), "TriangleBvh: the mesh has no triangles");
  const std::size_t n = mesh.triangles.size();
  std::vector<BuildEntry> entries(n);
  for (std::size_t i = 0; i < n; ++i) {
    entries[i] = {(mesh.corner(i, 0) + mesh.corner(i, 1) + mesh.corner(i, 2)) / 3.0,
                  static_cast<std::int32_t>(i)};
  }
  // Tri corners are needed for node boxes during the build, so keep a per-triangle copy first.
  corners_.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k)
      corners_[3 * i + static_cast<std::size_t>(k)] = mesh.corner(i, k);
  }
  nodes_.reserve(2 * n / kLeafSize + 2);
  Build(0, static_cast<std::int32_t>(n), entries);
  order_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    order_[i] = entries[i].triangle;
  // Re-pack the corners in tree order so that a leaf's triangles are contiguous in memory.
  std::vector<Eigen::Vector3d> packed(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t src = static_cast<std::size_t>(order_[i]);
    for (std::size_t k = 0; k < 3; ++k)
      packed[3 * i + k] = corners_[3 * src + k];
  }
  corners_ = std::move(packed);
}

std::int32_t TriangleBvh::Build(std::int32_t begin, std::int32_t end,
                                std::vector<BuildEntry>& entries) {
  const std::int32_t index = static_cast<std::int32_t>(nodes_.size());
  nodes_.push_back({});
  if (end - begin <= kLeafSize) {
    Aabb box;
    for (std::int32_t i = begin; i < end; ++i) {
      const auto tri = static_cast<std::size_t>(entries[static_cast<std::size_t>(i)].triangle);
      for (std::size_t k = 0; k < 3; ++k)
        box.Extend(corners_[3 * tri + k]);
    }
    nodes_[static_cast<std::size_t>(index)] = {box.min_O, box.max_O, begin, end - begin};
    return index;
  }
  // Split at the median centroid along the longest side of the centroids' box.
  Aabb centroid_box;
  for (std::int32_t i = begin; i < end; ++i) {
    centroid_box.Extend(entries[static_cast<std::size_t>(i)].centroid);
  }
  Eigen::Index axis = 0;
  centroid_box.extent().maxCoeff(&axis);
  const std::int32_t mid = begin + (end - begin) / 2;
  std::nth_element(entries.begin() + begin, entries.begin() + mid, entries.begin() + end,
                   [axis](const BuildEntry& a, const BuildEntry& b) {
                     const double ca = a.centroid[axis], cb = b.centroid[axis];
                     return ca < cb || (ca == cb && a.triangle < b.triangle);
                   });
  const std::int32_t left = Build(begin, mid, entries);
  const std::int32_t right = Build(mid, end, entries);
  // A parent's box is the union of its children's, so corners are read once, at the leaves.
  const Node& l = nodes_[static_cast<std::size_t>(left)];
  const Node& r = nodes_[static_cast<std::size_t>(right)];
  const Eigen::Vector3d lo = l.lo.cwiseMin(r.lo), hi = l.hi.cwiseMax(r.hi);
  nodes_[static_cast<std::size_t>(index)] = {lo, hi, right, 0};
  return index;
}

BvhClosest TriangleBvh::ClosestPoint(const Eigen::Vector3d& q) const {
  BvhClosest best{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), kInfinity, -1,
                  TriangleFeature::kFace};
  std::array<std::int32_t, 128> stack;  // depth is about log2(n / 4) << 128
  int top = 0;
  stack[static_cast<std::size_t>(top++)] = 0;
  while (top > 0) {
    const std::int32_t index = stack[static_cast<std::size_t>(--top)];
    const Node& node = nodes_[static_cast<std::size_t>(index)];
    if (BoxDistanceSquared(q, node.lo, node.hi) >= best.distance_squared) continue;
    if (node.count > 0) {
      for (std::int32_t i = node.first; i < node.first + node.count; ++i) {
        const std::size_t base = 3 * static_cast<std::size_t>(i);
        const TriangleClosestPoint c =
            ClosestPointOnTriangle(q, corners_[base], corners_[base + 1], corners_[base + 2]);
        const double d = (c.point - q).squaredNorm();
        if (d < best.distance_squared) {
          best = {c.point, c.barycentric, d, order_[static_cast<std::size_t>(i)], c.feature};
        }
      }
      continue;
    }
    const std::int32_t left = index + 1, right = node.first;
    const Node& l = nodes_[static_cast<std::size_t>(left)];
    const Node& r = nodes_[static_cast<std::size_t>(right)];
    const double dl = BoxDistanceSquared(q, l.lo, l.hi);
    const double dr = BoxDistanceSquared(q, r.lo, r.hi);
    // Push the farther child first so the nearer one is searched first.
    if (dl <= dr) {
      stack[static_cast<std::size_t>(top++)] = right;
      stack[static_cast<std::size_t>(top++)] = left;
    } else {
      stack[static_cast<std::size_t>(top++)] = left;
      stack[static_cast<std::size_t>(top++)] = right;
    }
  }
  return best;
}

template <typename OnHit>
void TriangleBvh::WalkRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                          double& limit, OnHit&& on_hit) const {
  const Eigen::Vector3d inv = SlabInverse(direction);
  std::array<std::int32_t, 128> stack;
  int top = 0;
  stack[static_cast<std::size_t>(top++)] = 0;
  while (top > 0) {
    const std::int32_t index = stack[static_cast<std::size_t>(--top)];
    const Node& node = nodes_[static_cast<std::size_t>(index)];
    if (RayBoxEntry(origin, inv, node.lo, node.hi, limit) == kInfinity) continue;
    if (node.count > 0) {
      for (std::int32_t i = node.first; i < node.first + node.count; ++i) {
        const std::size_t base = 3 * static_cast<std::size_t>(i);
        const auto hit = IntersectRayTriangle(origin, direction, limit, corners_[base],
                                              corners_[base + 1], corners_[base + 2]);
        if (hit && on_hit(i, *hit)) return;
      }
      continue;
    }
    const std::int32_t left = index + 1, right = node.first;
    const Node& l = nodes_[static_cast<std::size_t>(left)];
    const Node& r = nodes_[static_cast<std::size_t>(right)];
    const double tl = RayBoxEntry(origin, inv, l.lo, l.hi, limit);
    const double tr = RayBoxEntry(origin, inv, r.lo, r.hi, limit);
    if (tl <= tr) {
      if (tr != kInfinity) stack[static_cast<std::size_t>(top++)] = right;
      if (tl != kInfinity) stack[static_cast<std::size_t>(top++)] = left;
    } else {
      if (tl != kInfinity) stack[static_cast<std::size_t>(top++)] = left;
      stack[static_cast<std::size_t>(top++)] = right;
    }
  }
}

std::optional<BvhHit> TriangleBvh::CastRay(const Eigen::Vector3d& origin,
                                           const Eigen::Vector3d& direction,
                                           double max_distance) const {
  std::optional<BvhHit> best;
  double limit = max_distance;
  WalkRay(origin, direction, limit, [&](std::int32_t i, const TriangleHit& hit) {
    if (!best || hit.distance < best->distance) {
      best = BvhHit{hit.distance, order_[static_cast<std::size_t>(i)],
                    Eigen::Vector3d(1.0 - hit.v - hit.w, hit.v, hit.w)};
      limit = hit.distance;  // only nearer hits from here on
    }
    return false;
  });
  return best;
}

bool TriangleBvh::AnyHit(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                         double max_distance) const {
  bool found = false;
  double limit = max_distance;
  WalkRay(origin, direction, limit, [&](std::int32_t, const TriangleHit&) {
    found = true;
    return true;  // the first hit answers the question
  });
  return found;
}

BvhClosest ClosestPointBruteForce(const TriangleMesh& mesh, const Eigen::Vector3d& q) {
  BvhClosest best{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), kInfinity, -1,
                  TriangleFeature::kFace};
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const TriangleClosestPoint c =
        ClosestPointOnTriangle(q, mesh.corner(i, 0), mesh.corner(i, 1), mesh.corner(i, 2));
    const double d = (c.point - q).squaredNorm();
    if (d < best.distance_squared) {
      best = {c.point, c.barycentric, d, static_cast<std::int32_t>(i), c.feature};
    }
  }
  return best;
}

std::optional<BvhHit> CastRayBruteForce(const TriangleMesh& mesh, const Eigen::Vector3d& origin,
                                        const Eigen::Vector3d& direction, double max_distance) {
  std::optional<BvhHit> best;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto hit = IntersectRayTriangle(origin, direction, max_distance, mesh.corner(i, 0),
                                          mesh.corner(i, 1), mesh.corner(i, 2));
    if (hit && (!best || hit->distance < best->distance)) {
      best = BvhHit{hit->distance, static_cast<std::int32_t>(i),
                    Eigen::Vector3d(1.0 - hit->v - hit->w, hit->v, hit->w)};
    }
  }
  return best;
}

}  // namespace graspd::geometry
