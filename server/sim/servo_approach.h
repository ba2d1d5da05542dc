// graspd/server/sim/servo_approach.h: how the simulated arm carries the palm to a grasp during
// the visual servo, one control step at a time.
//
// The paper's hand waits while the object is brought to it (sec. 9.1); in the simulated scene
// the object stands on a fixture, so an arm must bring the hand. The goal is the palm pose
// X_WG = X_WO_estimated * M_OH of the target the controller chose (the estimate, never the
// truth: the loop is closed through the camera). The path has two legs:
//   1. to the stand-off pose X_WG * Translation(0, 0, -standoff_m), backed off along the palm
//      normal z_H, while the palm is off the approach line (laterally farther than
//      line_tolerance_m, turned more than angle_tolerance_rad, or beyond the stand-off);
//   2. then straight in along z_G to the goal. The line's tolerances widen toward the goal by
//      the factor 1 + cone_growth * (fraction of the stand-off covered), so a palm well into its
//      final leg corrects sideways instead of backing off for a jitter of the estimate.
// Each step moves at most max_speed_m_s * dt and turns at most max_angular_speed_rad_s * dt
// (slerp), so a jumpy estimate gives a bounded motion.
//
// Frames: W world, H palm, G the goal palm pose. Units SI. Pure function, no state.
#pragma once

#include <Eigen/Geometry>

namespace graspd::sim {

struct ApproachSettings {
  double standoff_m = 0.06;
  double max_speed_m_s = 0.15;
  double max_angular_speed_rad_s = 1.5;
  double line_tolerance_m = 0.004;
  double angle_tolerance_rad = 0.05;
  double cone_growth = 4.0;
};

// The palm pose one step of dt_s later.
Eigen::Isometry3d NextPalmPose(const Eigen::Isometry3d& X_WH, const Eigen::Isometry3d& X_WG,
                               double dt_s, const ApproachSettings& settings);

// Distance (m) and angle (rad) from the palm to the goal.
double PalmDistance(const Eigen::Isometry3d& X_WH, const Eigen::Isometry3d& X_WG);
double PalmAngle(const Eigen::Isometry3d& X_WH, const Eigen::Isometry3d& X_WG);

}  // namespace graspd::sim
