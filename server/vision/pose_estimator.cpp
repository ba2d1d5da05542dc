// graspd/server/vision/pose_estimator.cpp: refinement, coarse start and the frame checks.
#include "server/vision/pose_estimator.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "server/common/strings.h"
#include "server/geometry/mesh_simplify.h"
#include "server/geometry/sphere_directions.h"
#include "server/vision/detail/contour.h"
#include "server/vision/detail/contour_fit.h"
#include "server/vision/detail/contour_views.h"
#include "server/vision/detail/coverage.h"
#include "server/vision/detail/rasterizer.h"

namespace graspd::vision {
namespace {

constexpr double kRoiMargin_px = 4.0;
constexpr double kMinInViewFraction = 0.3;        // of contour samples, else kOutOfView
constexpr int kMinMatches = 12;                   // both cameras, for a 6-DoF fit
constexpr double kInlierHubers = 3.0;             // residuals within this many huber_px are inliers
constexpr int kExtremeDirections = 512;           // for the ROI's extreme vertices
constexpr int kMaxContourViewDirections = 20000;  // 1.5 degrees apart

// Result of one refinement.
struct Fit {
  Eigen::Isometry3d X_W_O = Eigen::Isometry3d::Identity();
  double rms_px = 0.0;
  double edge_fraction = 0.0;
  double in_view_fraction = 0.0;
  int matches = 0;
  int iterations = 0;
};

// The vertices farthest along each of `directions` spiral directions: nearly all corners of
// the convex hull, so their projections span the projected mesh's bounding box (to a small
// fraction of a pixel on a fine mesh) at a few hundred projections instead of a contour.
std::vector<Eigen::Vector3d> ExtremeVertices(const std::vector<Eigen::Vector3d>& vertices,
                                             int directions) {
  std::vector<std::size_t> chosen;
  for (int k = 0; k < directions && !vertices.empty(); ++k) {
    const Eigen::Vector3d d = geometry::FibonacciDirection(k, directions);
    std::size_t best = 0;
    double best_value = d.dot(vertices[0]);
    for (std::size_t i = 1; i < vertices.size(); ++i) {
      const double value = d.dot(vertices[i]);
      if (value > best_value) {
        best = i;
        best_value = value;
      }
    }
    chosen.push_back(best);
  }
  std::sort(chosen.begin(), chosen.end());
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i : chosen)
    out.push_back(vertices[i]);
  return out;
}

bool IsRigid(const Eigen::Isometry3d& X) {
  if (!X.matrix().allFinite()) return false;
  const Eigen::Matrix3d& R = X.linear();
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <
             kRotationTolerance * 100 &&
         std::abs(R.determinant() - 1.0) < kRotationTolerance * 100;
}

// RMS over the matches of how far the update from X_before to X_after moved each sample's
// projection along its contour normal (px): the part of a step the images can see. A turn
// about a weakly observed axis (the long axis of a near-symmetric bottle) may keep changing
// the pose by 1e-3 rad per iteration while the contour moves by hundredths of a pixel.
double ContourMotion(const std::vector<detail::FitView>& views,
                     const std::vector<std::vector<detail::EdgeMatch>>& matches,
                     const Eigen::Isometry3d& X_before, const Eigen::Isometry3d& X_after) {
  double sum2 = 0.0;
  int count = 0;
  for (std::size_t c = 0; c < views.size(); ++c) {
    const Eigen::Isometry3d X_C_before = views[c].X_C_W * X_before;
    const Eigen::Isometry3d X_C_after = views[c].X_C_W * X_after;
    for (const detail::EdgeMatch& m : matches[c]) {
      const auto u0 = views[c].camera->Project(X_C_before * m.p_O);
      const auto u1 = views[c].camera->Project(X_C_after * m.p_O);
      if (!u0 || !u1) continue;
      const double d = m.n.dot(*u1 - *u0);
      sum2 += d * d;
      ++count;
    }
  }
  return count > 0 ? std::sqrt(sum2 / count) : 0.0;
}

}  // namespace

