// graspd/server/vision/pose_error.cpp
#include "server/vision/pose_error.h"

#include <algorithm>
#include <cmath>

namespace graspd::vision {

double PositionError(const Eigen::Isometry3d& X_W_O_est, const Eigen::Isometry3d& X_W_O_true) {
  return (X_W_O_est.translation() - X_W_O_true.translation()).norm();
}

double OrientationError(const Eigen::Isometry3d& X_W_O_est, const Eigen::Isometry3d& X_W_O_true) {
  const Eigen::Matrix3d R = X_W_O_true.linear().transpose() * X_W_O_est.linear();
  return Eigen::AngleAxisd(R).angle();
}

double AxisError(const Eigen::Isometry3d& X_W_O_est, const Eigen::Isometry3d& X_W_O_true,
                 bool sign_free) {
  const Eigen::Vector3d a = X_W_O_est.linear().col(2);
  const Eigen::Vector3d b = X_W_O_true.linear().col(2);
  // atan2 of |a x b| and a . b keeps precision at small angles (acos does not).
  double angle = std::atan2(a.cross(b).norm(), a.dot(b));
  if (sign_free) angle = std::min(angle, M_PI - angle);
  return angle;
}

double ObservableOrientationError(const Eigen::Isometry3d& X_W_O_est,
                                  const Eigen::Isometry3d& X_W_O_true, ObjectSymmetry symmetry) {
  switch (symmetry) {
    case ObjectSymmetry::kNone:
      return OrientationError(X_W_O_est, X_W_O_true);
    case ObjectSymmetry::kAxialZ:
      return AxisError(X_W_O_est, X_W_O_true, /*sign_free=*/true);
    case ObjectSymmetry::kSpherical:
      return 0.0;
  }
  return 0.0;
}

}  // namespace graspd::vision
