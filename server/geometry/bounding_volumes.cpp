#include "server/geometry/bounding_volumes.h"

#include <algorithm>
#include <cmath>

namespace graspd::geometry {
namespace {

double MaxDistance(std::span<const Eigen::Vector3d> points, const Eigen::Vector3d& centre,
                   std::size_t* farthest = nullptr) {
  double best = 0.0;
  std::size_t index = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double d = (points[i] - centre).squaredNorm();
    if (d > best) {
      best = d;
      index = i;
    }
  }
  if (farthest != nullptr) *farthest = index;
  return std::sqrt(best);
}

// Ritter (1990): a spread pair gives the first sphere; grow it over the points left outside.
BoundingSphere Ritter(std::span<const Eigen::Vector3d> points) {
  std::size_t a = 0, b = 0;
  MaxDistance(points, points[0], &a);
  MaxDistance(points, points[a], &b);
  BoundingSphere sphere{0.5 * (points[a] + points[b]), 0.5 * (points[a] - points[b]).norm()};
  for (const Eigen::Vector3d& p : points) {
    const double d = (p - sphere.p_OC).norm();
    if (d > sphere.radius_m) {
      const double grown = 0.5 * (sphere.radius_m + d);
      sphere.p_OC += (d - grown) / d * (p - sphere.p_OC);
      sphere.radius_m = grown;
    }
  }
  return sphere;
}

}  // namespace

Aabb ComputeAabb(std::span<const Eigen::Vector3d> points) {
  Aabb box;
  for (const Eigen::Vector3d& p : points)
    box.Extend(p);
  return box;
}

BoundingSphere ComputeBoundingSphere(std::span<const Eigen::Vector3d> points) {
  if (points.empty()) return {};
  const Eigen::Vector3d box_centre = ComputeAabb(points).center();
  BoundingSphere best{box_centre, MaxDistance(points, box_centre)};

  const BoundingSphere ritter = Ritter(points);
  const double ritter_radius = MaxDistance(points, ritter.p_OC);
  if (ritter_radius < best.radius_m) best = {ritter.p_OC, ritter_radius};

  Eigen::Vector3d centre = box_centre;
  constexpr int kSteps = 100;
  for (int k = 1; k <= kSteps; ++k) {
    std::size_t far = 0;
    MaxDistance(points, centre, &far);
    centre += (points[far] - centre) / static_cast<double>(k + 1);
  }
  const double iterated_radius = MaxDistance(points, centre);
  if (iterated_radius < best.radius_m) best = {centre, iterated_radius};
  // The radius is a measured maximum; one ulp-scale pad keeps every point inside after the
  // caller recomputes distances in a different order.
  best.radius_m *= 1.0 + 1e-12;
  return best;
}

}  // namespace graspd::geometry