std::string_view PoseStatusName(PoseStatus status) {
  switch (status) {
    case PoseStatus::kOk:
      return "ok";
    case PoseStatus::kNoObjectFound:
      return "no object found";
    case PoseStatus::kDidNotConverge:
      return "did not converge";
    case PoseStatus::kOutOfView:
      return "out of view";
    case PoseStatus::kInvalidInput:
      return "invalid input";
  }
  return "unknown";
}

absl::Status ValidatePoseEstimatorOptions(const PoseEstimatorOptions& o) {
  if (absl::Status s = ValidateSegmentationOptions(o.segmentation); !s.ok()) return s;
  const auto positive = [](double value, std::string_view name) -> absl::Status {
    if (!std::isfinite(value) || !(value > 0.0)) {
      return absl::InvalidArgumentError(
          Cat("pose estimator option ", name, " = ", value, ": must be a positive finite number"));
    }
    return absl::OkStatus();
  };
  const auto at_least = [](int value, int minimum, std::string_view name) -> absl::Status {
    if (value < minimum) {
      return absl::InvalidArgumentError(
          Cat("pose estimator option ", name, " = ", value, ": must be at least ", minimum));
    }
    return absl::OkStatus();
  };
  for (const auto& [value, name] : {std::pair{o.contour_spacing_px, "contour_spacing_px"},
                                    {o.search_range_px, "search_range_px"},
                                    {o.min_search_range_px, "min_search_range_px"},
                                    {o.huber_px, "huber_px"},
                                    {o.convergence_m, "convergence_m"},
                                    {o.convergence_rad, "convergence_rad"},
                                    {o.convergence_px, "convergence_px"},
                                    {o.max_ok_residual_px, "max_ok_residual_px"},
                                    {o.confidence_scale_px, "confidence_scale_px"}}) {
    if (absl::Status s = positive(value, name); !s.ok()) return s;
  }
  if (o.min_search_range_px > o.search_range_px) {
    return absl::InvalidArgumentError(
        Cat("pose estimator option min_search_range_px = ", o.min_search_range_px,
            ": must not exceed search_range_px = ", o.search_range_px));
  }
  if (!(o.min_edge_fraction >= 0.0 && o.min_edge_fraction <= 1.0)) {
    return absl::InvalidArgumentError(Cat(
        "pose estimator option min_edge_fraction = ", o.min_edge_fraction, ": must be in [0, 1]"));
  }
  for (const auto& [value, minimum, name] :
       {std::tuple{o.max_mesh_triangles, 4, "max_mesh_triangles"},
        {o.max_contour_points, 8, "max_contour_points"},
        {o.contour_view_directions, 0, "contour_view_directions"},
        {o.max_outer_iterations, 1, "max_outer_iterations"},
        {o.max_solver_iterations, 1, "max_solver_iterations"},
        {o.coarse_axis_directions, 1, "coarse_axis_directions"},
        {o.coarse_turns, 1, "coarse_turns"},
        {o.coarse_refined, 1, "coarse_refined"},
        {o.coarse_downsample, 1, "coarse_downsample"},
        {o.min_object_pixels, 1, "min_object_pixels"}}) {
    if (absl::Status s = at_least(value, minimum, name); !s.ok()) return s;
  }
  if (o.contour_view_directions > kMaxContourViewDirections) {
    return absl::InvalidArgumentError(
        Cat("pose estimator option contour_view_directions = ", o.contour_view_directions,
            ": must be at most ", kMaxContourViewDirections));
  }
  return absl::OkStatus();
}

struct StereoPoseEstimator::Impl {
  StereoCalibration calibration;
  PoseEstimatorOptions options;
  std::shared_ptr<const geometry::ObjectModel> model;
  ObjectSymmetry symmetry = ObjectSymmetry::kNone;
  detail::ContourMesh contour_mesh;
  std::vector<Eigen::Vector3d> extreme_vertices_O;     // of contour_mesh, for the ROI
  geometry::TriangleMesh coarse_mesh;                  // for the overlap scores of the coarse start
  Eigen::Vector3d centre_O = Eigen::Vector3d::Zero();  // bounding-box centre
  double radius_m = 0.0;                               // bounding sphere about centre_O
  std::unique_ptr<detail::ContourViews> contour_views;  // null: exact contours throughout

