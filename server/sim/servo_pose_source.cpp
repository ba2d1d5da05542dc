// graspd/server/sim/servo_pose_source.cpp: the truth-plus-noise pose source.
#include "server/sim/servo_pose_source.h"

#include <cmath>

#include "server/common/check.h"
#include "server/common/strings.h"

namespace graspd::sim {

TruthPlusNoise::TruthPlusNoise(double position_m, double rotation_rad, std::uint64_t seed)
    : position_m_(position_m), rotation_rad_(rotation_rad), random_(seed) {
  GRASPD_CHECK_ARG(std::isfinite(position_m) && position_m >= 0.0 && std::isfinite(rotation_rad) &&
                       rotation_rad >= 0.0,
                   Cat("TruthPlusNoise: position_m = ", position_m,
                       " and rotation_rad = ", rotation_rad, " must be finite and >= 0"));
}

PoseReading TruthPlusNoise::Estimate(const ServoObservation& truth) {
  Eigen::Vector3d t;
  for (int i = 0; i < 3; ++i)
    t(i) = random_.Uniform(-position_m_, position_m_);
  // A uniform axis from a uniform z and azimuth (as trial.cpp's pose noise).
  const double z = random_.Uniform(-1.0, 1.0);
  const double phi = random_.Uniform(0.0, 2.0 * 3.14159265358979323846);
  const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
  const Eigen::Vector3d axis(rho * std::cos(phi), rho * std::sin(phi), z);
  const double angle = random_.Uniform(-rotation_rad_, rotation_rad_);
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  delta.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  delta.translation() = t;
  PoseReading r;
  r.ok = true;
  r.X_WO = truth.X_WO * delta;
  return r;
}

}  // namespace graspd::sim
