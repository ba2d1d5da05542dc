// graspd/server/service/proto_geometry.h: vectors, quaternions, poses and motors, proto <->
// Eigen/CGA, with validation that names the field.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "absl/status/statusor.h"
#include "graspd/v1/types.pb.h"
#include "server/cga/motor.h"

namespace graspd::service {

v1::Vector3 ToProto(const Eigen::Vector3d& v);
v1::Pose ToProto(const Eigen::Isometry3d& pose);
v1::Motor ToProtoMotor(const cga::Motor& motor);

// InvalidArgument naming `field` for a non-finite component, or a |v| above `max_norm`.
absl::StatusOr<Eigen::Vector3d> FromProto(const v1::Vector3& v, const std::string& field,
                                          double max_norm = 1e3);
// An unset orientation is the identity; a zero or non-finite quaternion is InvalidArgument.
absl::StatusOr<Eigen::Isometry3d> FromProto(const v1::Pose& pose, const std::string& field);

}  // namespace graspd::service