  Impl(const StereoCalibration& c, std::shared_ptr<const geometry::ObjectModel> m,
       const PoseEstimatorOptions& o, geometry::TriangleMesh tracking_mesh)
      : calibration(c), options(o), model(std::move(m)), contour_mesh(std::move(tracking_mesh)) {
    symmetry = o.symmetry.value_or(SymmetryOf(*model));
    coarse_mesh = model->planning_mesh();
    const geometry::Aabb& box = model->bounding_box();
    centre_O = 0.5 * (box.min_O + box.max_O);
    for (const Eigen::Vector3d& v : contour_mesh.mesh.vertices) {
      radius_m = std::max(radius_m, (v - centre_O).norm());
    }
    extreme_vertices_O = ExtremeVertices(contour_mesh.mesh.vertices, kExtremeDirections);
    if (o.contour_view_directions > 0) {
      contour_views = std::make_unique<detail::ContourViews>(
          contour_mesh, centre_O, radius_m, o.contour_view_directions, o.max_contour_points);
    }
  }

  // The frame's checks; on success fills the views' cameras and X_C_W.
  absl::Status CheckFrame(const StereoFrame& frame, const StereoCalibration& calib) const;
  // Coverage of each view inside the rectangle where the model at X_W_O (and the search
  // around it) can reach, or everywhere when X_W_O is null.
  void ComputeViews(const StereoFrame& frame, const Eigen::Isometry3d* X_W_O,
                    std::vector<detail::FitView>& views) const;
  // Steps 1-3 from X0 until converged.
  Fit Refine(const Eigen::Isometry3d& X0, const std::vector<detail::FitView>& views,
             double first_range_px, int max_outer) const;
  // Residuals at X with the final search range: rms, edge and in-view fractions.
  // `trackers`: one per view, the full scans' state of the refinement that ended at X.
  void Measure(const Eigen::Isometry3d& X, const std::vector<detail::FitView>& views,
               std::vector<detail::SilhouetteTracker>& trackers, Fit& fit) const;
  PoseEstimate Finish(const Fit& fit, bool coarse) const;
  PoseEstimate CoarseStart(const StereoFrame& frame, std::vector<detail::FitView>& views) const;
};

absl::Status StereoPoseEstimator::Impl::CheckFrame(const StereoFrame& frame,
                                                   const StereoCalibration& calib) const {
  for (const auto& [image, side] : {std::pair{&frame.left, "left"}, {&frame.right, "right"}}) {
    if (absl::Status s = ValidateImage(*image, Cat(side, " image")); !s.ok()) return s;
    if (image->width != calib.image_width() || image->height != calib.image_height()) {
      return absl::InvalidArgumentError(Cat(side, " image size ", image->width, "x", image->height,
                                            ": must match the calibration's ", calib.image_width(),
                                            "x", calib.image_height()));
    }
    if (frame.are_masks && image->channels != 1) {
      return absl::InvalidArgumentError(
          Cat(side, " mask channels = ", image->channels, ": a mask must have 1 channel"));
    }
  }
  return absl::OkStatus();
}

void StereoPoseEstimator::Impl::ComputeViews(const StereoFrame& frame,
                                             const Eigen::Isometry3d* X_W_O,
                                             std::vector<detail::FitView>& views) const {
  SegmentationOptions segmentation = options.segmentation;
  if (frame.are_masks) segmentation.mode = SegmentationMode::kMask;
  const Image* images[2] = {&frame.left, &frame.right};
  for (std::size_t c = 0; c < 2; ++c) {
    detail::FitView& view = views[c];
    detail::PixelRect rect{0, 0, view.camera->width, view.camera->height};
    if (X_W_O != nullptr) {
      // The box of the model's projection at the prior (its extreme vertices' projections),
      // widened by the search range: every sample the edge search can read lies inside.
      const Eigen::Isometry3d X_C_O = view.X_C_W * *X_W_O;
      double u0 = 1e300, v0 = 1e300, u1 = -1e300, v1 = -1e300;
      for (const Eigen::Vector3d& p_O : extreme_vertices_O) {
        const auto u = view.camera->Project(X_C_O * p_O);
        if (!u) continue;
        u0 = std::min(u0, u->x());
        v0 = std::min(v0, u->y());
        u1 = std::max(u1, u->x());
        v1 = std::max(v1, u->y());
      }
      if (u0 <= u1) {
        const double margin = options.search_range_px + kRoiMargin_px;
        // Clamped before the cast: a vertex near the camera plane projects arbitrarily far.
        const auto pixel = [](double x) { return std::clamp(x, -1e6, 1e6); };
        const int x0 = static_cast<int>(std::floor(pixel(u0 - margin)));
        const int y0 = static_cast<int>(std::floor(pixel(v0 - margin)));
        rect = {x0, y0, static_cast<int>(std::ceil(pixel(u1 + margin))) - x0 + 1,
                static_cast<int>(std::ceil(pixel(v1 + margin))) - y0 + 1};
      }
    }
    detail::ComputeCoverage(*images[c], segmentation, rect, view.coverage);
  }
}

