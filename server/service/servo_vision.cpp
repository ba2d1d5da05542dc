// graspd/server/service/servo_vision.cpp: calibrations, simulated rigs and rendered frames for
// the Servo RPC (servo_vision.h).
#include "server/service/servo_vision.h"

#include <cmath>

#include "server/common/strings.h"
#include "server/service/number_checks.h"
#include "server/service/proto_geometry.h"

namespace graspd::service {
namespace {

absl::StatusOr<vision::CameraIntrinsics> IntrinsicsFromProto(const v1::CameraIntrinsics& c,
                                                             const std::string& field) {
  vision::CameraIntrinsics out;
  if (c.k_size() != 9) {
    return absl::InvalidArgumentError(
        Cat(field, ".k: ", c.k_size(), " values given, need 9 (3 x 3 row-major)"));
  }
  if (c.distortion_size() != 0 && c.distortion_size() != 5) {
    return absl::InvalidArgumentError(Cat(field, ".distortion: ", c.distortion_size(),
                                          " values given, need 0 or 5 (k1 k2 p1 p2 k3)"));
  }
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 3; ++col)
      out.K(r, col) = c.k(3 * r + col);
  }
  for (int i = 0; i < c.distortion_size(); ++i)
    out.distortion[static_cast<std::size_t>(i)] = c.distortion(i);
  out.width = c.width_px();
  out.height = c.height_px();
  return out;
}

struct RigSize {
  int width_px, height_px;
  double focal_px, baseline_m;
};

// The simulated rig's numbers with their defaults for 0 (servo_service.proto).
RigSize RigSizeOf(const v1::SimulatedCameras& c) {
  return {c.width_px() == 0 ? 320 : c.width_px(), c.height_px() == 0 ? 240 : c.height_px(),
          c.focal_px() == 0.0 ? 300.0 : c.focal_px(), c.baseline_m() == 0.0 ? 0.1 : c.baseline_m()};
}

absl::Status CheckSide(int value, const std::string& field, int fallback) {
  if (value == 0 || (value >= 32 && value <= 2048)) return absl::OkStatus();
  return absl::InvalidArgumentError(
      Cat(field, " = ", value, ": must lie in [32, 2048] px (0: ", fallback, ")"));
}

}  // namespace

absl::StatusOr<vision::StereoCalibration> CalibrationFromProto(const v1::StereoCalibration& c,
                                                               const std::string& field) {
  vision::StereoCalibration out;
  absl::StatusOr<vision::CameraIntrinsics> left = IntrinsicsFromProto(c.left(), field + ".left");
  if (!left.ok()) return left.status();
  absl::StatusOr<vision::CameraIntrinsics> right = IntrinsicsFromProto(c.right(), field + ".right");
  if (!right.ok()) return right.status();
  out.left = *left;
  out.right = *right;
  if (c.r_size() != 9) {
    return absl::InvalidArgumentError(
        Cat(field, ".r: ", c.r_size(), " values given, need 9 (3 x 3 row-major)"));
  }
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 3; ++col)
      R(r, col) = c.r(3 * r + col);
  }
  absl::StatusOr<Eigen::Vector3d> t = FromProto(c.t_m(), field + ".t_m");
  if (!t.ok()) return t.status();
  out.X_Cr_Cl = Eigen::Isometry3d::Identity();
  out.X_Cr_Cl.linear() = R;
  out.X_Cr_Cl.translation() = *t;
  absl::StatusOr<Eigen::Isometry3d> X_W_Cl =
      FromProto(c.left_camera_pose_in_world(), field + ".left_camera_pose_in_world");
  if (!X_W_Cl.ok()) return X_W_Cl.status();
  out.X_W_Cl = *X_W_Cl;
  if (out.left.width != out.right.width || out.left.height != out.right.height) {
    return absl::InvalidArgumentError(Cat(field, ": left is ", out.left.width, " x ",
                                          out.left.height, " px, right ", out.right.width, " x ",
                                          out.right.height, " px: the cameras must match"));
  }
  if (absl::Status s = vision::ValidateStereoCalibration(out); !s.ok()) {
    return absl::InvalidArgumentError(Cat(field, ": ", s.message()));
  }
  return out;
}

