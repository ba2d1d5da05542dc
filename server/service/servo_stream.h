// graspd/server/service/servo_stream.h: one Servo stream's work, without gRPC: the setup
// (validate, plan the targets, build the simulated scene or the pose estimator), each frame
// (estimate, control, step) and the end (the lift check).
//
// Two modes, fixed by the setup:
//  * simulated cameras: a SimulatedServo (servo_session.h) in the Bullet world; each
//    `step_simulated` frame renders the scene and estimates the pose (or takes the truth plus
//    noise when asked), runs the controller and steps the world. When the loop converges the
//    lift check runs at once and later frames are answered FRAME_STATUS_AFTER_END.
//  * client cameras: each frame's images are decoded and checked against the calibration and
//    the pose estimated (from the last good pose, or the setup's prior); the controller runs
//    on the frame's joint angles (or the last command's) and palm pose (or the setup's).
// A bad frame gets its status and message and changes nothing; the stream goes on.
//
// Thread safety: one call at a time (the reactor serialises them on the worker pool). Methods
// never throw for input; a bug's exception is the caller's to turn into INTERNAL.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "absl/status/status.h"
#include "graspd/v1/servo_service.pb.h"
#include "server/plugin/registry.h"
#include "server/service/hand_models.h"
#include "server/service/object_conversion.h"
#include "server/service/object_store.h"
#include "server/service/servo_session.h"
#include "server/vision/pose_estimator.h"

namespace graspd::service {

inline constexpr const char* kDefaultServoController = "graspd.controller.cga_servo";

struct CheckedServoSetup;  // servo_stream.cpp: a setup's values, validated

struct ServoContext {
  const plugin::PluginRegistry& registry;
  const HandModels& hands;
  ObjectStore& objects;
  ObjectLimits limits;
};

class ServoStream {
 public:
  // The checks that need no geometry (plugins, options, preset, calibration, ranges): cheap
  // enough for a gRPC thread. The codes of servo_service.proto.
  static absl::Status CheckSetup(const v1::ServoSetup& setup, const ServoContext& context);

  // Everything else: objects, planning, the world. On a worker.
  absl::Status Setup(const v1::ServoSetup& setup, const ServoContext& context,
                     const std::atomic<bool>* cancelled);

  v1::ServoFrameResult Frame(const v1::ServoFrame& frame);
  v1::ServoEnd End();

 private:
  absl::Status SetupClientCameras(CheckedServoSetup&& checked,
                                  std::shared_ptr<const geometry::ObjectModel> model);
  absl::Status SetupSimulatedCameras(const v1::ServoSetup& setup, CheckedServoSetup&& checked,
                                     const BuiltObject& object);
  v1::ServoFrameResult SimulatedFrame(const v1::ServoFrame& frame, v1::ServoFrameResult result);
  v1::ServoFrameResult ClientFrame(const v1::ServoFrame& frame, v1::ServoFrameResult result);
  // The hand a client frame reports (its palm pose and joints, each checked), or else the
  // setup's palm and the last command; the message naming the bad field otherwise.
  struct HandAtFrame {
    Eigen::Isometry3d X_WH;
    plugin::JointTargets joints;
  };
  std::variant<HandAtFrame, std::string> HandOf(const v1::ServoFrame& frame,
                                                const std::string& field) const;
  void Control(const v1::ServoFrame& frame, const HandAtFrame& hand, const Eigen::Isometry3d& X_WO,
               v1::ServoFrameResult& result);
  void RunLift();

  const hand::BarrettHandModel* hand_ = nullptr;
  std::vector<plugin::ControllerTarget> targets_;
  // Simulated cameras.
  std::unique_ptr<SimulatedServo> servo_;
  std::optional<sim::ServoOutcome> outcome_;
  // Client cameras.
  std::unique_ptr<plugin::ControllerHandle> controller_;
  plugin::OptionValues options_;
  std::unique_ptr<vision::StereoPoseEstimator> estimator_;
  std::optional<Eigen::Isometry3d> prior_;
  Eigen::Isometry3d X_WH_ = Eigen::Isometry3d::Identity();
  plugin::JointTargets last_joints_;
  double last_timestamp_s_ = 0.0;
  bool has_timestamp_ = false;

  int frames_ = 0;
  int frames_ok_ = 0;
};

}  // namespace graspd::service
