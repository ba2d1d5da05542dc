// graspd/server/service/hand_conversion.h: joint states and hand kinematics, proto <-> domain.
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "graspd/v1/grasp_service.pb.h"
#include "graspd/v1/types.pb.h"
#include "server/hand/barrett_hand_model.h"
#include "server/hand/hand_state.h"
#include "server/plugin/sdk/grasp_style.h"

namespace graspd::service {

// A JointState from a client. Empty distal angles mean "coupled" (distal = proximal / 3); given
// ones that differ from the coupled value are taken as after breakaway. InvalidArgument naming
// `field`, the joint, the value and its range for anything outside the model's limits, a
// non-finite number or a wrong count.
absl::StatusOr<hand::HandState> FromProto(const v1::JointState& joints,
                                          const hand::BarrettHandModel& model,
                                          const std::string& field);

v1::JointState ToProto(const hand::HandState& state);
v1::JointState ToProto(const plugin::JointTargets& targets);

// Forward kinematics and fingertip Jacobians of every finger at `state`.
v1::GetHandKinematicsResponse KinematicsToProto(const hand::BarrettHandModel& model,
                                                const hand::HandState& state);

}  // namespace graspd::service
