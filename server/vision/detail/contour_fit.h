// graspd/server/vision/detail/contour_fit.h: steps 2-3 of pose_estimator.h for one pose: edge
// search along the contour normals and the Ceres fit of the pose to the found edges.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "server/vision/detail/contour.h"
#include "server/vision/detail/coverage.h"
#include "server/vision/object_description.h"
#include "server/vision/stereo_calibration.h"

namespace graspd::vision::detail {

// One camera as the fit sees it.
struct FitView {
  const CameraIntrinsics* camera = nullptr;
  Eigen::Isometry3d X_C_W = Eigen::Isometry3d::Identity();
  CoverageMap coverage;
};

// A contour sample with its edge: the residual is n . (pi(p_O) - e), in pixels.
struct EdgeMatch {
  Eigen::Vector3d p_O;
  Eigen::Vector2d n;
  Eigen::Vector2d e;
  double weight = 1.0;  // IRLS weight of the robust loss, fixed within one solve
};

// The signed distance s along n from u to the nearest object-to-background crossing of
// coverage 1/2 within [-range_px, range_px]; false if there is none (or the search leaves the
// region where coverage is known).
bool FindEdge(const CoverageMap& coverage, const Eigen::Vector2d& u, const Eigen::Vector2d& n,
              double range_px, double& s_px);

// Levenberg-Marquardt (Ceres) over delta = (omega_O, v_O), X_W_O(delta) = X_W_O * exp(delta),
// on the matches of each view; the components the symmetry hides are held at zero.
// Returns the new pose; `step_m`, `step_rad` the size of the update.
Eigen::Isometry3d SolvePose(const Eigen::Isometry3d& X_W_O, const std::vector<FitView>& views,
                            const std::vector<std::vector<EdgeMatch>>& matches,
                            ObjectSymmetry symmetry, int max_iterations, double& step_m,
                            double& step_rad);

}  // namespace graspd::vision::detail
