// graspd/server/service/servo_session.h: one closed visual-servo loop in the Bullet world
// (paper sec. 9): pose source -> controller plugin -> arm approach and finger commands ->
// physics, frame after frame, then the lift check.
//
// What. A SimulatedServo owns a ServoWorld (server/sim/servo_world.h), a PoseSource (truth
// plus noise, or the stereo estimator on rendered frames), a controller instance and the
// targets (one per planned grasp: the object pose in the palm frame M_HO = ~M_OH and the
// joint targets). Each Step is one camera frame:
//   1. the pose source estimates X_WO from the scene as it is; a failed estimate (out of view,
//      no object found, ...) is reported and the hand holds still this frame;
//   2. the controller gets M_HO_estimated = M(X_WH^-1 X_WO_est), the actual joint angles and
//      the targets, and returns the chosen target, eps and the joint command;
//   3. the arm moves the palm toward X_WO_est * M_OH of the chosen target (servo_approach.h)
//      while the fingers take the controller's spread target and proximal speeds;
//   4. the world steps one control period.
// The approach is guarded: the arm stops when the palm touches the object. The
// loop is done when the palm has reached the chosen goal (within done_palm_m) or been stopped
// by contact, eps is below done_error (or done_contact_links links touch the object) and the finger
// joints have stopped moving for settle_s; or after max_frames. Finish() runs the lift check and
// gives the outcome.
//
// Frames: W world, H palm, O object. Units SI. Not thread-safe: one session per stream, on one
// worker at a time.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "server/plugin/registry.h"
#include "server/sim/servo_approach.h"
#include "server/sim/servo_pose_source.h"
#include "server/sim/servo_world.h"

namespace graspd::service {

struct ServoLoopSettings {
  sim::ApproachSettings approach;
  int max_frames = 900;  // 15 s at 60 Hz
  double done_error = 1.0;
  int done_contact_links = 3;  // or this many hand links touch the object
  double done_palm_m = 0.002;
  double settle_s = 0.25;
  double settle_speed_rad_s = 0.6;  // pressing fingers jitter; a closing one moves faster
};

struct ServoFrameReport {
  int frame = 0;
  sim::PoseReading pose;    // what the controller saw
  bool controlled = false;  // false when the estimate or the controller failed: the hand held still
  std::string control_error;  // why the controller gave no command (empty: it gave one)
  int chosen_target = -1;
  std::string style;
  double pose_error = 0.0;  // eps
  plugin::JointTargets desired;
  plugin::JointTargets velocity_rad_s;
  Eigen::Isometry3d X_WH_command = Eigen::Isometry3d::Identity();
  sim::ServoObservation truth;  // after the step
  bool done = false;
  std::string note;
};

// Why a controller's Step gave no command to use ("" when it gave one): its error, or a chosen
// target outside the `targets` it was given. Both servo paths (simulated and client cameras)
// report it as FRAME_STATUS_CONTROL_FAILED.
std::string ControlFailure(const absl::StatusOr<plugin::ControlOutput>& out,
                           const plugin::ControllerHandle& controller, std::size_t targets);

class SimulatedServo {
 public:
  // Targets must be non-empty. @throws std::invalid_argument as ServoWorld and for no targets.
  SimulatedServo(const sim::ServoSetup& setup, std::vector<plugin::ControllerTarget> targets,
                 plugin::ControllerHandle controller, plugin::OptionValues options,
                 std::unique_ptr<sim::PoseSource> source, const ServoLoopSettings& settings = {});

  // One frame. A controller that fails (an error, or a target that does not exist) leaves the
  // hand holding still for the frame, as a failed estimate does, and says why in
  // control_error; the loop goes on to its frame budget. FailedPrecondition after Finish.
  absl::StatusOr<ServoFrameReport> Step();
  bool done() const { return done_; }
  int frames() const { return frame_; }
  const sim::ServoWorld& world() const { return *world_; }

  // The lift check (once). FailedPrecondition when called twice.
  absl::StatusOr<sim::ServoOutcome> Finish();

 private:
  std::unique_ptr<sim::ServoWorld> world_;
  std::vector<plugin::ControllerTarget> targets_;
  plugin::ControllerHandle controller_;
  plugin::OptionValues options_;
  std::unique_ptr<sim::PoseSource> source_;
  ServoLoopSettings settings_;
  sim::ServoCommand last_command_;
  int frame_ = 0;
  double settled_s_ = 0.0;
  bool done_ = false;
  bool finished_ = false;
};

// The controller targets of grasp candidates (a style's plan): M_HO = ~M_OH, the joint targets,
// the style's name. Unreachable candidates are left out.
std::vector<plugin::ControllerTarget> TargetsFromCandidates(
    const std::string& style, const std::vector<plugin::GraspCandidate>& candidates);

}  // namespace graspd::service