void StereoPoseEstimator::Impl::Measure(const Eigen::Isometry3d& X,
                                        const std::vector<detail::FitView>& views,
                                        std::vector<detail::SilhouetteTracker>& trackers,
                                        Fit& fit) const {
  int samples = 0, in_view = 0, found = 0, inliers = 0;
  double sum2 = 0.0;
  std::vector<detail::ContourSample> contour;
  const double inlier_px = kInlierHubers * options.huber_px;
  for (std::size_t c = 0; c < views.size(); ++c) {
    const detail::FitView& view = views[c];
    if (contour_views != nullptr) {
      contour_views->Sample(*view.camera, view.X_C_W * X, options.contour_spacing_px, contour);
    } else {
      detail::ExtractContour(contour_mesh, *view.camera, view.X_C_W * X, options.contour_spacing_px,
                             options.max_contour_points, contour, nullptr, &trackers[c]);
      if (!contour_mesh.convex)
        detail::KeepOuterContour(contour_mesh, *view.camera, view.X_C_W * X, contour);
    }
    samples += static_cast<int>(contour.size());
    for (const detail::ContourSample& s : contour) {
      if (!view.camera->Contains(s.u)) continue;
      ++in_view;
      double d = 0.0;
      if (!detail::FindEdge(view.coverage, s.u, s.n, options.min_search_range_px, d)) continue;
      ++found;
      if (std::abs(d) <= inlier_px) {
        ++inliers;
        sum2 += d * d;
      }
    }
  }
  fit.in_view_fraction = samples > 0 ? static_cast<double>(in_view) / samples : 0.0;
  fit.edge_fraction = in_view > 0 ? static_cast<double>(inliers) / in_view : 0.0;
  fit.rms_px = inliers > 0 ? std::sqrt(sum2 / inliers) : 0.0;
  fit.matches = found;
}

