// graspd/server/vision/detail/contour_views.h: a sparse viewpoint model of the tracking mesh,
// its outer contour precomputed for many view directions, so the fit's iterations read a few
// hundred stored points instead of scanning the mesh (step 1 of pose_estimator.h).
//
// Why it is accurate. A contour sample is a point of the surface whose tangent plane contains
// the view ray. Seen from a direction a small angle d away, that point lies off the new
// outline by only about r (1 - cos d) on a smooth part (r its radius of curvature: 0.05 mm
// for r = 35 mm and d = 3 degrees), and not at all on a sharp edge, whose points stay on the
// outline. So the nearest stored view stands in for the exact contour to second order in the
// angle; pose_estimator.h's 4000 directions lie about 3.2 degrees apart (at most about 1.8
// from any direction). Measured on the test sequences, 500 directions were too few for the
// bottle (0.51 degrees worst error) and 8000 no better than 4000. The same holds for the
// spread of a perspective camera's rays over the object at another distance than the stored
// views': 0.1 m wide at 0.45 m instead of 0.6 m turns the rays by 1.6 degrees at the sides.
//
// Each view: a pinhole camera at distance max(0.6 m, 4 radius) from the bounding-box centre,
// looking at it, 1000 px focal length (finer than the cameras graspd is used with, so the
// outer test's 1.5 px probe lies nearer the contour than theirs); ExtractContour, then for
// non-convex meshes KeepOuterContour, then thinned evenly to at most `points_per_view`. Each
// sample is kept as its point p_O and the direction in O of its outward image normal (the
// normal lifted to the view's image plane), so any camera can project both. A camera that sees
// the object smaller reads every k-th point, keeping the exact extraction's spacing_px.
//
// Views are built when first asked for (about 1 ms each on the 65k-face YCB mustard bottle),
// once, under std::call_once: a tracked object visits few of them, and the estimator's
// construction stays cheap. Memory: about 11 kB per built view of 400 points (all 4000 built:
// 45 MB). Thread-safe: Sample is const and may run concurrently.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <mutex>
#include <vector>

#include "server/vision/detail/contour.h"
#include "server/vision/stereo_calibration.h"

namespace graspd::vision::detail {

class ContourViews {
 public:
  // `mesh` must outlive this object. centre_O and radius_m: the bounding sphere used to place
  // the views' cameras.
  ContourViews(const ContourMesh& mesh, const Eigen::Vector3d& centre_O, double radius_m,
               int directions, int points_per_view);
  ~ContourViews();
  ContourViews(const ContourViews&) = delete;
  ContourViews& operator=(const ContourViews&) = delete;

  // The stored view nearest to the direction from the centre to the camera at X_C_O,
  // projected by `camera`: samples with u and n for this camera (behind it: skipped), every
  // k-th of the view's points so that they lie about spacing_px or more apart in this image.
  void Sample(const CameraIntrinsics& camera, const Eigen::Isometry3d& X_C_O, double spacing_px,
              std::vector<ContourSample>& out) const;

  // Index of the stored direction nearest to unit direction d_O, the lowest of equally near
  // ones: a search of the z band that can hold it (about 130 of 4000 directions).
  int NearestDirection(const Eigen::Vector3d& d_O) const;
  const Eigen::Vector3d& direction(int view) const {
    return directions_[static_cast<std::size_t>(view)];
  }
  // The camera and pose a view is extracted with (for tests).
  CameraIntrinsics ViewCamera() const;
  Eigen::Isometry3d ViewPose(int view) const;  // X_C_O

 private:
  struct View {
    std::vector<Eigen::Vector3f> p_O;       // points on the model
    std::vector<Eigen::Vector3f> normal_O;  // unit outward normal, lifted to the view's image
    std::vector<int> edge;                  // ContourMesh edge of each point
    double spacing_m = 0.0;                 // between the points along the contour, at the
                                            // centre's depth
  };
  const View& Get(int view) const;
  void Build(int view, View& out) const;

  const ContourMesh& mesh_;
  Eigen::Vector3d centre_O_;
  double radius_m_;
  double distance_m_;
  int points_per_view_;
  std::vector<Eigen::Vector3d> directions_;  // unit, from the centre towards the camera
  std::unique_ptr<std::once_flag[]> built_;
  mutable std::vector<View> views_;
};

}  // namespace graspd::vision::detail
