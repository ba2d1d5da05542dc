// graspd/server/vision/pose_error.h: how far an estimated pose is from the truth, the way
// formats/stereo-stream.md compares truth.jsonl with an estimate.
//
// Position error: |p_est - p_true| of the object origins in W (metres).
// Orientation error: the angle of R_true^T R_est (radians, in [0, pi]).
// Axis error (for ObjectSymmetry::kAxialZ, where the turn about the axis is unobservable):
// the angle between the two z axes of O in W; with `sign_free` (cylinders and disks look the
// same upside down) the smaller of the angles to +z and -z, so in [0, pi/2].
#pragma once

#include <Eigen/Geometry>

#include "server/vision/object_description.h"

namespace graspd::vision {

double PositionError(const Eigen::Isometry3d& X_W_O_est, const Eigen::Isometry3d& X_W_O_true);
double OrientationError(const Eigen::Isometry3d& X_W_O_est, const Eigen::Isometry3d& X_W_O_true);
double AxisError(const Eigen::Isometry3d& X_W_O_est, const Eigen::Isometry3d& X_W_O_true,
                 bool sign_free = true);
// The error that the symmetry leaves observable: kNone the orientation error, kAxialZ the
// sign-free axis error, kSpherical zero.
double ObservableOrientationError(const Eigen::Isometry3d& X_W_O_est,
                                  const Eigen::Isometry3d& X_W_O_true, ObjectSymmetry symmetry);

}  // namespace graspd::vision
