// graspd/client/servo_scene.h: the closed-loop scene of the paper's sec. 9.1 for
// `graspctl servo --simulated` and the servo tests.
//
// The hand waits with its palm face up near the world origin and the object is brought to it:
// the object is placed where the first reachable candidate of a style grasps it relative to a
// palm at the origin (X_WO = X_OH^-1), and the palm starts 8 cm below that, tilted by 0.15 rad
// about x and 2 cm aside, so the servo has a real pose error to close. Frames: W world, O
// object, H palm; metres and radians.
#pragma once

#include "graspd/v1/grasp_service.pb.h"
#include "graspd/v1/servo_service.pb.h"

namespace graspd::client {

// The first reachable candidate of the plans, or nullptr when there is none.
const v1::GraspCandidate* FirstReachableCandidate(const v1::PlanGraspsResponse& planned);

// Sets setup.object_pose_in_world and setup.palm_pose_in_world for that scene.
void PresentObjectToWaitingHand(const v1::GraspCandidate& candidate, v1::ServoSetup& setup);

}  // namespace graspd::client
