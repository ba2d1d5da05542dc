// graspd/server/service/servo_stream.cpp: setup, frames and end of one Servo stream.
#include "server/service/servo_stream.h"

#include <cmath>
#include <variant>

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

// A frame's failure: its status and the message naming the field.
struct FrameError {
  v1::FrameStatus status;
  std::string message;
};

FrameError Undecodable(const absl::Status& s) {
  return {v1::FRAME_STATUS_UNDECODABLE, std::string(s.message())};
}

FrameError WrongSize(const std::string& field, std::int64_t width, std::int64_t height,
                     const vision::StereoCalibration& calibration) {
  return {v1::FRAME_STATUS_WRONG_SIZE,
          Cat(field, ": image is ", width, " x ", height, " px, the calibration says ",
              calibration.image_width(), " x ", calibration.image_height(), " px")};
}

// One side of a frame, of the calibration's size. An encoded image's size is read from its
// header and compared before decoding, so a few bytes declaring a huge image cost nothing.
std::variant<vision::Image, FrameError> ImageOf(const v1::StereoImage& image,
                                                const std::string& field,
                                                const vision::StereoCalibration& calibration) {
  absl::StatusOr<vision::Image> decoded;
  if (image.has_raw()) {
    const std::string& raw = image.raw();
    decoded =
        vision::WrapRawImage(image.width_px(), image.height_px(), image.channels(),
                             std::span<const std::uint8_t>(
                                 reinterpret_cast<const std::uint8_t*>(raw.data()), raw.size()),
                             field);
  } else if (image.has_encoded()) {
    const absl::StatusOr<vision::EncodedImageSize> size =
        vision::ReadEncodedImageSize(image.encoded(), field);
    if (!size.ok()) return Undecodable(size.status());
    if (size->width != calibration.image_width() || size->height != calibration.image_height()) {
      return WrongSize(field, size->width, size->height, calibration);
    }
    decoded = vision::DecodeImage(image.encoded(), field);
  } else {
    return FrameError{v1::FRAME_STATUS_UNDECODABLE, Cat(field, ": no image data")};
  }
  if (!decoded.ok()) return Undecodable(decoded.status());
  if (decoded->width != calibration.image_width() ||
      decoded->height != calibration.image_height()) {
    return WrongSize(field, decoded->width, decoded->height, calibration);
  }
  return *std::move(decoded);
}

}  // namespace

// What ValidateSetup proved about a setup: Setup builds from these checked values and never
// re-reads (let alone dereferences) a conversion of the request.
struct CheckedServoSetup {
  const hand::BarrettHandModel* hand = nullptr;
  std::vector<PreparedStyle> styles;
  std::optional<plugin::ControllerHandle> controller;
  plugin::OptionValues controller_options;
  double friction = kDefaultServoFriction;
  std::optional<Eigen::Isometry3d> X_WO;                 // the object at the start
  std::optional<Eigen::Isometry3d> X_WH;                 // the palm at the start
  std::optional<vision::StereoCalibration> calibration;  // client cameras
  std::optional<Eigen::Isometry3d> X_W_Cl;               // simulated cameras, when given
};

