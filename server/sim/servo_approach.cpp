// graspd/server/sim/servo_approach.cpp: the arm's two-leg approach (servo_approach.h).
#include "server/sim/servo_approach.h"

#include <algorithm>
#include <cmath>

namespace graspd::sim {
namespace {

// Moves X_a toward X_b by at most `step_m` and `turn_rad`.
Eigen::Isometry3d Toward(const Eigen::Isometry3d& X_a, const Eigen::Isometry3d& X_b, double step_m,
                         double turn_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d d = X_b.translation() - X_a.translation();
  const double dist = d.norm();
  X.translation() = dist <= step_m ? Eigen::Vector3d(X_b.translation())
                                   : Eigen::Vector3d(X_a.translation() + d * (step_m / dist));
  const Eigen::Quaterniond qa(X_a.linear()), qb(X_b.linear());
  const double angle = qa.angularDistance(qb);
  const double s = angle <= turn_rad ? 1.0 : turn_rad / angle;
  X.linear() = qa.slerp(s, qb).normalized().toRotationMatrix();
  return X;
}

}  // namespace

double PalmDistance(const Eigen::Isometry3d& X_WH, const Eigen::Isometry3d& X_WG) {
  return (X_WH.translation() - X_WG.translation()).norm();
}

double PalmAngle(const Eigen::Isometry3d& X_WH, const Eigen::Isometry3d& X_WG) {
  return Eigen::Quaterniond(X_WH.linear()).angularDistance(Eigen::Quaterniond(X_WG.linear()));
}

Eigen::Isometry3d NextPalmPose(const Eigen::Isometry3d& X_WH, const Eigen::Isometry3d& X_WG,
                               double dt_s, const ApproachSettings& settings) {
  const double step = settings.max_speed_m_s * dt_s;
  const double turn = settings.max_angular_speed_rad_s * dt_s;
  const Eigen::Isometry3d X_GH = X_WG.inverse() * X_WH;
  const Eigen::Vector3d p = X_GH.translation();
  // The line is a cone: its tolerances grow from the stand-off to the goal, so that a palm on
  // its final leg keeps going in (correcting sideways) instead of backing off for a jitter of
  // the estimate that is small against how far it still has to go.
  const double progress = std::clamp(1.0 + p.z() / settings.standoff_m, 0.0, 1.0);
  const double widen = 1.0 + settings.cone_growth * progress;
  const bool on_line = p.head<2>().norm() <= settings.line_tolerance_m * widen &&
                       PalmAngle(X_WH, X_WG) <= settings.angle_tolerance_rad * widen &&
                       p.z() >= -settings.standoff_m - settings.line_tolerance_m &&
                       p.z() <= settings.line_tolerance_m * widen;
  if (on_line) return Toward(X_WH, X_WG, step, turn);
  const Eigen::Isometry3d X_WS = X_WG * Eigen::Translation3d(0.0, 0.0, -settings.standoff_m);
  return Toward(X_WH, X_WS, step, turn);
}

}  // namespace graspd::sim
