// graspd/server/vision/detail/contour_views.cpp
#include "server/vision/detail/contour_views.h"

#include <algorithm>
#include <cmath>

#include "server/geometry/sphere_directions.h"

namespace graspd::vision::detail {
namespace {

constexpr double kViewFocal_px = 1000.0;
constexpr double kMinViewDistance_m = 0.6;
constexpr double kViewDistanceRadii = 4.0;
// Extract this many times the kept points: the outer test drops the folds and hidden edges of
// a non-convex mesh, and thinning what is left spreads the kept points evenly.
constexpr int kOversampling = 4;
// Offset along the stored normal whose projection gives a camera's image normal (m): small
// against any camera distance, large against rounding.
constexpr double kNormalProbe_m = 1e-4;
// NearestDirection's band is this much wider than the best angle (rad): acos near 1 loses
// about sqrt(machine epsilon) of its argument's precision.
constexpr double kBandRounding = 1e-6;

}  // namespace

ContourViews::ContourViews(const ContourMesh& mesh, const Eigen::Vector3d& centre_O,
                           double radius_m, int directions, int points_per_view)
    : mesh_(mesh),
      centre_O_(centre_O),
      radius_m_(radius_m),
      distance_m_(std::max(kMinViewDistance_m, kViewDistanceRadii * radius_m)),
      points_per_view_(std::max(1, points_per_view)),
      built_(std::make_unique<std::once_flag[]>(static_cast<std::size_t>(std::max(1, directions)))),
      views_(static_cast<std::size_t>(std::max(1, directions))) {
  const int n = std::max(1, directions);
  for (int k = 0; k < n; ++k)
    directions_.push_back(geometry::FibonacciDirection(k, n));
}

ContourViews::~ContourViews() = default;

int ContourViews::NearestDirection(const Eigen::Vector3d& d_O) const {
  // The stored directions are a Fibonacci spiral (sphere_directions.h): z_k = 1 - (2k + 1) / n
  // falls with k. Since z is the cosine of the polar angle, two directions an angle a apart
  // differ in z by at most a, so once the nearest so far lies at angle a, only the directions
  // with |z_k - z| <= a can beat it. The search starts at the index whose z is nearest and
  // walks both ways until that band is left: about n a of the n directions (a ~ 1.8 degrees
  // for 4000: ~130 instead of all 4000, which a full scan per contour sample read).
  const int n = static_cast<int>(directions_.size());
  const double z = std::clamp(d_O.z(), -1.0, 1.0);
  const double k_of_z = std::round(((1.0 - z) * n - 1.0) / 2.0);
  const int start = static_cast<int>(std::clamp(k_of_z, 0.0, static_cast<double>(n - 1)));
  int best = start;
  double best_dot = directions_[static_cast<std::size_t>(start)].dot(d_O);
  // The band's half-width: the best angle so far, widened against acos's rounding.
  const auto reach = [&] { return std::acos(std::clamp(best_dot, -1.0, 1.0)) + kBandRounding; };
  double band = reach();
  for (const int step : {-1, 1}) {
    for (int k = start + step; k >= 0 && k < n; k += step) {
      const Eigen::Vector3d& d = directions_[static_cast<std::size_t>(k)];
      if (std::abs(d.z() - z) > band) break;  // z only moves further away on this side
      const double dot = d.dot(d_O);
      if (dot > best_dot || (dot == best_dot && k < best)) {  // ties: the lowest index
        best_dot = dot;
        best = k;
        band = reach();
      }
    }
  }
  return best;
}

CameraIntrinsics ContourViews::ViewCamera() const {
  // The principal point puts the whole bounding sphere's image at positive pixels.
  const double half_px =
      kViewFocal_px * radius_m_ /
          std::sqrt(std::max(1e-12, distance_m_ * distance_m_ - radius_m_ * radius_m_)) +
      16.0;
  CameraIntrinsics camera;
  camera.K << kViewFocal_px, 0.0, half_px, 0.0, kViewFocal_px, half_px, 0.0, 0.0, 1.0;
  camera.width = camera.height = static_cast<int>(std::ceil(2.0 * half_px));
  return camera;
}

Eigen::Isometry3d ContourViews::ViewPose(int view) const {
  const Eigen::Vector3d& d = directions_[static_cast<std::size_t>(view)];
  const Eigen::Vector3d z = -d;  // the optical axis looks at the centre
  const Eigen::Vector3d helper =
      std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = helper.cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d X_O_C = Eigen::Isometry3d::Identity();
  X_O_C.linear().col(0) = x;
  X_O_C.linear().col(1) = y;
  X_O_C.linear().col(2) = z;
  X_O_C.translation() = centre_O_ + distance_m_ * d;
  return X_O_C.inverse();
}

void ContourViews::Build(int view, View& out) const {
  const CameraIntrinsics camera = ViewCamera();
  const Eigen::Isometry3d X_C_O = ViewPose(view);
  std::vector<ContourSample> samples;
  SilhouetteTracker tracker;  // a fresh full scan
  double spacing_px = 0.0;
  ExtractContour(mesh_, camera, X_C_O, /*spacing_px=*/1.0, kOversampling * points_per_view_,
                 samples, nullptr, &tracker, &spacing_px);
  if (!mesh_.convex) KeepOuterContour(mesh_, camera, X_C_O, samples);
  const std::size_t count = samples.size();
  const std::size_t kept = std::min(count, static_cast<std::size_t>(points_per_view_));
  const Eigen::Matrix3d R_O_C = X_C_O.linear().transpose();
  // Thinning by count / kept widens the extraction's even spacing by that factor.
  if (kept > 0) {
    out.spacing_m = spacing_px * (static_cast<double>(count) / static_cast<double>(kept)) *
                    distance_m_ / kViewFocal_px;
  }
  for (std::size_t k = 0; k < kept; ++k) {
    const ContourSample& s = samples[k * count / kept];
    out.p_O.push_back(s.p_O.cast<float>());
    out.normal_O.push_back((R_O_C * Eigen::Vector3d(s.n.x(), s.n.y(), 0.0)).cast<float>());
    out.edge.push_back(s.edge);
  }
}

const ContourViews::View& ContourViews::Get(int view) const {
  const auto i = static_cast<std::size_t>(view);
  std::call_once(built_[i], [&] { Build(view, views_[i]); });
  return views_[i];
}

void ContourViews::Sample(const CameraIntrinsics& camera, const Eigen::Isometry3d& X_C_O,
                          double spacing_px, std::vector<ContourSample>& out) const {
  out.clear();
  const Eigen::Vector3d c_O = X_C_O.inverse().translation();
  const Eigen::Vector3d to_camera = c_O - centre_O_;
  const double norm = to_camera.norm();
  if (!(norm > 0.0)) return;
  const View& view = Get(NearestDirection(to_camera / norm));
  const double depth_m = (X_C_O * centre_O_).z();
  const double here_px =
      depth_m > 0.0 ? view.spacing_m * std::max(camera.fx(), camera.fy()) / depth_m : 0.0;
  const std::size_t stride =
      here_px > 0.0 ? static_cast<std::size_t>(std::max(1.0, std::round(spacing_px / here_px))) : 1;
  for (std::size_t k = 0; k < view.p_O.size(); k += stride) {
    const Eigen::Vector3d p_O = view.p_O[k].cast<double>();
    const auto u = camera.Project(X_C_O * p_O);
    const auto probe =
        camera.Project(X_C_O * (p_O + kNormalProbe_m * view.normal_O[k].cast<double>()));
    if (!u || !probe) continue;
    const Eigen::Vector2d d = *probe - *u;
    const double length = d.norm();
    if (!(length > 0.0)) continue;  // the normal points along the ray: no image direction
    out.push_back({view.edge[k], p_O, *u, d / length});
  }
}

}  // namespace graspd::vision::detail