Fit StereoPoseEstimator::Impl::Refine(const Eigen::Isometry3d& X0,
                                      const std::vector<detail::FitView>& views,
                                      double first_range_px, int max_outer) const {
  Fit fit;
  Eigen::Isometry3d X = X0;
  double range = first_range_px;
  std::vector<detail::ContourSample> contour;
  std::vector<std::vector<detail::EdgeMatch>> matches(views.size());
  // Exact contours (no view model) of non-convex meshes: the outer-boundary test and the full
  // face scan run every kOuterTestPeriod iterations; in between only edges near the last
  // outer contour are tested.
  constexpr int kOuterTestPeriod = 3;
  constexpr int kNeighbourRings = 2;
  const bool exact_outer_tests = contour_views == nullptr && !contour_mesh.convex;
  std::vector<std::vector<int>> near_outer(views.size());  // edges, per view
  std::vector<detail::SilhouetteTracker> trackers(views.size());
  bool force_outer_test = false;  // convergence counts only after a full outer test
  int iteration = 0;
  for (; iteration < max_outer; ++iteration) {
    int total = 0;
    double sum2 = 0.0;
    const bool test_outer = exact_outer_tests && (iteration % kOuterTestPeriod == 0 ||
                                                  force_outer_test || iteration + 1 == max_outer);
    for (std::size_t c = 0; c < views.size(); ++c) {
      const detail::FitView& view = views[c];
      matches[c].clear();
      if (contour_views != nullptr) {
        contour_views->Sample(*view.camera, view.X_C_W * X, options.contour_spacing_px, contour);
      } else {
        detail::ExtractContour(contour_mesh, *view.camera, view.X_C_W * X,
                               options.contour_spacing_px, options.max_contour_points, contour,
                               exact_outer_tests && !test_outer ? &near_outer[c] : nullptr,
                               &trackers[c]);
      }
      if (test_outer) {
        detail::KeepOuterContour(contour_mesh, *view.camera, view.X_C_W * X, contour);
        // Only an iteration without the test reads the neighbourhood (a forced test merely
        // leaves it unread).
        const int next = iteration + 1;
        if (next % kOuterTestPeriod != 0 && next + 1 < max_outer)
          detail::ContourNeighbourhood(contour_mesh, contour, kNeighbourRings, near_outer[c]);
      }
      for (const detail::ContourSample& s : contour) {
        double d = 0.0;
        if (!detail::FindEdge(view.coverage, s.u, s.n, range, d)) continue;
        // Huber's IRLS weight for the residual -d of this sample at the current pose.
        const double a = std::abs(d);
        const double weight = a <= options.huber_px ? 1.0 : options.huber_px / a;
        matches[c].push_back({s.p_O, s.n, s.u + d * s.n, weight});
        sum2 += d * d;
      }
      total += static_cast<int>(matches[c].size());
    }
    if (total < kMinMatches) break;
    double step_m = 0.0, step_rad = 0.0;
    const Eigen::Isometry3d X_before = X;
    X = detail::SolvePose(X, views, matches, symmetry, options.max_solver_iterations, step_m,
                          step_rad);
    const double moved_px = ContourMotion(views, matches, X_before, X);
    const double rms = std::sqrt(sum2 / total);
    range = std::max(options.min_search_range_px,
                     std::min(0.5 * range, 3.0 * rms + options.min_search_range_px));
    const bool tested = !exact_outer_tests || iteration % kOuterTestPeriod == 0 || force_outer_test;
    force_outer_test = false;
    if ((step_m < options.convergence_m && step_rad < options.convergence_rad) ||
        moved_px < options.convergence_px) {
      if (!tested) {
        force_outer_test = true;
        continue;
      }
      ++iteration;
      break;
    }
  }
  fit.X_W_O = X;
  fit.iterations = iteration;
  Measure(X, views, trackers, fit);
  return fit;
}

PoseEstimate StereoPoseEstimator::Impl::Finish(const Fit& fit, bool coarse) const {
  PoseEstimate out;
  out.X_W_O = fit.X_W_O;
  out.residual_px = fit.rms_px;
  out.iterations = fit.iterations;
  out.contour_points = fit.matches;
  out.coarse_start = coarse;
  out.confidence = std::clamp(
      fit.edge_fraction * std::exp(-std::pow(fit.rms_px / options.confidence_scale_px, 2)), 0.0,
      1.0);
  if (fit.in_view_fraction < kMinInViewFraction) {
    out.status = PoseStatus::kOutOfView;
    out.message = Cat("only ", fit.in_view_fraction * 100.0,
                      "% of the model's contour lies in the images at the fitted pose");
  } else if (fit.edge_fraction < options.min_edge_fraction ||
             fit.rms_px > options.max_ok_residual_px) {
    out.status = PoseStatus::kDidNotConverge;
    out.message = Cat("fit ended with residual ", fit.rms_px, " px (max_ok_residual_px ",
                      options.max_ok_residual_px, ") and ", fit.edge_fraction * 100.0,
                      "% of contour samples on an edge (min_edge_fraction ",
                      options.min_edge_fraction * 100.0, "%)");
  } else {
    out.status = PoseStatus::kOk;
  }
  return out;
}

