#include "client/servo_scene.h"

#include <Eigen/Geometry>

namespace graspd::client {
namespace {

// Where the waiting palm starts relative to the grasp: far enough that the servo must move it,
// near enough that the stereo rig still sees hand and object.
constexpr double kPalmBelow_m = 0.08;
constexpr double kPalmAside_m = 0.02;
constexpr double kPalmTilt_rad = 0.15;

void SetPose(const Eigen::Quaterniond& q, const Eigen::Vector3d& p, v1::Pose* pose) {
  pose->mutable_position_m()->set_x(p.x());
  pose->mutable_position_m()->set_y(p.y());
  pose->mutable_position_m()->set_z(p.z());
  pose->mutable_orientation()->set_w(q.w());
  pose->mutable_orientation()->set_x(q.x());
  pose->mutable_orientation()->set_y(q.y());
  pose->mutable_orientation()->set_z(q.z());
}

}  // namespace

const v1::GraspCandidate* FirstReachableCandidate(const v1::PlanGraspsResponse& planned) {
  for (const v1::StylePlan& plan : planned.plans()) {
    for (const v1::GraspCandidate& candidate : plan.candidates()) {
      if (candidate.reachable()) return &candidate;
    }
  }
  return nullptr;
}

void PresentObjectToWaitingHand(const v1::GraspCandidate& candidate, v1::ServoSetup& setup) {
  const v1::Pose& X_OH = candidate.hand_pose_in_object();
  const Eigen::Quaterniond q_OH = Eigen::Quaterniond(X_OH.orientation().w(), X_OH.orientation().x(),
                                                     X_OH.orientation().y(), X_OH.orientation().z())
                                      .normalized();
  const Eigen::Vector3d p_OH(X_OH.position_m().x(), X_OH.position_m().y(), X_OH.position_m().z());
  // A palm at the world origin holds the object at X_HO = X_OH^-1, so that is X_WO.
  const Eigen::Quaterniond q_HO = q_OH.conjugate();
  SetPose(q_HO, -(q_HO * p_OH), setup.mutable_object_pose_in_world());
  const Eigen::Quaterniond q_WH(Eigen::AngleAxisd(kPalmTilt_rad, Eigen::Vector3d::UnitX()));
  SetPose(q_WH, Eigen::Vector3d(kPalmAside_m, 0.0, -kPalmBelow_m),
          setup.mutable_palm_pose_in_world());
}

}  // namespace graspd::client