namespace {

absl::StatusOr<std::optional<Eigen::Isometry3d>> PoseIfSet(bool has, const v1::Pose& pose,
                                                           const std::string& field) {
  if (!has) return std::nullopt;
  absl::StatusOr<Eigen::Isometry3d> X = FromProto(pose, field);
  if (!X.ok()) return X.status();
  return std::optional<Eigen::Isometry3d>(*X);
}

absl::Status CheckSimulatedSetup(const v1::ServoSetup& setup) {
  if (!setup.has_object_pose_in_world()) {
    return absl::InvalidArgumentError(
        "setup.object_pose_in_world: required with simulated cameras (where the object stands)");
  }
  if (setup.max_frames() < 0 || setup.max_frames() > 100000) {
    return absl::InvalidArgumentError(
        Cat("setup.max_frames = ", setup.max_frames(), ": must lie in [0, 100000] (0: 900)"));
  }
  if (!(setup.control_period_s() >= 0.0 && setup.control_period_s() <= 0.1)) {
    return absl::InvalidArgumentError(Cat("setup.control_period_s = ", setup.control_period_s(),
                                          ": must lie in [0, 0.1] (0: 1/60)"));
  }
  return CheckSimulatedCameras(setup.simulated(), "setup.simulated");
}

// The cameras of either kind: the client's calibration, or the simulated rig's settings.
absl::Status CheckCameras(const v1::ServoSetup& setup, CheckedServoSetup& out) {
  switch (setup.cameras_case()) {
    case v1::ServoSetup::kCalibration: {
      absl::StatusOr<vision::StereoCalibration> c =
          CalibrationFromProto(setup.calibration(), "setup.calibration");
      if (!c.ok()) return c.status();
      out.calibration = *std::move(c);
      return absl::OkStatus();
    }
    case v1::ServoSetup::kSimulated: {
      if (absl::Status s = CheckSimulatedSetup(setup); !s.ok()) return s;
      const v1::SimulatedCameras& cams = setup.simulated();
      absl::StatusOr<std::optional<Eigen::Isometry3d>> X_W_Cl =
          PoseIfSet(cams.has_left_camera_pose_in_world(), cams.left_camera_pose_in_world(),
                    "setup.simulated.left_camera_pose_in_world");
      if (!X_W_Cl.ok()) return X_W_Cl.status();
      out.X_W_Cl = *X_W_Cl;
      return absl::OkStatus();
    }
    case v1::ServoSetup::CAMERAS_NOT_SET:
      break;
  }
  return absl::InvalidArgumentError(
      "setup.cameras: give a calibration (client cameras) or simulated cameras");
}

// Every check that needs no geometry, with the values it converted (servo_service.proto's codes).
absl::StatusOr<CheckedServoSetup> ValidateSetup(const v1::ServoSetup& setup,
                                                const ServoContext& context) {
  CheckedServoSetup out;
  if (absl::Status s = CheckObjectShape(setup.object(), "setup.object"); !s.ok()) return s;
  absl::StatusOr<const hand::BarrettHandModel*> hand = context.hands.Find(setup.hand_preset());
  if (!hand.ok()) return hand.status();
  out.hand = *hand;
  if (setup.styles_size() > kMaxServoStyles) {
    return absl::InvalidArgumentError(
        Cat("setup.styles: ", setup.styles_size(), " given, at most ", kMaxServoStyles));
  }
  absl::StatusOr<std::vector<PreparedStyle>> styles =
      PrepareStyles(setup.styles(), context.registry);
  if (!styles.ok()) {
    return absl::Status(styles.status().code(), Cat("setup.", styles.status().message()));
  }
  out.styles = *std::move(styles);
  absl::StatusOr<plugin::ControllerHandle> controller =
      MakeController(setup.controller(), context.registry, out.controller_options);
  if (!controller.ok()) return controller.status();
  out.controller.emplace(*std::move(controller));
  absl::StatusOr<double> mu = CheckFriction(setup.friction_coefficient(), kDefaultServoFriction,
                                            "setup.friction_coefficient");
  if (!mu.ok()) return mu.status();
  out.friction = *mu;
  if (absl::Status s = CheckCameras(setup, out); !s.ok()) return s;
  absl::StatusOr<std::optional<Eigen::Isometry3d>> X_WO = PoseIfSet(
      setup.has_object_pose_in_world(), setup.object_pose_in_world(), "setup.object_pose_in_world");
  if (!X_WO.ok()) return X_WO.status();
  out.X_WO = *X_WO;
  absl::StatusOr<std::optional<Eigen::Isometry3d>> X_WH = PoseIfSet(
      setup.has_palm_pose_in_world(), setup.palm_pose_in_world(), "setup.palm_pose_in_world");
  if (!X_WH.ok()) return X_WH.status();
  out.X_WH = *X_WH;
  return out;
}

}  // namespace

absl::Status ServoStream::CheckSetup(const v1::ServoSetup& setup, const ServoContext& context) {
  return ValidateSetup(setup, context).status();
}

absl::Status ServoStream::Setup(const v1::ServoSetup& setup, const ServoContext& context,
                                const std::atomic<bool>* cancelled) {
  absl::StatusOr<CheckedServoSetup> checked = ValidateSetup(setup, context);
  if (!checked.ok()) return checked.status();
  hand_ = checked->hand;
  options_ = checked->controller_options;
  absl::StatusOr<std::shared_ptr<const BuiltObject>> object =
      ResolveObject(setup.object(), context.objects, context.limits, "setup.object");
  if (!object.ok()) return object.status();
  for (std::size_t i = 0; i < checked->styles.size(); ++i) {
    const PreparedStyle& style = checked->styles[i];
    absl::StatusOr<StyleRun> run =
        RunStyle(style, **object, *hand_, checked->friction, setup.seed() + 7919 * i, cancelled);
    if (!run.ok()) return run.status();
    std::vector<plugin::ControllerTarget> t =
        TargetsFromCandidates(style.handle.info().name, run->candidates);
    targets_.insert(targets_.end(), t.begin(), t.end());
  }
  if (targets_.empty()) {
    return absl::FailedPreconditionError(
        "setup.styles: no style planned a reachable grasp of this object: nothing to servo to");
  }
  if (checked->X_WH) X_WH_ = *checked->X_WH;
  if (checked->calibration) return SetupClientCameras(*std::move(checked), (*object)->model);
  return SetupSimulatedCameras(setup, *std::move(checked), **object);
}