namespace {

// The largest blob of coverage >= 1/2: its pixel count and centroid.
struct Blob {
  int area = 0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  cv::Mat mask;  // 8-bit, 255 on the blob
};

Blob LargestBlob(const detail::CoverageMap& coverage) {
  cv::Mat binary(coverage.height, coverage.width, CV_8U);
  for (int y = 0; y < coverage.height; ++y) {
    for (int x = 0; x < coverage.width; ++x) {
      binary.at<std::uint8_t>(y, x) = coverage.at(x, y) >= 0.5f ? 255 : 0;
    }
  }
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(binary, labels, stats, centroids, 8, CV_32S);
  Blob blob;
  int best = 0;
  for (int k = 1; k < count; ++k) {
    if (stats.at<int>(k, cv::CC_STAT_AREA) > blob.area) {
      blob.area = stats.at<int>(k, cv::CC_STAT_AREA);
      blob.centroid = Eigen::Vector2d(centroids.at<double>(k, 0), centroids.at<double>(k, 1));
      best = k;
    }
  }
  if (best > 0) blob.mask = (labels == best);
  return blob;
}

// Rotations that put O's z axis along a spiral of directions, times turns about it.
std::vector<Eigen::Matrix3d> OrientationHypotheses(ObjectSymmetry symmetry, int directions,
                                                   int turns) {
  std::vector<Eigen::Matrix3d> out;
  if (symmetry == ObjectSymmetry::kSpherical) return {Eigen::Matrix3d::Identity()};
  // Without turns to try, an axially symmetric object affords a denser spiral of axes.
  const int n_turns = symmetry == ObjectSymmetry::kAxialZ ? 1 : turns;
  if (symmetry == ObjectSymmetry::kAxialZ) directions *= turns;
  for (int k = 0; k < directions; ++k) {
    const Eigen::Vector3d axis = geometry::FibonacciDirection(k, directions);
    const Eigen::Matrix3d R0 =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
    for (int t = 0; t < n_turns; ++t) {
      out.push_back(
          R0 *
          Eigen::AngleAxisd(2.0 * M_PI * t / n_turns, Eigen::Vector3d::UnitZ()).toRotationMatrix());
    }
  }
  return out;
}

}  // namespace

