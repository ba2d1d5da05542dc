// graspd/server/service/proto_geometry.cpp
#include "server/service/proto_geometry.h"

#include <cmath>

#include "server/common/strings.h"

namespace graspd::service {

v1::Vector3 ToProto(const Eigen::Vector3d& v) {
  v1::Vector3 out;
  out.set_x(v.x());
  out.set_y(v.y());
  out.set_z(v.z());
  return out;
}

v1::Pose ToProto(const Eigen::Isometry3d& pose) {
  v1::Pose out;
  *out.mutable_position_m() = ToProto(Eigen::Vector3d(pose.translation()));
  const Eigen::Quaterniond q(pose.linear());
  out.mutable_orientation()->set_w(q.w());
  out.mutable_orientation()->set_x(q.x());
  out.mutable_orientation()->set_y(q.y());
  out.mutable_orientation()->set_z(q.z());
  return out;
}

v1::Motor ToProtoMotor(const cga::Motor& motor) {
  v1::Motor out;
  for (double c : motor.coefficients())
    out.add_coefficients(c);
  return out;
}

absl::StatusOr<Eigen::Vector3d> FromProto(const v1::Vector3& v, const std::string& field,
                                          double max_norm) {
  const Eigen::Vector3d out(v.x(), v.y(), v.z());
  if (!out.allFinite()) {
    return absl::InvalidArgumentError(
        Cat(field, " = (", v.x(), ", ", v.y(), ", ", v.z(), "): every component must be finite"));
  }
  if (out.norm() > max_norm) {
    return absl::InvalidArgumentError(
        Cat(field, " = (", v.x(), ", ", v.y(), ", ", v.z(), "): norm must be at most ", max_norm));
  }
  return out;
}

absl::StatusOr<Eigen::Isometry3d> FromProto(const v1::Pose& pose, const std::string& field) {
  absl::StatusOr<Eigen::Vector3d> position =
      FromProto(pose.position_m(), field + ".position_m", 1e3);
  if (!position.ok()) return position.status();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = *position;
  if (pose.has_orientation()) {
    const auto& q = pose.orientation();
    const Eigen::Quaterniond quaternion(q.w(), q.x(), q.y(), q.z());
    const double norm = quaternion.norm();
    if (!std::isfinite(norm) || norm < 1e-9) {
      return absl::InvalidArgumentError(Cat(field, ".orientation = (", q.w(), ", ", q.x(), ", ",
                                            q.y(), ", ", q.z(),
                                            "): must be a finite, non-zero quaternion"));
    }
    out.linear() = quaternion.normalized().toRotationMatrix();
  }
  return out;
}

}  // namespace graspd::service
