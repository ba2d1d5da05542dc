// graspd/server/service/hand_conversion.cpp
#include "server/service/hand_conversion.h"

#include <cmath>
#include <stdexcept>

#include "server/common/strings.h"
#include "server/hand/kinematics.h"
#include "server/service/proto_geometry.h"

namespace graspd::service {

absl::StatusOr<hand::HandState> FromProto(const v1::JointState& joints,
                                          const hand::BarrettHandModel& model,
                                          const std::string& field) {
  if (joints.proximal_rad_size() != 0 && joints.proximal_rad_size() != 3) {
    return absl::InvalidArgumentError(Cat(field, ".proximal_rad: ", joints.proximal_rad_size(),
                                          " values given, need 3 (F1, F2, F3) or none"));
  }
  if (joints.distal_rad_size() != 0 && joints.distal_rad_size() != 3) {
    return absl::InvalidArgumentError(Cat(field, ".distal_rad: ", joints.distal_rad_size(),
                                          " values given, need 3 (F1, F2, F3) or none"));
  }
  std::array<double, 3> proximal{};
  for (int k = 0; k < joints.proximal_rad_size(); ++k)
    proximal[k] = joints.proximal_rad(k);
  hand::HandState state;
  try {
    state = hand::CoupledHandState(model, joints.spread_rad(), proximal);
    const double ratio = model.drivetrain().CouplingRatio();
    for (int k = 0; k < joints.distal_rad_size(); ++k) {
      const double distal = joints.distal_rad(k);
      state.distal[k] = distal;
      // A distal angle off the coupled value is a finger after TorqueSwitch breakaway.
      state.breakaway[k] = std::fabs(distal - ratio * proximal[k]) > 1e-9;
    }
    hand::CheckHandState(model, state);
  } catch (const std::invalid_argument& e) {
    return absl::InvalidArgumentError(Cat(field, ": ", e.what()));
  }
  return state;
}

v1::JointState ToProto(const hand::HandState& state) {
  v1::JointState out;
  out.set_spread_rad(state.spread);
  for (int k = 0; k < 3; ++k) {
    out.add_proximal_rad(state.proximal[k]);
    out.add_distal_rad(state.distal[k]);
  }
  return out;
}

v1::JointState ToProto(const plugin::JointTargets& targets) {
  v1::JointState out;
  out.set_spread_rad(targets.spread_rad);
  for (int k = 0; k < 3; ++k) {
    out.add_proximal_rad(targets.proximal_rad[k]);
    out.add_distal_rad(targets.distal_rad[k]);
  }
  return out;
}

v1::GetHandKinematicsResponse KinematicsToProto(const hand::BarrettHandModel& model,
                                                const hand::HandState& state) {
  hand::HandKinematics kinematics;
  hand::ComputeHandKinematics(model, state, kinematics);
  hand::HandJacobians jacobians;
  hand::ComputeHandJacobians(model, state, kinematics, jacobians);
  v1::GetHandKinematicsResponse out;
  out.set_frame(
      "palm frame W of the BH8 manual: origin on the palm axis Dw below the finger-joint plane, "
      "+z out of the palm towards the grasp side, F3 on +y; metres");
  for (int k = 0; k < 3; ++k) {
    const hand::Finger finger = static_cast<hand::Finger>(k);
    const hand::FingerKinematics& f = kinematics[finger];
    v1::FingerKinematics* p = out.add_fingers();
    p->set_finger(k + 1);
    *p->mutable_proximal_joint_m() = ToProto(f.proximal_joint.Euclidean());
    *p->mutable_distal_joint_m() = ToProto(f.distal_joint.Euclidean());
    *p->mutable_distal_link_end_m() = ToProto(f.distal_link_end.Euclidean());
    *p->mutable_fingertip_m() = ToProto(f.fingertip.Euclidean());
    *p->mutable_proximal_axis() = ToProto(f.proximal_axis.Direction().normalized());
    *p->mutable_distal_axis() = ToProto(f.distal_axis.Direction().normalized());
    const auto& jacobian = jacobians.fingers[k].joints;
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < jacobian.cols(); ++col)
        p->add_fingertip_jacobian(jacobian(row, col));
    if (finger != hand::Finger::kF3) p->add_jacobian_columns("spread_rad");
    p->add_jacobian_columns("proximal_rad");
    p->add_jacobian_columns("distal_rad");
  }
  return out;
}

}  // namespace graspd::service