PoseEstimate StereoPoseEstimator::Impl::CoarseStart(const StereoFrame& frame,
                                                    std::vector<detail::FitView>& views) const {
  ComputeViews(frame, nullptr, views);
  PoseEstimate out;
  out.coarse_start = true;
  Blob blobs[2];
  for (std::size_t c = 0; c < 2; ++c) {
    blobs[c] = LargestBlob(views[c].coverage);
    if (blobs[c].area < options.min_object_pixels) {
      out.status = PoseStatus::kNoObjectFound;
      out.message =
          Cat(c == 0 ? "left" : "right", " image: the largest object blob has ", blobs[c].area,
              " pixels, fewer than min_object_pixels = ", options.min_object_pixels);
      return out;
    }
  }
  // Triangulate the two centroids (midpoint of the closest points of the rays, in W).
  const Eigen::Isometry3d X_W_C[2] = {views[0].X_C_W.inverse(), views[1].X_C_W.inverse()};
  Eigen::Vector3d origin[2], direction[2];
  for (std::size_t c = 0; c < 2; ++c) {
    const Eigen::Vector2d xy = views[c].camera->UndistortPixel(blobs[c].centroid);
    origin[c] = X_W_C[c].translation();
    direction[c] = (X_W_C[c].linear() * Eigen::Vector3d(xy.x(), xy.y(), 1.0)).normalized();
  }
  Eigen::Matrix2d A;
  A << direction[0].dot(direction[0]), -direction[0].dot(direction[1]),
      direction[0].dot(direction[1]), -direction[1].dot(direction[1]);
  const Eigen::Vector3d w = origin[1] - origin[0];
  const Eigen::Vector2d b(direction[0].dot(w), direction[1].dot(w));
  const Eigen::Vector2d depth = A.colPivHouseholderQr().solve(b);
  if (!depth.allFinite() || depth.x() <= 0.0 || depth.y() <= 0.0) {
    out.status = PoseStatus::kNoObjectFound;
    out.message = "the object blobs of the two images do not triangulate in front of the cameras";
    return out;
  }
  const Eigen::Vector3d p_W =
      0.5 * (origin[0] + depth.x() * direction[0] + origin[1] + depth.y() * direction[1]);

  // Score each orientation by the overlap of the projected model with both masks at low
  // resolution.
  const int ds = options.coarse_downsample;
  cv::Mat observed[2];
  for (std::size_t c = 0; c < 2; ++c) {
    cv::Mat small;
    cv::resize(blobs[c].mask, small, cv::Size(), 1.0 / ds, 1.0 / ds, cv::INTER_AREA);
    observed[c] = small >= 128;
  }
  const std::vector<Eigen::Matrix3d> hypotheses =
      OrientationHypotheses(symmetry, options.coarse_axis_directions, options.coarse_turns);
  std::vector<std::pair<double, std::size_t>> scores;
  detail::LabelGrid grid;
  std::vector<Eigen::Vector3d> vertices_C(coarse_mesh.vertices.size());
  for (std::size_t h = 0; h < hypotheses.size(); ++h) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = hypotheses[h];
    X.translation() = p_W - hypotheses[h] * centre_O;
    double score = 0.0;
    for (std::size_t c = 0; c < 2; ++c) {
      const Eigen::Isometry3d X_C_O = views[c].X_C_W * X;
      for (std::size_t i = 0; i < vertices_C.size(); ++i)
        vertices_C[i] = X_C_O * coarse_mesh.vertices[i];
      grid.Reset(observed[c].cols, observed[c].rows);
      // Pixel u of the full image maps to (u + 0.5) / ds - 0.5 of the small one.
      detail::RasterizeMesh(coarse_mesh, vertices_C, *views[c].camera,
                            {1.0 / ds, Eigen::Vector2d::Constant(0.5 / ds - 0.5)}, 1, grid);
      int both = 0, either = 0;
      for (int y = 0; y < grid.height; ++y) {
        const std::uint8_t* row = observed[c].ptr<std::uint8_t>(y);
        for (int x = 0; x < grid.width; ++x) {
          const bool drawn = grid.label[static_cast<std::size_t>(y * grid.width + x)] != 0;
          const bool seen = row[x] != 0;
          both += drawn && seen;
          either += drawn || seen;
        }
      }
      score += either > 0 ? static_cast<double>(both) / either : 0.0;
    }
    scores.push_back({score, h});
  }
  const std::size_t keep =
      std::min(scores.size(), static_cast<std::size_t>(options.coarse_refined));
  std::partial_sort(scores.begin(), scores.begin() + static_cast<std::ptrdiff_t>(keep),
                    scores.end(),
                    [](const auto& lhs, const auto& rhs) { return lhs.first > rhs.first; });
  PoseEstimate best;
  double best_key = -1.0;
  for (std::size_t k = 0; k < keep; ++k) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = hypotheses[scores[k].second];
    X.translation() = p_W - X.linear() * centre_O;
    const Fit fit = Refine(X, views, options.search_range_px, 3 * options.max_outer_iterations);
    PoseEstimate estimate = Finish(fit, /*coarse=*/true);
    const double key = estimate.confidence + (estimate.ok() ? 1.0 : 0.0);
    if (key > best_key) {
      best_key = key;
      best = estimate;
    }
  }
  // Polish the winner with the tracking settings (a short search range, fresh contours).
  const Fit polished = Refine(best.X_W_O, views, 2.0 * options.min_search_range_px,
                              3 * options.max_outer_iterations);
  PoseEstimate final_estimate = Finish(polished, /*coarse=*/true);
  if (final_estimate.ok() || !best.ok()) return final_estimate;
  return best;
}

absl::StatusOr<std::unique_ptr<StereoPoseEstimator>> StereoPoseEstimator::Create(
    const StereoCalibration& calibration, std::shared_ptr<const geometry::ObjectModel> model,
    const PoseEstimatorOptions& options) {
  if (absl::Status s = ValidateStereoCalibration(calibration); !s.ok()) return s;
  if (absl::Status s = ValidatePoseEstimatorOptions(options); !s.ok()) return s;
  if (model == nullptr) return absl::InvalidArgumentError("pose estimator model: must not be null");
  // Track the full surface when it is small enough; else its finest clustering within the
  // budget (the planning mesh is usually coarser, and clustering shrinks a surface by up to
  // a cell, which biases the depth).
  const auto budget = static_cast<std::size_t>(options.max_mesh_triangles);
  geometry::TriangleMesh mesh =
      model->surface_mesh().triangle_count() <= budget
          ? model->surface_mesh()
          : geometry::SimplifyToTriangleBudget(model->surface_mesh(), budget).mesh;
  auto impl = std::make_unique<const Impl>(calibration, std::move(model), options, std::move(mesh));
  return std::unique_ptr<StereoPoseEstimator>(new StereoPoseEstimator(std::move(impl)));
}