absl::Status CheckSimulatedCameras(const v1::SimulatedCameras& c, const std::string& field) {
  const absl::Status checks[] = {
      CheckSide(c.width_px(), field + ".width_px", 320),
      CheckSide(c.height_px(), field + ".height_px", 240),
      CheckInRange(c.focal_px(), 0.0, 1e5, true, true, field + ".focal_px", "px"),
      CheckInRange(c.baseline_m(), 0.0, 2.0, true, true, field + ".baseline_m", "m"),
      CheckInRange(c.noise_stddev(), 0.0, 50.0, false, false, field + ".noise_stddev",
                   "grey levels"),
      CheckInRange(c.truth_noise_position_m(), 0.0, 0.1, false, false,
                   field + ".truth_noise_position_m", "m"),
      CheckInRange(c.truth_noise_rotation_rad(), 0.0, 1.0, false, false,
                   field + ".truth_noise_rotation_rad", "rad"),
  };
  for (const absl::Status& s : checks) {
    if (!s.ok()) return s;
  }
  return absl::OkStatus();
}

vision::StereoCalibration SimulatedRig(const v1::SimulatedCameras& cameras,
                                       const Eigen::Isometry3d& X_WO,
                                       const std::optional<Eigen::Isometry3d>& X_W_Cl) {
  const RigSize rig = RigSizeOf(cameras);
  if (X_W_Cl) {
    return vision::MakeParallelStereoRig(rig.width_px, rig.height_px, rig.focal_px, rig.baseline_m,
                                         *X_W_Cl);
  }
  // Looking at the object from the side and a little above (OpenCV axes: z forward, y down).
  const Eigen::Vector3d target = X_WO.translation();
  const Eigen::Vector3d eye = target + Eigen::Vector3d(0.0, -0.5, 0.15);
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  // The rig's left camera sits half a baseline to the left, so the pair straddles the view.
  X.translation() = eye - 0.5 * rig.baseline_m * x;
  return vision::MakeParallelStereoRig(rig.width_px, rig.height_px, rig.focal_px, rig.baseline_m,
                                       X);
}

v1::FrameStatus FrameStatusOf(vision::PoseStatus status) {
  switch (status) {
    case vision::PoseStatus::kOk:
      return v1::FRAME_STATUS_OK;
    case vision::PoseStatus::kNoObjectFound:
      return v1::FRAME_STATUS_NO_OBJECT;
    case vision::PoseStatus::kDidNotConverge:
      return v1::FRAME_STATUS_NOT_CONVERGED;
    case vision::PoseStatus::kOutOfView:
      return v1::FRAME_STATUS_OUT_OF_VIEW;
    case vision::PoseStatus::kInvalidInput:
      return v1::FRAME_STATUS_UNDECODABLE;
  }
  return v1::FRAME_STATUS_UNSPECIFIED;
}

RenderedStereoSource::RenderedStereoSource(
    std::unique_ptr<vision::SyntheticStereoRenderer> renderer,
    std::unique_ptr<vision::StereoPoseEstimator> estimator,
    std::shared_ptr<const geometry::ObjectModel> object,
    std::shared_ptr<const hand::BarrettHandModel> hand, const Eigen::Isometry3d& X_WO_prior,
    std::uint64_t seed)
    : renderer_(std::move(renderer)),
      estimator_(std::move(estimator)),
      object_(std::move(object)),
      hand_(std::move(hand)),
      prior_(X_WO_prior),
      seed_(seed) {}

sim::PoseReading RenderedStereoSource::Estimate(const sim::ServoObservation& truth) {
  vision::Scene scene;
  scene.object = object_;
  scene.X_W_O = truth.X_WO;
  scene.hand = vision::HandPose{hand_, truth.joints, truth.X_WH};
  vision::StereoImages images = renderer_->Render(scene, seed_ + 2 * frame_++);
  vision::StereoFrame frame;
  frame.left = std::move(images.left);
  frame.right = std::move(images.right);
  const vision::PoseEstimate estimate = estimator_->Estimate(frame, prior_);
  last_status_ = estimate.status;
  sim::PoseReading r;
  r.ok = estimate.ok();
  r.status = r.ok ? "ok" : Cat(vision::PoseStatusName(estimate.status), ": ", estimate.message);
  r.X_WO = estimate.X_W_O;
  r.residual = estimate.residual_px;
  if (r.ok) prior_ = estimate.X_W_O;
  return r;
}

}  // namespace graspd::service
