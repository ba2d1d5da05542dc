// graspd/server/vision/pose_estimator.h: model-based 6-DoF pose of a known object from a
// stereo pair (paper sec. 6), with tracking from the last pose and a coarse start without one.
//
// Method. The object model is projected into both cameras and moved until its silhouette
// matches the segmented images (segmentation.h):
//  1. Contour of the model: with the pose X_W_O, the model's tracking mesh (surface_mesh(),
//     or its vertex clustering within max_mesh_triangles) is projected into each camera; its
//     silhouette edges (one face toward the camera, one away) that lie on the outer boundary
//     of the projected model are sampled every contour_spacing_px, each sample a 3-D point
//     p_O on the model with the 2-D outward normal n of the projected contour.
//  2. Edges in the image: from each projected sample u, a 1-D search along n in the soft mask
//     for the nearest crossing of coverage 1/2 from object to background (bilinear samples,
//     linear interpolation between them): the sub-pixel edge point e, within search_range_px.
//  3. Fit: Ceres (Levenberg-Marquardt) minimises sum_i w_i (n_i . (pi_c(X_Cc_W X_W_O(delta)
//     p_O,i) - e_i))^2 over both cameras, w_i Huber's weight (scale huber_px) of the sample's
//     residual when its edge was found (iteratively reweighted across outer iterations), the
//     pose perturbed as X_W_O(delta) = X_W_O * exp(delta), delta = (omega_O, v_O) in O; for
//     ObjectSymmetry::kAxialZ omega_z is held (unobservable), for kSpherical omega is held.
//     Steps 1-3 repeat (contours and edges move with the pose) until the update is below
//     convergence_m / convergence_rad or moves the contour samples' projections (RMS along
//     their normals) by less than convergence_px - a turn about a weakly observed axis, such
//     as a near-symmetric bottle's long axis, can go on changing the pose by 1e-3 rad per
//     iteration while the contour moves by hundredths of a pixel - or max_outer_iterations.
// Coarse start (no prior): masks are thresholded at 1/2; the largest blob's centroid in each
// image is triangulated to a position; orientation hypotheses (a spiral of axis directions
// times turns about them, reduced by the symmetry) are scored by silhouette overlap (IoU) of
// the projected model with both masks at low resolution; the best few are refined as above,
// the one with the highest confidence is kept and polished. Silhouettes cannot tell poses
// apart that project alike in both cameras (a near-symmetric object turned half a turn):
// the coarse start then may pick the twin; tracking keeps whichever branch its prior is on.
//
// Contours from stored views: step 1 reads the contour from a sparse viewpoint model
// (detail/contour_views.h): for contour_view_directions directions around the model, the outer
// contour's points and their outward normals, extracted once when first needed; the camera's
// direction picks the nearest. A point on the outline seen from a few degrees away lies off
// the true outline only to second order in the angle, so the fit loses no accuracy that the
// tests can see, and an iteration costs a few hundred projections instead of a scan of every
// face (the 65k-face YCB bottle: 3.3 ms per stereo frame instead of 8.9, vision_bench).
// With contour_view_directions = 0 the exact contour is extracted in every iteration:
// non-convex meshes' silhouette edges can be folds inside the outline or hidden behind
// another part, so samples are kept only where the model does not cover the pixel 1.5 px
// outside along n (that pixel's ray misses the mesh: a bounding-volume hierarchy built once
// per estimator, detail/outline_coverage.h); that test and the scan of every face run every
// third outer iteration and on the last; in between only the edges within two rings of the
// last outer contour are tested for the silhouette and sampled.
// Cost: with a prior, coverage is computed only in the rectangle the search can reach from
// the prior's projection (the box of the projected extreme vertices of the mesh, found once
// per estimator along 512 directions; the coarse start segments the whole images).
//
// Result quality. residual_px is the RMS of the contour residuals at the end (inliers within
// 3 huber_px, searched within min_search_range_px); confidence in [0, 1] is the fraction of
// in-view contour samples with an inlier edge times exp(-(residual_px /
// confidence_scale_px)^2). A frame it cannot fit gets a status, never an exception:
//   kOk               fitted: residual <= max_ok_residual_px and the edges found.
//   kNoObjectFound    the masks hold no object pixels (or too few to start).
//   kOutOfView        the object's projection at the pose lies (mostly) outside an image.
//   kDidNotConverge   the fit ended with a residual above max_ok_residual_px or too few edges.
//   kInvalidInput     a wrong image size, undecodable or invalid image, or inconsistent
//                     calibration; `message` names the field, value and rule.
//
// Frames: X_W_O (object in world) in and out; cameras by the calibration's X_W_Cl, X_Cr_Cl.
// Units: metres, radians, pixels. Thread-safety: Estimate is const and may run concurrently;
// Track updates the tracked pose and needs one caller at a time.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "server/geometry/object_model.h"
#include "server/vision/image.h"
#include "server/vision/object_description.h"
#include "server/vision/segmentation.h"
#include "server/vision/stereo_calibration.h"