absl::Status ServoStream::SetupClientCameras(CheckedServoSetup&& checked,
                                             std::shared_ptr<const geometry::ObjectModel> model) {
  absl::StatusOr<std::unique_ptr<vision::StereoPoseEstimator>> estimator =
      vision::StereoPoseEstimator::Create(*checked.calibration, std::move(model));
  if (!estimator.ok()) return estimator.status();
  estimator_ = *std::move(estimator);
  prior_ = checked.X_WO;
  controller_ = std::make_unique<plugin::ControllerHandle>(*std::move(checked.controller));
  return absl::OkStatus();
}

// The Bullet scene and the pose source. CheckSimulatedSetup made X_WO required.
absl::Status ServoStream::SetupSimulatedCameras(const v1::ServoSetup& setup,
                                                CheckedServoSetup&& checked,
                                                const BuiltObject& object) {
  if (!object.model->is_closed()) {
    return absl::InvalidArgumentError(
        "setup.object: an open surface has no volume to simulate; simulated cameras need a "
        "closed object");
  }
  const Eigen::Isometry3d X_WO = checked.X_WO.value_or(Eigen::Isometry3d::Identity());
  const v1::SimulatedCameras& cams = setup.simulated();
  sim::ServoSetup world;
  try {
    sim::SimObjectOptions object_options;
    object_options.mass_kg = object.mass_kg;
    world.object = sim::SimObject::Create(object.model, object_options);
    world.hand = sim::SimHand::Create(*hand_);
  } catch (const std::invalid_argument& e) {
    return absl::InvalidArgumentError(Cat("setup.object: ", e.what()));
  }
  world.X_WO = X_WO;
  world.X_WH = checked.X_WH
                   ? *checked.X_WH
                   : Eigen::Isometry3d(X_WO * targets_.front().M_HO.Reverse().ToIsometry() *
                                       Eigen::Translation3d(0.0, 0.0, -kStartBackoff_m));
  world.settings.object_friction = checked.friction;
  if (setup.control_period_s() > 0.0) world.settings.control_period_s = setup.control_period_s();
  ServoLoopSettings loop;
  if (setup.max_frames() > 0) loop.max_frames = setup.max_frames();
  std::unique_ptr<sim::PoseSource> source;
  if (cams.use_truth()) {
    source = std::make_unique<sim::TruthPlusNoise>(cams.truth_noise_position_m(),
                                                   cams.truth_noise_rotation_rad(), setup.seed());
  } else {
    const vision::StereoCalibration rig = SimulatedRig(cams, X_WO, checked.X_W_Cl);
    vision::RenderOptions render;
    render.noise_stddev = cams.noise_stddev();
    auto renderer = std::make_unique<vision::SyntheticStereoRenderer>(rig, render);
    absl::StatusOr<std::unique_ptr<vision::StereoPoseEstimator>> estimator =
        vision::StereoPoseEstimator::Create(rig, object.model);
    if (!estimator.ok()) return estimator.status();
    source = std::make_unique<RenderedStereoSource>(
        std::move(renderer), *std::move(estimator), object.model,
        std::make_shared<const hand::BarrettHandModel>(*hand_), X_WO, setup.seed());
  }
  try {
    servo_ = std::make_unique<SimulatedServo>(world, targets_, *std::move(checked.controller),
                                              options_, std::move(source), loop);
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
  if (!r.ok()) {  // the loop has finished
    result.set_status(v1::FRAME_STATUS_AFTER_END);
    result.set_message(std::string(r.status().message()));
    return result;
  }
  if (r->pose.ok) {
    result.set_status(r->control_error.empty() ? v1::FRAME_STATUS_OK
                                               : v1::FRAME_STATUS_CONTROL_FAILED);
    result.set_message(r->control_error);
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

std::variant<ServoStream::HandAtFrame, std::string> ServoStream::HandOf(
    const v1::ServoFrame& frame, const std::string& field) const {
  HandAtFrame hand{X_WH_, last_joints_};
  if (frame.has_palm_pose_in_world()) {
    absl::StatusOr<Eigen::Isometry3d> p =
        FromProto(frame.palm_pose_in_world(), field + " palm_pose_in_world");
    if (!p.ok()) return std::string(p.status().message());
    hand.X_WH = *p;
  }
  if (frame.has_joints()) {
    absl::StatusOr<hand::HandState> s = FromProto(frame.joints(), *hand_, field + " joints");
    if (!s.ok()) return std::string(s.status().message());
    hand.joints = ToTargets(*s);
  }
  return hand;
}

v1::ServoFrameResult ServoStream::ClientFrame(const v1::ServoFrame& frame,
                                              v1::ServoFrameResult result) {
  if (!frame.has_images()) {
    result.set_status(v1::FRAME_STATUS_WRONG_SOURCE);
    result.set_message("this stream's cameras are the client's: send images");
    return result;
  }
  const auto fail = [&result](v1::FrameStatus status, std::string message) {
    result.set_status(status);
    result.set_message(std::move(message));
    return result;
  };
  const std::string field = Cat("frame ", result.frame());
  // The frame's hand first: a bad pose or joint state makes the frame unusable, whatever the
  // images show, and it must not be replaced silently by the last good one.
  std::variant<HandAtFrame, std::string> hand = HandOf(frame, field);
  if (const std::string* bad = std::get_if<std::string>(&hand)) {
    return fail(v1::FRAME_STATUS_UNDECODABLE, *bad);
  }
  vision::StereoFrame stereo;
  if (frame.images().has_calibration()) {
    absl::StatusOr<vision::StereoCalibration> c =
        CalibrationFromProto(frame.images().calibration(), field + " calibration");
    if (!c.ok()) return fail(v1::FRAME_STATUS_BAD_CALIBRATION, std::string(c.status().message()));
    stereo.calibration = *std::move(c);
  }
  const vision::StereoCalibration& calibration =
      stereo.calibration ? *stereo.calibration : estimator_->calibration();
  std::variant<vision::Image, FrameError> left =
      ImageOf(frame.images().left(), field + " left", calibration);
  if (const FrameError* e = std::get_if<FrameError>(&left)) return fail(e->status, e->message);
  std::variant<vision::Image, FrameError> right =
      ImageOf(frame.images().right(), field + " right", calibration);
  if (const FrameError* e = std::get_if<FrameError>(&right)) return fail(e->status, e->message);
  stereo.left = std::get<vision::Image>(std::move(left));
  stereo.right = std::get<vision::Image>(std::move(right));
  const vision::PoseEstimate estimate = estimator_->Estimate(stereo, prior_);
  result.set_residual_px(estimate.residual_px);
  if (!estimate.ok()) {
    return fail(FrameStatusOf(estimate.status),
                estimate.message.empty() ? std::string(vision::PoseStatusName(estimate.status))
                                         : estimate.message);
  }
  prior_ = estimate.X_W_O;
  result.set_status(v1::FRAME_STATUS_OK);
  *result.mutable_object_pose_in_world() = ToProto(estimate.X_W_O);
  Control(frame, std::get<HandAtFrame>(hand), estimate.X_W_O, result);
  return result;
}

// The controller on the frame's hand (or the last command's joints and the setup's palm).
void ServoStream::Control(const v1::ServoFrame& frame, const HandAtFrame& hand,
                          const Eigen::Isometry3d& X_WO, v1::ServoFrameResult& result) {
  plugin::ControlInput in;
  in.hand = hand_;
  in.M_HO_estimated = cga::Motor::FromIsometry(hand.X_WH.inverse() * X_WO);
  in.joints_actual = hand.joints;
  in.targets = targets_;
  in.dt_s = has_timestamp_ ? std::max(0.0, frame.timestamp_s() - last_timestamp_s_) : 0.0;
  in.options = options_;
  last_timestamp_s_ = frame.timestamp_s();
  has_timestamp_ = true;
  absl::StatusOr<plugin::ControlOutput> out = controller_->Step(in);
  if (std::string failure = ControlFailure(out, *controller_, targets_.size()); !failure.empty()) {
    // The pose stands (object_pose_in_world is set); there is no command for this frame.
    result.set_status(v1::FRAME_STATUS_CONTROL_FAILED);
    result.set_message(std::move(failure));
    return;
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
