// graspd/server/service/servo_stream.cpp: setup, frames and end of one Servo stream.
#include "server/service/servo_stream.h"

#include <cmath>

#include "server/common/strings.h"
#include "server/service/evaluation.h"
#include "server/service/hand_conversion.h"
#include "server/service/planning.h"
#include "server/service/plugin_conversion.h"
#include "server/service/proto_geometry.h"
#include "server/service/servo_vision.h"
#include "server/sim/sim_hand.h"
#include "server/sim/sim_object.h"
#include "server/vision/image.h"

namespace graspd::service {
namespace {

constexpr int kMaxServoStyles = 8;
constexpr double kDefaultServoFriction = 0.8;
constexpr double kStartBackoff_m = 0.08;  // the simulated palm starts this far back

plugin::JointTargets ToTargets(const hand::HandState& s) {
  plugin::JointTargets j;
  j.spread_rad = s.spread;
  j.proximal_rad = s.proximal;
  j.distal_rad = s.distal;
  return j;
}

absl::StatusOr<plugin::ControllerHandle> MakeController(const v1::ControllerSelection& selection,
                                                        const plugin::PluginRegistry& registry,
                                                        plugin::OptionValues& options) {
  const std::string name =
      selection.plugin().empty() ? std::string(kDefaultServoController) : selection.plugin();
  absl::StatusOr<plugin::ControllerHandle> handle = registry.CreateController(name);
  if (!handle.ok()) {
    return absl::Status(handle.status().code(),
                        Cat("setup.controller.plugin: ", handle.status().message()));
  }
  absl::StatusOr<std::map<std::string, plugin::OptionValue>> given =
      FromProto(selection.options(), "setup.controller.options");
  if (!given.ok()) return given.status();
  absl::StatusOr<plugin::OptionValues> validated = handle->ValidateOptions(*given);
  if (!validated.ok()) {
    return absl::InvalidArgumentError(
        Cat("setup.controller.options: ", validated.status().message()));
  }
  options = *std::move(validated);
  return handle;
}

// The image of one side of a frame, with its status on failure.
absl::StatusOr<vision::Image> ImageOf(const v1::StereoImage& image, const std::string& field,
                                      v1::FrameStatus& status) {
  status = v1::FRAME_STATUS_UNDECODABLE;
  if (image.has_raw()) {
    const std::string& raw = image.raw();
    return vision::WrapRawImage(image.width_px(), image.height_px(), image.channels(),
                                std::span<const std::uint8_t>(
                                    reinterpret_cast<const std::uint8_t*>(raw.data()), raw.size()),
                                field);
  }
  if (!image.has_encoded()) return absl::InvalidArgumentError(Cat(field, ": no image data"));
  return vision::DecodeImage(image.encoded(), field);
}

}  // namespace

absl::Status ServoStream::CheckSetup(const v1::ServoSetup& setup, const ServoContext& context) {
  if (absl::Status s = CheckObjectShape(setup.object(), "setup.object"); !s.ok()) return s;
  if (absl::StatusOr<const hand::BarrettHandModel*> hand = context.hands.Find(setup.hand_preset());
      !hand.ok()) {
    return hand.status();
  }
  if (setup.styles_size() > kMaxServoStyles) {
    return absl::InvalidArgumentError(
        Cat("setup.styles: ", setup.styles_size(), " given, at most ", kMaxServoStyles));
  }
  if (absl::StatusOr<std::vector<PreparedStyle>> styles =
          PrepareStyles(setup.styles(), context.registry);
      !styles.ok()) {
    return absl::Status(styles.status().code(), Cat("setup.", styles.status().message()));
  }
  plugin::OptionValues options;
  if (absl::StatusOr<plugin::ControllerHandle> c =
          MakeController(setup.controller(), context.registry, options);
      !c.ok()) {
    return c.status();
  }
  if (absl::StatusOr<double> mu = CheckFriction(setup.friction_coefficient(), kDefaultServoFriction,
                                                "setup.friction_coefficient");
      !mu.ok()) {
    return mu.status();
  }
  switch (setup.cameras_case()) {
    case v1::ServoSetup::kCalibration:
      if (absl::StatusOr<vision::StereoCalibration> c =
              CalibrationFromProto(setup.calibration(), "setup.calibration");
          !c.ok()) {
        return c.status();
      }
      break;
    case v1::ServoSetup::kSimulated: {
      const v1::SimulatedCameras& s = setup.simulated();
      if (!setup.has_object_pose_in_world()) {
        return absl::InvalidArgumentError(
            "setup.object_pose_in_world: required with simulated cameras (where the object "
            "stands)");
      }
      if (!(s.truth_noise_position_m() >= 0.0 && s.truth_noise_position_m() <= 0.1) ||
          !(s.truth_noise_rotation_rad() >= 0.0 && s.truth_noise_rotation_rad() <= 1.0)) {
        return absl::InvalidArgumentError(
            "setup.simulated: truth_noise_position_m must lie in [0, 0.1] and "
            "truth_noise_rotation_rad in [0, 1]");
      }
      if (setup.max_frames() < 0 || setup.max_frames() > 100000) {
        return absl::InvalidArgumentError(
            Cat("setup.max_frames = ", setup.max_frames(), ": must lie in [0, 100000] (0: 900)"));
      }
      if (!(setup.control_period_s() >= 0.0 && setup.control_period_s() <= 0.1)) {
        return absl::InvalidArgumentError(Cat("setup.control_period_s = ", setup.control_period_s(),
                                              ": must lie in [0, 0.1] (0: 1/60)"));
      }
      break;
    }
    default:
      return absl::InvalidArgumentError(
          "setup.cameras: give a calibration (client cameras) or simulated cameras");
  }
  if (setup.has_object_pose_in_world()) {
    if (absl::StatusOr<Eigen::Isometry3d> p =
            FromProto(setup.object_pose_in_world(), "setup.object_pose_in_world");
        !p.ok()) {
      return p.status();
    }
  }
  if (setup.has_palm_pose_in_world()) {
    if (absl::StatusOr<Eigen::Isometry3d> p =
            FromProto(setup.palm_pose_in_world(), "setup.palm_pose_in_world");
        !p.ok()) {
      return p.status();
    }
  }
  return absl::OkStatus();
}

absl::Status ServoStream::Setup(const v1::ServoSetup& setup, const ServoContext& context,
                                const std::atomic<bool>* cancelled) {
  if (absl::Status s = CheckSetup(setup, context); !s.ok()) return s;
  hand_ = *context.hands.Find(setup.hand_preset());
  absl::StatusOr<std::shared_ptr<const BuiltObject>> object =
      ResolveObject(setup.object(), context.objects, context.limits, "setup.object");
  if (!object.ok()) return object.status();
  const double mu = *CheckFriction(setup.friction_coefficient(), kDefaultServoFriction,
                                   "setup.friction_coefficient");
  std::vector<PreparedStyle> styles = *PrepareStyles(setup.styles(), context.registry);
  for (std::size_t i = 0; i < styles.size(); ++i) {
    absl::StatusOr<StyleRun> run =
        RunStyle(styles[i], **object, *hand_, mu, setup.seed() + 7919 * i, cancelled);
    if (!run.ok()) return run.status();
    std::vector<plugin::ControllerTarget> t =
        TargetsFromCandidates(styles[i].handle.info().name, run->candidates);
    targets_.insert(targets_.end(), t.begin(), t.end());
  }
  if (targets_.empty()) {
    return absl::FailedPreconditionError(
        "setup.styles: no style planned a reachable grasp of this object: nothing to servo to");
  }
  absl::StatusOr<plugin::ControllerHandle> controller =
      MakeController(setup.controller(), context.registry, options_);
  if (!controller.ok()) return controller.status();
  std::optional<Eigen::Isometry3d> X_WO;
  if (setup.has_object_pose_in_world()) X_WO = *FromProto(setup.object_pose_in_world(), "");
  if (setup.has_palm_pose_in_world()) X_WH_ = *FromProto(setup.palm_pose_in_world(), "");

  if (setup.cameras_case() == v1::ServoSetup::kCalibration) {
    const vision::StereoCalibration calibration =
        *CalibrationFromProto(setup.calibration(), "setup.calibration");
    absl::StatusOr<std::unique_ptr<vision::StereoPoseEstimator>> estimator =
        vision::StereoPoseEstimator::Create(calibration, (*object)->model);
    if (!estimator.ok()) return estimator.status();
    estimator_ = *std::move(estimator);
    prior_ = X_WO;
    controller_ = std::make_unique<plugin::ControllerHandle>(*std::move(controller));
    return absl::OkStatus();
  }

  // Simulated cameras: the Bullet scene and the pose source.
  if (!(*object)->model->is_closed()) {
    return absl::InvalidArgumentError(
        "setup.object: an open surface has no volume to simulate; simulated cameras need a "
        "closed object");
  }
  const v1::SimulatedCameras& cams = setup.simulated();
  sim::ServoSetup world;
  try {
    sim::SimObjectOptions object_options;
    object_options.mass_kg = (*object)->mass_kg;
    world.object = sim::SimObject::Create((*object)->model, object_options);
    world.hand = sim::SimHand::Create(*hand_);
  } catch (const std::invalid_argument& e) {
    return absl::InvalidArgumentError(Cat("setup.object: ", e.what()));
  }
  world.X_WO = *X_WO;
  world.X_WH = setup.has_palm_pose_in_world()
                   ? X_WH_
                   : Eigen::Isometry3d(*X_WO * targets_.front().M_HO.Reverse().ToIsometry() *
                                       Eigen::Translation3d(0.0, 0.0, -kStartBackoff_m));
  world.settings.object_friction = mu;
  if (setup.control_period_s() > 0.0) world.settings.control_period_s = setup.control_period_s();
  ServoLoopSettings loop;
  if (setup.max_frames() > 0) loop.max_frames = setup.max_frames();
  std::unique_ptr<sim::PoseSource> source;
  if (cams.use_truth()) {
    source = std::make_unique<sim::TruthPlusNoise>(cams.truth_noise_position_m(),
                                                   cams.truth_noise_rotation_rad(), setup.seed());
  } else {
    absl::StatusOr<vision::StereoCalibration> rig = SimulatedRig(
        cams, *X_WO, cams.has_left_camera_pose_in_world(),
        cams.has_left_camera_pose_in_world() ? *FromProto(cams.left_camera_pose_in_world(), "")
                                             : Eigen::Isometry3d::Identity());
    if (!rig.ok()) return rig.status();
    vision::RenderOptions render;
    render.noise_stddev = cams.noise_stddev();
    auto renderer = std::make_unique<vision::SyntheticStereoRenderer>(*rig, render);
    absl::StatusOr<std::unique_ptr<vision::StereoPoseEstimator>> estimator =
        vision::StereoPoseEstimator::Create(*rig, (*object)->model);
    if (!estimator.ok()) return estimator.status();
    source = std::make_unique<RenderedStereoSource>(
        std::move(renderer), *std::move(estimator), (*object)->model,
        std::make_shared<const hand::BarrettHandModel>(*hand_), *X_WO, setup.seed());
  }
  try {
    servo_ = std::make_unique<SimulatedServo>(world, targets_, *std::move(controller), options_,
                                              std::move(source), loop);
  } catch (const std::invalid_argument& e) {
    return absl::InvalidArgumentError(Cat("setup: ", e.what()));
  }
  return absl::OkStatus();
}

v1::ServoFrameResult ServoStream::Frame(const v1::ServoFrame& frame) {
  v1::ServoFrameResult result;
  result.set_frame(frames_++);
  result.set_timestamp_s(frame.timestamp_s());
  result =
      servo_ ? SimulatedFrame(frame, std::move(result)) : ClientFrame(frame, std::move(result));
  if (result.status() == v1::FRAME_STATUS_OK) ++frames_ok_;
  return result;
}

void ServoStream::RunLift() {
  if (outcome_ || !servo_) return;
  absl::StatusOr<sim::ServoOutcome> o = servo_->Finish();
  if (o.ok()) outcome_ = *o;
}

v1::ServoFrameResult ServoStream::SimulatedFrame(const v1::ServoFrame& frame,
                                                 v1::ServoFrameResult result) {
  if (!frame.step_simulated()) {
    result.set_status(v1::FRAME_STATUS_WRONG_SOURCE);
    result.set_message("this stream's cameras are simulated: send step_simulated, not images");
    return result;
  }
  if (outcome_) {
    result.set_status(v1::FRAME_STATUS_AFTER_END);
    result.set_message("the grasp has ended (the lift check ran); close the stream");
    result.set_done(true);
    return result;
  }
  absl::StatusOr<ServoFrameReport> r = servo_->Step();
  if (!r.ok()) {
    result.set_status(v1::FRAME_STATUS_UNSPECIFIED);
    result.set_message(std::string(r.status().message()));
    return result;
  }
  if (r->pose.ok) {
    result.set_status(v1::FRAME_STATUS_OK);
    *result.mutable_object_pose_in_world() = ToProto(r->pose.X_WO);
    result.set_residual_px(r->pose.residual);
  } else {
    const std::string& s = r->pose.status;
    result.set_status(s.rfind("out of view", 0) == 0        ? v1::FRAME_STATUS_OUT_OF_VIEW
                      : s.rfind("no object", 0) == 0        ? v1::FRAME_STATUS_NO_OBJECT
                      : s.rfind("did not converge", 0) == 0 ? v1::FRAME_STATUS_NOT_CONVERGED
                                                            : v1::FRAME_STATUS_UNDECODABLE);
    result.set_message(s);
  }
  if (r->controlled) {
    const plugin::ControllerTarget& t = targets_[static_cast<std::size_t>(r->chosen_target)];
    result.set_chosen_style(r->style);
    result.set_chosen_target(r->chosen_target);
    result.set_pose_error(r->pose_error);
    *result.mutable_target_object_pose_in_palm() = ToProto(t.M_HO.ToIsometry());
    *result.mutable_target_joints() = ToProto(t.joints);
    *result.mutable_desired_joints() = ToProto(r->desired);
    *result.mutable_joint_velocity_rad_s() = ToProto(r->velocity_rad_s);
  }
  *result.mutable_palm_command_in_world() = ToProto(r->X_WH_command);
  *result.mutable_true_object_pose_in_world() = ToProto(r->truth.X_WO);
  *result.mutable_actual_joints() = ToProto(r->truth.joints);
  result.set_contact_links(r->truth.contact_links);
  result.set_done(r->done);
  if (r->done) RunLift();
  return result;
}

v1::ServoFrameResult ServoStream::ClientFrame(const v1::ServoFrame& frame,
                                              v1::ServoFrameResult result) {
  if (!frame.has_images()) {
    result.set_status(v1::FRAME_STATUS_WRONG_SOURCE);
    result.set_message("this stream's cameras are the client's: send images");
    return result;
  }
  const std::string field = Cat("frame ", result.frame());
  vision::StereoFrame stereo;
  v1::FrameStatus status = v1::FRAME_STATUS_OK;
  absl::StatusOr<vision::Image> left = ImageOf(frame.images().left(), field + " left", status);
  if (!left.ok()) {
    result.set_status(status);
    result.set_message(std::string(left.status().message()));
    return result;
  }
  absl::StatusOr<vision::Image> right = ImageOf(frame.images().right(), field + " right", status);
  if (!right.ok()) {
    result.set_status(status);
    result.set_message(std::string(right.status().message()));
    return result;
  }
  const vision::StereoCalibration* calibration = &estimator_->calibration();
  if (frame.images().has_calibration()) {
    absl::StatusOr<vision::StereoCalibration> c =
        CalibrationFromProto(frame.images().calibration(), field + " calibration");
    if (!c.ok()) {
      result.set_status(v1::FRAME_STATUS_BAD_CALIBRATION);
      result.set_message(std::string(c.status().message()));
      return result;
    }
    stereo.calibration = *c;
    calibration = &*stereo.calibration;
  }
  for (const vision::Image* image : {&*left, &*right}) {
    if (image->width != calibration->image_width() ||
        image->height != calibration->image_height()) {
      result.set_status(v1::FRAME_STATUS_WRONG_SIZE);
      result.set_message(Cat(field, ": image is ", image->width, " x ", image->height,
                             " px, the calibration says ", calibration->image_width(), " x ",
                             calibration->image_height(), " px"));
      return result;
    }
  }
  stereo.left = *std::move(left);
  stereo.right = *std::move(right);
  const vision::PoseEstimate estimate = estimator_->Estimate(stereo, prior_);
  result.set_residual_px(estimate.residual_px);
  if (!estimate.ok()) {
    result.set_status(FrameStatusOf(estimate.status));
    result.set_message(estimate.message.empty()
                           ? std::string(vision::PoseStatusName(estimate.status))
                           : estimate.message);
    return result;
  }
  prior_ = estimate.X_W_O;
  result.set_status(v1::FRAME_STATUS_OK);
  *result.mutable_object_pose_in_world() = ToProto(estimate.X_W_O);

  // The controller on the frame's hand (or the last command's joints and the setup's palm).
  Eigen::Isometry3d X_WH = X_WH_;
  if (frame.has_palm_pose_in_world()) {
    absl::StatusOr<Eigen::Isometry3d> p = FromProto(frame.palm_pose_in_world(), field + " palm");
    if (p.ok()) X_WH = *p;
  }
  plugin::JointTargets actual = last_joints_;
  if (frame.has_joints()) {
    absl::StatusOr<hand::HandState> s = FromProto(frame.joints(), *hand_, field + " joints");
    if (s.ok()) actual = ToTargets(*s);
  }
  plugin::ControlInput in;
  in.hand = hand_;
  in.M_HO_estimated = cga::Motor::FromIsometry(X_WH.inverse() * estimate.X_W_O);
  in.joints_actual = actual;
  in.targets = targets_;
  in.dt_s = has_timestamp_ ? std::max(0.0, frame.timestamp_s() - last_timestamp_s_) : 0.0;
  in.options = options_;
  last_timestamp_s_ = frame.timestamp_s();
  has_timestamp_ = true;
  absl::StatusOr<plugin::ControlOutput> out = controller_->Step(in);
  if (!out.ok() || out->chosen_target < 0 ||
      out->chosen_target >= static_cast<int>(targets_.size())) {
    result.set_message(out.ok() ? "the controller chose no valid target"
                                : std::string(out.status().message()));
    return result;
  }
  const plugin::ControllerTarget& t = targets_[static_cast<std::size_t>(out->chosen_target)];
  result.set_chosen_style(t.style);
  result.set_chosen_target(out->chosen_target);
  result.set_pose_error(out->pose_error);
  *result.mutable_target_object_pose_in_palm() = ToProto(t.M_HO.ToIsometry());
  *result.mutable_target_joints() = ToProto(t.joints);
  *result.mutable_desired_joints() = ToProto(out->joints_desired);
  *result.mutable_joint_velocity_rad_s() = ToProto(out->joint_velocity_rad_s);
  last_joints_ = out->joints_desired;
  return result;
}

v1::ServoEnd ServoStream::End() {
  v1::ServoEnd end;
  end.set_frames(frames_);
  end.set_frames_ok(frames_ok_);
  if (servo_) {
    RunLift();
    if (outcome_) {
      end.set_outcome(OutcomeToProto(outcome_->outcome));
      end.set_reason(outcome_->reason);
      end.set_max_slip_m(outcome_->max_slip_m);
      end.set_max_rotation_rad(outcome_->max_rotation_rad);
      end.set_simulated_time_s(outcome_->simulated_time_s);
    }
  } else {
    end.set_reason("client cameras: the grasp's outcome is the client's to judge");
  }
  return end;
}

}  // namespace graspd::service