namespace graspd::vision {

enum class PoseStatus { kOk, kNoObjectFound, kDidNotConverge, kOutOfView, kInvalidInput };
std::string_view PoseStatusName(PoseStatus status);  // "ok", "no object found", ...

// One stereo frame. Images are BGR or grey photographs (segmented with the estimator's
// SegmentationOptions) or, with are_masks, the client's 1-channel coverage masks.
struct StereoFrame {
  Image left;
  Image right;
  bool are_masks = false;
  // A calibration sent with this frame; when set it replaces the estimator's for this call
  // (validated: an inconsistent one makes the frame kInvalidInput).
  std::optional<StereoCalibration> calibration;
};

struct PoseEstimate {
  PoseStatus status = PoseStatus::kInvalidInput;
  std::string message;                                      // why, when status is not kOk
  Eigen::Isometry3d X_W_O = Eigen::Isometry3d::Identity();  // meaningful for kOk and
                                                            // kDidNotConverge (the last try)
  double residual_px = 0.0;
  double confidence = 0.0;    // [0, 1]
  int iterations = 0;         // outer iterations (contour + edges + Ceres) of the final fit
  int contour_points = 0;     // samples with an edge, both cameras
  bool coarse_start = false;  // true if no prior was used
  bool ok() const { return status == PoseStatus::kOk; }
};

struct PoseEstimatorOptions {
  SegmentationOptions segmentation;
  // Symmetry of the object; nullopt: SymmetryOf(model).
  std::optional<ObjectSymmetry> symmetry;
  int max_mesh_triangles = 70000;   // above it a clustering within this budget is tracked
  double contour_spacing_px = 2.0;  // between contour samples
  int max_contour_points = 400;     // per camera, spacing widens to stay below
  // Directions of the sparse contour model (detail/contour_views.h) the fit and the final
  // measure read their contours from; 0: the exact contour in every iteration.
  int contour_view_directions = 4000;
  double search_range_px = 40.0;  // first outer iteration; shrinks to min_search_range_px
  double min_search_range_px = 6.0;
  double huber_px = 1.5;
  int max_outer_iterations = 8;
  int max_solver_iterations = 10;  // Ceres iterations per outer iteration
  double convergence_m = 2e-5;     // stop when the outer update moves less than this
  double convergence_rad = 2e-5;   // and turns less than this,
  double convergence_px = 0.1;     // or moves the contour (RMS along its normals) less than this
  double max_ok_residual_px = 1.5;
  double min_edge_fraction = 0.5;  // of contour samples that must find an edge for kOk
  double confidence_scale_px = 1.0;
  // Coarse start.
  int coarse_axis_directions = 48;  // on the sphere
  int coarse_turns = 8;             // about each axis (kNone); kAxialZ tries 8x the axes
  int coarse_refined = 8;           // hypotheses refined at full resolution
  int coarse_downsample = 4;        // of the IoU scoring images
  int min_object_pixels = 30;       // per image, at the mask threshold
};

// @returns InvalidArgument naming the option, its value and its range.
absl::Status ValidatePoseEstimatorOptions(const PoseEstimatorOptions& options);

class StereoPoseEstimator {
 public:
  // InvalidArgument if the calibration or the options do not validate or the model is null.
  static absl::StatusOr<std::unique_ptr<StereoPoseEstimator>> Create(
      const StereoCalibration& calibration, std::shared_ptr<const geometry::ObjectModel> model,
      const PoseEstimatorOptions& options = {});

  ~StereoPoseEstimator();
  StereoPoseEstimator(const StereoPoseEstimator&) = delete;
  StereoPoseEstimator& operator=(const StereoPoseEstimator&) = delete;

  // One frame: refine from prior_X_W_O if given, else the coarse start. Never throws.
  PoseEstimate Estimate(const StereoFrame& frame,
                        const std::optional<Eigen::Isometry3d>& prior_X_W_O = std::nullopt) const;

  // Tracking: Estimate from the last kOk pose (the coarse start for the first frame and after
  // a frame that failed), and remember the result when it is kOk (forget it otherwise).
  PoseEstimate Track(const StereoFrame& frame);
  void ResetTracking() { tracked_X_W_O_.reset(); }
  const std::optional<Eigen::Isometry3d>& tracked_X_W_O() const { return tracked_X_W_O_; }

  const StereoCalibration& calibration() const;
  const PoseEstimatorOptions& options() const;
  ObjectSymmetry symmetry() const;

 private:
  struct Impl;
  explicit StereoPoseEstimator(std::unique_ptr<const Impl> impl);
  std::unique_ptr<const Impl> impl_;
  std::optional<Eigen::Isometry3d> tracked_X_W_O_;
};

}  // namespace graspd::vision
