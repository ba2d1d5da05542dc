// graspd/server/service/evaluation.h: the physics side of EvaluateGrasps: request -> trial
// settings, trial result -> proto, and the cache of simulated hands.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "absl/status/statusor.h"
#include "graspd/v1/grasp_service.pb.h"
#include "server/hand/barrett_hand_model.h"
#include "server/plugin/sdk/grasp_style.h"
#include "server/sim/trial.h"

namespace graspd::service {

struct EvaluationSettings {
  sim::TrialProtocol protocol;
  double friction = 0.8;
  double time_step_s = 1.0 / 240.0;
  sim::TrajectoryOptions trajectory;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  // EVALUATION_MODE_KINEMATIC: each candidate is closed kinematically (kinematic_evaluation.h)
  // instead of simulated; only `friction` (for the metrics) of the protocol matters then.
  bool kinematic = false;
};

// Checks and converts the request's mode, protocol (every documented field of its kind mapped
// onto the sim preset's phases, then sim::ValidateProtocol), thresholds, friction, time step,
// trajectory bounds and object pose (validated in both modes, so a request is valid or not
// whatever its mode). InvalidArgument naming the field.
absl::StatusOr<EvaluationSettings> PrepareEvaluation(const v1::EvaluateGraspsRequest& request);

// One simulated hand per preset, built on first use and shared by every trial.
class SimHands {
 public:
  std::shared_ptr<const sim::SimHand> Get(const hand::BarrettHandModel& model);

 private:
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const sim::SimHand>> hands_;
};

sim::GraspPose GraspPoseOf(const plugin::GraspCandidate& candidate);
// kCancelled has no wire outcome (a cancelled call ends with CANCELLED): OUTCOME_UNSPECIFIED.
v1::Outcome OutcomeToProto(sim::Outcome outcome);
v1::TrialResult ToProto(const sim::TrialResult& result, double wall_s);

}  // namespace graspd::service
