// graspd/plugins/parallel/parallel_search.cpp: FindParallelGrasps.
#include "plugins/parallel/parallel_search.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace graspd::styles {
namespace {

// Normals shorter than this are "no normal".
constexpr double kMinNormal = 0.5;
// Points of the refinement pattern: a ring of this many around the current best.
constexpr int kPatternPoints = 8;

std::optional<geometry::RayHit> EntryFromFarSide(const geometry::ObjectModel& object,
                                                 const Eigen::Vector3d& through,
                                                 const Eigen::Vector3d& n3, double far) {
  geometry::Ray ray;
  ray.p_OR = through - far * n3;
  ray.d_O = n3;
  ray.max_distance_m = 2.0 * far;
  return object.CastRay(ray);
}

}  // namespace

bool OpposingPair(const geometry::ObjectModel& object, const Eigen::Vector3d& p3,
                  const Eigen::Vector3d& n3_in, const ParallelSearchOptions& options,
                  ParallelContacts& out) {
  if (n3_in.norm() < kMinNormal) return false;
  const Eigen::Vector3d n3 = n3_in.normalized();
  const double axial = options.axis_O.dot(n3);
  if (std::abs(axial) > options.axis_tolerance) return false;
  const Eigen::Vector3d a = (options.axis_O - axial * n3).normalized();
  const geometry::BoundingSphere& bs = object.bounding_sphere();
  // Far enough that the ray starts outside the bounding sphere.
  const double far = (p3 - bs.p_OC).norm() + bs.radius_m + 0.01;
  const Eigen::Vector3d through[2] = {p3 - options.finger_offset_m * a,
                                      p3 + options.finger_offset_m * a};
  Eigen::Vector3d p[2], n[2];
  double width[2];
  for (int k = 0; k < 2; ++k) {
    const std::optional<geometry::RayHit> hit = EntryFromFarSide(object, through[k], n3, far);
    if (!hit) return false;
    width[k] = (p3 - hit->p_OS).dot(n3);
    if (width[k] <= 0.0 || width[k] > options.max_width_m) return false;
    if ((hit->n_O + n3).norm() > options.antiparallel_tolerance) return false;
    p[k] = hit->p_OS;
    n[k] = hit->n_O.normalized();
  }
  out.p3 = p3;
  out.n3 = n3;
  out.p1 = p[0];
  out.n1 = n[0];
  out.p2 = p[1];
  out.n2 = n[1];
  out.width_m = 0.5 * (width[0] + width[1]);
  out.residual = (n[0] + n3).norm() + (n[1] + n3).norm() + std::abs(axial) +
                 std::abs(width[0] - width[1]) / options.finger_offset_m;
  return true;
}

ParallelSearchResult FindParallelGrasps(const geometry::ObjectModel& object,
                                        const std::vector<geometry::SurfaceSample>& seeds,
                                        const ParallelSearchOptions& options) {
  ParallelSearchResult result;
  std::vector<ParallelContacts> coarse;
  for (const geometry::SurfaceSample& s : seeds) {
    if (s.n_O.norm() < kMinNormal ||
        std::abs(options.axis_O.dot(s.n_O.normalized())) > options.axis_tolerance) {
      continue;
    }
    ++result.seeds_tried;
    ParallelContacts c;
    if (OpposingPair(object, s.p_OS, s.n_O, options, c)) coarse.push_back(c);
  }
  result.pairs_found = static_cast<int>(coarse.size());
  std::stable_sort(
      coarse.begin(), coarse.end(),
      [](const ParallelContacts& a, const ParallelContacts& b) { return a.residual < b.residual; });

  // The best distinct seeds, refined on a shrinking ring in the tangent plane.
  const double d2 = options.diversity_m * options.diversity_m;
  for (const ParallelContacts& seed : coarse) {
    if (static_cast<int>(result.grasps.size()) >= options.refine_count) break;
    const bool duplicate =
        std::any_of(result.grasps.begin(), result.grasps.end(),
                    [&](const ParallelContacts& g) { return (g.p3 - seed.p3).squaredNorm() < d2; });
    if (duplicate) continue;
    ParallelContacts best = seed;
    double step = options.refine_step_m;
    for (int round = 0; round < options.refine_rounds; ++round, step *= 0.5) {
      const Eigen::Vector3d u = best.n3.unitOrthogonal();
      const Eigen::Vector3d v = best.n3.cross(u);
      const ParallelContacts centre = best;
      for (int i = 0; i < kPatternPoints; ++i) {
        const double angle = 2.0 * std::numbers::pi * i / kPatternPoints;
        const Eigen::Vector3d q = centre.p3 + step * (std::cos(angle) * u + std::sin(angle) * v);
        const geometry::SurfaceQuery on = object.ClosestPoint(q);
        ParallelContacts c;
        if (OpposingPair(object, on.p_OS, on.n_O, options, c) && c.residual < best.residual) {
          best = c;
        }
      }
    }
    result.grasps.push_back(best);
  }
  std::stable_sort(
      result.grasps.begin(), result.grasps.end(),
      [](const ParallelContacts& a, const ParallelContacts& b) { return a.residual < b.residual; });
  return result;
}

}  // namespace graspd::styles
