// graspd/plugins/base_plane/palm_placement.cpp: SelectPalmSites and PlacePalm.
#include "plugins/base_plane/palm_placement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "plugins/common/hand_collision.h"

namespace graspd::styles {
namespace {

constexpr double kMinNormal = 0.5;
// Points on the palm disk used for the push-out (rings, points per ring).
constexpr int kPalmRings = 2;
constexpr int kPalmPointsPerRing = 12;
// Turns of the palm triangle tried (30 deg apart: the triangle repeats after 120 deg).
constexpr int kTriangleTurns = 4;

// A frame with z = z_O and y as close to y_hint as the plane allows.
Eigen::Matrix3d FrameFromZ(const Eigen::Vector3d& z_O, const Eigen::Vector3d& y_hint_O) {
  Eigen::Vector3d y = y_hint_O - y_hint_O.dot(z_O) * z_O;
  if (y.norm() < 1e-6) y = z_O.unitOrthogonal();
  y.normalize();
  Eigen::Matrix3d R;
  R << y.cross(z_O), y, z_O;
  return R;
}

}  // namespace

std::vector<geometry::SurfaceSample> SelectPalmSites(
    const std::vector<geometry::SurfaceSample>& samples, const Eigen::Vector3d& plane_normal_O,
    const Eigen::Vector3d& centre_O, double plane_tolerance, int max_sites) {
  std::vector<geometry::SurfaceSample> eligible;
  for (const geometry::SurfaceSample& s : samples) {
    const double len = s.n_O.norm();
    if (len < kMinNormal) continue;
    if (std::abs(plane_normal_O.dot(s.n_O / len)) <= plane_tolerance) eligible.push_back(s);
  }
  std::vector<geometry::SurfaceSample> sites;
  if (eligible.empty() || max_sites <= 0) return sites;
  std::vector<double> distance(eligible.size());
  std::size_t first = 0;
  for (std::size_t i = 0; i < eligible.size(); ++i) {
    distance[i] = (eligible[i].p_OS - centre_O).squaredNorm();
    if (distance[i] < distance[first]) first = i;
  }
  std::fill(distance.begin(), distance.end(), std::numeric_limits<double>::infinity());
  std::size_t next = first;
  while (static_cast<int>(sites.size()) < max_sites) {
    sites.push_back(eligible[next]);
    distance[next] = -1.0;
    double farthest = 0.0;
    for (std::size_t i = 0; i < eligible.size(); ++i) {
      if (distance[i] < 0.0) continue;
      distance[i] = std::min(distance[i], (eligible[i].p_OS - eligible[next].p_OS).squaredNorm());
    }
    std::size_t pick = eligible.size();
    for (std::size_t i = 0; i < eligible.size(); ++i) {
      if (distance[i] > farthest) {
        farthest = distance[i];
        pick = i;
      }
    }
    if (pick == eligible.size()) break;  // every eligible sample chosen (or coincident)
    next = pick;
  }
  return sites;
}

std::optional<PalmPlacement> PlacePalm(const geometry::ObjectModel& object,
                                       const hand::BarrettHandModel& model,
                                       const geometry::SurfaceSample& site,
                                       const Eigen::Vector3d& y_hint_O,
                                       const PalmPlacementOptions& options) {
  if (site.n_O.norm() < kMinNormal) return std::nullopt;
  const Eigen::Vector3d n0 = site.n_O.normalized();
  // The triangle on the tangent plane, turned in kTriangleTurns steps of 30 deg (one vertex
  // toward F3 at the first), projected onto the surface; the turn whose normals agree best wins
  // (on a cylinder: a vertex along the axis).
  const Eigen::Matrix3d R0 = FrameFromZ(-n0, y_hint_O);
  const double circumradius = options.spacing_m / std::sqrt(3.0);
  const double cos_tolerance = std::cos(options.normal_tolerance_rad);
  PalmPlacement out;
  double best_worst_cos = -2.0;
  for (int turn = 0; turn < kTriangleTurns; ++turn) {
    PalmPlacement trial;
    double worst_cos = 1.0;
    for (int k = 0; k < 3 && worst_cos >= cos_tolerance; ++k) {
      const double a =
          std::numbers::pi / 2 + std::numbers::pi / 6 * turn + 2.0 * std::numbers::pi * k / 3.0;
      const Eigen::Vector3d q =
          site.p_OS + circumradius * (std::cos(a) * R0.col(0) + std::sin(a) * R0.col(1));
      const geometry::SurfaceQuery on = object.ClosestPoint(q);
      // A projection that jumped to another part of the surface does not count.
      if (on.n_O.norm() < kMinNormal || (on.p_OS - q).norm() > options.spacing_m) {
        worst_cos = -2.0;
        break;
      }
      trial.p_O[k] = on.p_OS;
      trial.n_O[k] = on.n_O.normalized();
      worst_cos = std::min(worst_cos, trial.n_O[k].dot(n0));
    }
    if (worst_cos >= cos_tolerance && worst_cos > best_worst_cos) {
      best_worst_cos = worst_cos;
      out = trial;
    }
  }
  if (best_worst_cos < cos_tolerance) return std::nullopt;
  // The palm plane pi_1 through the three points, its normal oriented out of the object.
  Eigen::Vector3d m = (out.p_O[1] - out.p_O[0]).cross(out.p_O[2] - out.p_O[0]);
  if (m.norm() < 1e-3 * options.spacing_m * options.spacing_m) return std::nullopt;
  m.normalize();
  if (m.dot(n0) < 0.0) m = -m;
  const Eigen::Vector3d centroid = (out.p_O[0] + out.p_O[1] + out.p_O[2]) / 3.0;
  const Eigen::Matrix3d R_OH = FrameFromZ(-m, y_hint_O);
  const double dw = model.kinematics().dw;
  out.X_OH.linear() = R_OH;
  out.X_OH.translation() = centroid + dw * m;  // the palm disk centre (0, 0, Dw) on the centroid

  // Out along m until the palm disk is outside (distances shrink with each round).
  const std::vector<Eigen::Vector3d> disk = PalmDiskPoints_H(model, kPalmRings, kPalmPointsPerRing);
  for (int round = 0; round < options.push_out_rounds; ++round) {
    double deepest = 0.0;
    for (const Eigen::Vector3d& p_H : disk) {
      deepest = std::min(deepest, object.SignedDistance(out.X_OH * p_H));
    }
    if (deepest >= 0.0) break;
    out.X_OH.translation() += -deepest * m;
  }
  out.gap_m = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double off = (out.X_OH.inverse() * out.p_O[k]).z() - dw;  // along +z_H into the object
    out.gap_m = std::max(out.gap_m, std::abs(off));
  }
  return out;
}

}  // namespace graspd::styles
