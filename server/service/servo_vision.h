// graspd/server/service/servo_vision.h: the Servo RPC's use of server/vision - stereo
// calibrations from the wire, the simulated cameras (render the Bullet scene, estimate the pose
// from the rendered pair) and the mapping of estimator verdicts to per-frame statuses.
//
// RenderedStereoSource is the PoseSource (server/sim/servo_pose_source.h) of the closed loop
// with simulated cameras: each call renders the object and the hand as the world shows them
// (SyntheticStereoRenderer, seeded per frame) and fits the object's pose (StereoPoseEstimator)
// from the last good estimate, the start pose before the first. Frames: W world, O object, H
// palm, Cl/Cr cameras. Units SI, pixels.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "graspd/v1/servo_service.pb.h"
#include "server/geometry/object_model.h"
#include "server/hand/barrett_hand_model.h"
#include "server/sim/servo_pose_source.h"
#include "server/vision/pose_estimator.h"
#include "server/vision/stereo_calibration.h"
#include "server/vision/synthetic_renderer.h"

namespace graspd::service {

// A wire calibration, validated (ValidateStereoCalibration). InvalidArgument naming `field`.
absl::StatusOr<vision::StereoCalibration> CalibrationFromProto(const v1::StereoCalibration& c,
                                                               const std::string& field);

// Every number of SimulatedCameras in its documented range (sizes, focal length, baseline,
// noise, truth noise), whichever pose source `use_truth` picks: a request is valid or not
// whatever it asks the server to use. InvalidArgument naming `field`.<name> (e.g.
// "setup.simulated.width_px"). The left camera's pose is read, and so checked, by the caller
// (servo_stream.cpp: CheckCameras).
absl::Status CheckSimulatedCameras(const v1::SimulatedCameras& cameras, const std::string& field);

// An ideal parallel rig for SimulatedCameras (checked by CheckSimulatedCameras), its left
// camera at X_W_Cl or, when that is unset, 0.5 m from the object (along -y_W, 0.15 m above
// it) looking at the object's origin.
vision::StereoCalibration SimulatedRig(const v1::SimulatedCameras& cameras,
                                       const Eigen::Isometry3d& X_WO,
                                       const std::optional<Eigen::Isometry3d>& X_W_Cl);

v1::FrameStatus FrameStatusOf(vision::PoseStatus status);

class RenderedStereoSource final : public sim::PoseSource {
 public:
  RenderedStereoSource(std::unique_ptr<vision::SyntheticStereoRenderer> renderer,
                       std::unique_ptr<vision::StereoPoseEstimator> estimator,
                       std::shared_ptr<const geometry::ObjectModel> object,
                       std::shared_ptr<const hand::BarrettHandModel> hand,
                       const Eigen::Isometry3d& X_WO_prior, std::uint64_t seed);
  sim::PoseReading Estimate(const sim::ServoObservation& truth) override;
  vision::PoseStatus last_status() const { return last_status_; }

 private:
  std::unique_ptr<vision::SyntheticStereoRenderer> renderer_;
  std::unique_ptr<vision::StereoPoseEstimator> estimator_;
  std::shared_ptr<const geometry::ObjectModel> object_;
  std::shared_ptr<const hand::BarrettHandModel> hand_;
  Eigen::Isometry3d prior_;
  std::uint64_t seed_;
  std::uint64_t frame_ = 0;
  vision::PoseStatus last_status_ = vision::PoseStatus::kOk;
};

}  // namespace graspd::service
