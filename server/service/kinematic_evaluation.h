// graspd/server/service/kinematic_evaluation.h: EvaluateGrasps in EVALUATION_MODE_KINEMATIC -
// one candidate's kinematic closure (server/kinematic/closure.h) as a v1::TrialResult.
//
// What. The palm is put at the candidate's pose M_OH with its spread and the fingers open; the
// hand is checked against the object (FCL), the fingers are closed until they touch, and the
// result carries the real-link contacts, the joint angles, which link stopped each finger, the
// clearance and depth at the start, and the analytic metrics (server/metrics) on the real
// contacts next to the planned ones (v1::KinematicResult in proto/graspd/v1/types.proto).
// Outcome: PENETRATING_AT_START if the open hand overlaps the object (any link), NOT_REACHED if
// fewer than two fingers touch it, else KINEMATIC_CLOSED.
//
// Caches: one KinematicHand per hand preset and one FCL object per ObjectModel (the 32 most
// recent; a 65k-triangle tree takes tens of milliseconds to build), shared by every worker
// thread for the life of the process. Thread-safe.
#pragma once

#include <memory>

#include "absl/status/statusor.h"
#include "graspd/v1/types.pb.h"
#include "server/geometry/object_model.h"
#include "server/hand/barrett_hand_model.h"
#include "server/plugin/sdk/grasp_style.h"
#include "server/service/evaluation.h"

namespace graspd::service {

// InvalidArgument naming the candidate's field when its spread lies outside the joint limits.
// An object without surface triangles (the paper's particle) is an outcome (NOT_SIMULATED),
// not an error.
absl::StatusOr<v1::TrialResult> EvaluateKinematically(
    const std::shared_ptr<const geometry::ObjectModel>& object, const hand::BarrettHandModel& model,
    const plugin::GraspCandidate& candidate, const EvaluationSettings& settings);

}  // namespace graspd::service