StereoPoseEstimator::StereoPoseEstimator(std::unique_ptr<const Impl> impl)
    : impl_(std::move(impl)) {}
StereoPoseEstimator::~StereoPoseEstimator() = default;

const StereoCalibration& StereoPoseEstimator::calibration() const {
  return impl_->calibration;
}
const PoseEstimatorOptions& StereoPoseEstimator::options() const {
  return impl_->options;
}
ObjectSymmetry StereoPoseEstimator::symmetry() const {
  return impl_->symmetry;
}

PoseEstimate StereoPoseEstimator::Estimate(
    const StereoFrame& frame, const std::optional<Eigen::Isometry3d>& prior_X_W_O) const {
  PoseEstimate out;
  try {
    const StereoCalibration* calibration = &impl_->calibration;
    if (frame.calibration) {
      if (absl::Status s = ValidateStereoCalibration(*frame.calibration); !s.ok()) {
        out.message = Cat("frame ", s.message());
        return out;
      }
      calibration = &*frame.calibration;
    }
    if (absl::Status s = impl_->CheckFrame(frame, *calibration); !s.ok()) {
      out.message = std::string(s.message());
      return out;
    }
    // Reused by the thread's next frame: the coverage maps are image-sized, and allocating
    // them afresh costs a page fault per 4 KiB every frame. Every field is set again below.
    thread_local std::vector<detail::FitView> views(2);
    views[0].camera = &calibration->left;
    views[0].X_C_W = calibration->X_W_Cl.inverse();
    views[1].camera = &calibration->right;
    views[1].X_C_W = calibration->X_W_Cr().inverse();
    if (!prior_X_W_O) return impl_->CoarseStart(frame, views);
    if (!IsRigid(*prior_X_W_O)) {
      out.message = "prior X_W_O: must be a finite rigid transform (orthonormal rotation)";
      return out;
    }
    // A prior whose bounding sphere misses an image cannot be refined from.
    for (const detail::FitView& view : views) {
      const Eigen::Vector3d p_C = view.X_C_W * (*prior_X_W_O * impl_->centre_O);
      const auto u = view.camera->Project(p_C);
      const double r_px = p_C.z() > 0.0 ? view.camera->fx() * impl_->radius_m / p_C.z() : 0.0;
      if (!u || u->x() < -r_px || u->y() < -r_px || u->x() > view.camera->width + r_px ||
          u->y() > view.camera->height + r_px) {
        out.status = PoseStatus::kOutOfView;
        out.X_W_O = *prior_X_W_O;
        out.message = Cat("the object at the prior pose is outside the ",
                          view.camera == &calibration->left ? "left" : "right", " image");
        return out;
      }
    }
    impl_->ComputeViews(frame, &*prior_X_W_O, views);
    const Fit fit = impl_->Refine(*prior_X_W_O, views, impl_->options.search_range_px,
                                  impl_->options.max_outer_iterations);
    return impl_->Finish(fit, /*coarse=*/false);
  } catch (const std::exception& e) {
    // Nothing above should throw; if OpenCV or Ceres does, the frame fails, not the caller.
    out.status = PoseStatus::kInvalidInput;
    out.message = Cat("pose estimation failed: ", e.what());
    return out;
  }
}

PoseEstimate StereoPoseEstimator::Track(const StereoFrame& frame) {
  PoseEstimate estimate = Estimate(frame, tracked_X_W_O_);
  if (estimate.ok()) {
    tracked_X_W_O_ = estimate.X_W_O;
  } else {
    tracked_X_W_O_.reset();
  }
  return estimate;
}

}  // namespace graspd::vision
