// graspd/client/commands_servo.cpp: `graspctl servo DIR` streams a recorded stereo folder
// (formats/stereo-stream.md) to graspd.v1.ServoService and prints one JSON line per frame;
// `graspctl servo --simulated` runs the closed loop in the server's Bullet world.
//
// Output (stdout, JSON Lines): per frame {"frame", "t_s", "status", "message", "X_W_O" (16
// numbers, row-major, as truth.jsonl), "residual_px", "chosen_style", "pose_error",
// "joint_velocity_rad_s"}; then one {"end": {...}} line. Exit codes: exit_codes.h.
#include <grpcpp/grpcpp.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "client/commands.h"
#include "client/exit_codes.h"
#include "client/proto_json.h"
#include "client/request_parts.h"
#include "client/servo_scene.h"
#include "graspd/v1/grasp_service.grpc.pb.h"
#include "graspd/v1/servo_service.grpc.pb.h"
#include "server/common/strings.h"
#include "server/vision/object_description.h"
#include "server/vision/stereo_calibration.h"
#include "server/vision/stereo_stream.h"

namespace graspd::client {
namespace {

namespace fs = std::filesystem;
constexpr double kServoTimeout_s = 3600.0;
constexpr double kDefaultFrameRate_hz = 30.0;  // for streams without truth timestamps

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError(Cat("cannot read ", path.string()));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

v1::Pose PoseToProto(const Eigen::Isometry3d& X) {
  v1::Pose p;
  p.mutable_position_m()->set_x(X.translation().x());
  p.mutable_position_m()->set_y(X.translation().y());
  p.mutable_position_m()->set_z(X.translation().z());
  const Eigen::Quaterniond q(X.linear());
  p.mutable_orientation()->set_w(q.w());
  p.mutable_orientation()->set_x(q.x());
  p.mutable_orientation()->set_y(q.y());
  p.mutable_orientation()->set_z(q.z());
  return p;
}

v1::CameraIntrinsics ToProto(const vision::CameraIntrinsics& c) {
  v1::CameraIntrinsics out;
  out.set_width_px(c.width);
  out.set_height_px(c.height);
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 3; ++col)
      out.add_k(c.K(r, col));
  }
  for (double d : c.distortion)
    out.add_distortion(d);
  return out;
}

v1::StereoCalibration ToProto(const vision::StereoCalibration& c) {
  v1::StereoCalibration out;
  *out.mutable_left() = ToProto(c.left);
  *out.mutable_right() = ToProto(c.right);
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 3; ++col)
      out.add_r(c.X_Cr_Cl.linear()(r, col));
  }
  out.mutable_t_m()->set_x(c.X_Cr_Cl.translation().x());
  out.mutable_t_m()->set_y(c.X_Cr_Cl.translation().y());
  out.mutable_t_m()->set_z(c.X_Cr_Cl.translation().z());
  *out.mutable_left_camera_pose_in_world() = PoseToProto(c.X_W_Cl);
  return out;
}

v1::ObjectSpec ObjectOf(const vision::ObjectDescription& d, const fs::path& dir) {
  v1::ObjectSpec spec;
  v1::Primitive* p = spec.mutable_primitive();
  switch (d.type) {
    case vision::ObjectType::kCylinder:
    case vision::ObjectType::kDisk:
      p->mutable_cylinder()->set_radius_m(d.radius_m);
      p->mutable_cylinder()->set_height_m(d.height_m);
      break;
    case vision::ObjectType::kBox:
      p->mutable_box()->mutable_size_m()->set_x(d.size_m.x());
      p->mutable_box()->mutable_size_m()->set_y(d.size_m.y());
      p->mutable_box()->mutable_size_m()->set_z(d.size_m.z());
      break;
    case vision::ObjectType::kSphere:
      p->mutable_sphere()->set_radius_m(d.radius_m);
      break;
    case vision::ObjectType::kMesh: {
      v1::MeshData* mesh = spec.mutable_mesh();
      mesh->set_data(ReadBytes(dir / d.file));
      mesh->set_scale_to_m(d.scale);
      break;
    }
  }
  return spec;
}

nlohmann::json PoseJson(const v1::Pose& p) {
  const Eigen::Quaterniond q(p.orientation().w(), p.orientation().x(), p.orientation().y(),
                             p.orientation().z());
  Eigen::Matrix4d X = Eigen::Matrix4d::Identity();
  X.block<3, 3>(0, 0) =
      q.norm() > 0.0 ? q.normalized().toRotationMatrix() : Eigen::Matrix3d::Identity();
  X(0, 3) = p.position_m().x();
  X(1, 3) = p.position_m().y();
  X(2, 3) = p.position_m().z();
  nlohmann::json a = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c)
      a.push_back(X(r, c));
  }
  return a;
}

void PrintFrame(const v1::ServoFrameResult& f) {
  nlohmann::json j;
  j["frame"] = f.frame();
  j["t_s"] = f.timestamp_s();
  j["status"] = v1::FrameStatus_Name(f.status());
  if (!f.message().empty()) j["message"] = f.message();
  if (f.has_object_pose_in_world()) j["X_W_O"] = PoseJson(f.object_pose_in_world());
  j["residual_px"] = f.residual_px();
  if (!f.chosen_style().empty()) {
    j["chosen_style"] = f.chosen_style();
    j["chosen_target"] = f.chosen_target();
    j["pose_error"] = f.pose_error();
    const v1::JointState& v = f.joint_velocity_rad_s();
    j["joint_velocity_rad_s"] = {
        {"spread", v.spread_rad()},
        {"proximal", std::vector<double>(v.proximal_rad().begin(), v.proximal_rad().end())}};
  }
  if (f.has_true_object_pose_in_world()) {
    j["true_X_W_O"] = PoseJson(f.true_object_pose_in_world());
    j["contact_links"] = f.contact_links();
    j["done"] = f.done();
  }
  std::printf("%s\n", j.dump().c_str());
  std::fflush(stdout);
}

void PrintEnd(const v1::ServoEnd& e) {
  nlohmann::json j;
  j["end"] = {{"outcome", v1::Outcome_Name(e.outcome())},
              {"reason", e.reason()},
              {"frames", e.frames()},
              {"frames_ok", e.frames_ok()},
              {"max_slip_m", e.max_slip_m()},
              {"max_rotation_rad", e.max_rotation_rad()}};
  std::printf("%s\n", j.dump().c_str());
}

}  // namespace

int RunServo(const GlobalOptions& global, const ServoFlags& flags) {
  if (flags.simulated == !flags.dir.empty()) {
    throw UsageError("servo: give a recorded stream folder DIR or --simulated, not both");
  }
  v1::ServoSetup setup;
  setup.set_hand_preset(flags.hand_preset);
  setup.set_seed(flags.seed);
  setup.set_friction_coefficient(flags.friction);
  setup.mutable_controller()->set_plugin(flags.controller);
  for (const std::string& s : flags.styles.empty() ? DefaultStyles() : flags.styles) {
    v1::StyleSelection* style = setup.add_styles();
    style->set_plugin(s);
    style->set_max_candidates(2);
  }
  std::optional<vision::StereoStreamReader> reader;
  if (flags.simulated) {
    ObjectFlags object;
    object.primitive = flags.primitive;
    object.mass_kg = flags.mass_kg;
    *setup.mutable_object() = ObjectFromFlags(object, /*allow_object_id=*/false).spec;
    setup.mutable_object_pose_in_world()->mutable_orientation()->set_w(1.0);
    v1::SimulatedCameras* cameras = setup.mutable_simulated();
    cameras->set_use_truth(flags.truth);
    cameras->set_truth_noise_position_m(flags.truth_noise_m);
    cameras->set_truth_noise_rotation_rad(flags.truth_noise_rad);
    setup.set_max_frames(flags.max_frames);
  } else {
    absl::StatusOr<vision::StereoStreamReader> opened = vision::StereoStreamReader::Open(flags.dir);
    if (!opened.ok()) throw UsageError(std::string(opened.status().message()));
    reader = *std::move(opened);
    *setup.mutable_object() = ObjectOf(reader->object(), flags.dir);
    *setup.mutable_calibration() = ToProto(reader->calibration());
    if (!reader->truth().empty()) {
      *setup.mutable_object_pose_in_world() = PoseToProto(reader->truth().front().X_W_O);
    }
  }

  ServerSession session(global, kServoTimeout_s);
  if (flags.simulated) {
    // Sec. 9.1's scene: plan with the same object, styles, friction and seed, and bring the
    // object to the hand waiting at the first reachable grasp.
    v1::PlanGraspsRequest plan;
    *plan.mutable_object() = setup.object();
    *plan.mutable_styles() = setup.styles();
    plan.set_hand_preset(setup.hand_preset());
    plan.set_friction_coefficient(setup.friction_coefficient());
    plan.set_seed(setup.seed());
    v1::PlanGraspsResponse planned;
    grpc::ClientContext plan_context;
    session.call_options().Apply(&plan_context);
    const grpc::Status planned_status =
        v1::GraspService::NewStub(session.channel())->PlanGrasps(&plan_context, plan, &planned);
    if (!planned_status.ok()) {
      std::fprintf(stderr, "graspctl servo: planning the scene: %s\n",
                   FormatStatus(planned_status).c_str());
      return kExitRpc;
    }
    const v1::GraspCandidate* first = FirstReachableCandidate(planned);
    if (first == nullptr) {
      std::fprintf(stderr, "graspctl servo: no style found a reachable grasp of the object\n");
      return kExitRpc;
    }
    PresentObjectToWaitingHand(*first, setup);
  }
  auto stub = v1::ServoService::NewStub(session.channel());
  grpc::ClientContext context;
  session.call_options().Apply(&context);
  auto stream = stub->Servo(&context);
  v1::ServoRequest request;
  *request.mutable_setup() = setup;
  bool writing = stream->Write(request);
  v1::ServoResponse response;
  if (flags.simulated) {
    for (int i = 0; writing; ++i) {
      request.Clear();
      request.mutable_frame()->set_step_simulated(true);
      request.mutable_frame()->set_timestamp_s(i);
      if (!stream->Write(request) || !stream->Read(&response)) break;
      PrintFrame(response.frame());
      if (response.frame().done() || response.frame().status() == v1::FRAME_STATUS_AFTER_END) {
        break;
      }
    }
  } else {
    for (int i = 0; writing && i < reader->frame_count(); ++i) {
      request.Clear();
      v1::ServoFrame* frame = request.mutable_frame();
      frame->set_timestamp_s(static_cast<std::size_t>(i) < reader->truth().size()
                                 ? reader->truth()[static_cast<std::size_t>(i)].t_s
                                 : i / kDefaultFrameRate_hz);
      const fs::path dir(flags.dir);
      frame->mutable_images()->mutable_left()->set_encoded(
          ReadBytes(dir / "left" / vision::FrameFileName(i)));
      frame->mutable_images()->mutable_right()->set_encoded(
          ReadBytes(dir / "right" / vision::FrameFileName(i)));
      if (!stream->Write(request) || !stream->Read(&response)) break;
      PrintFrame(response.frame());
    }
  }
  stream->WritesDone();
  while (stream->Read(&response)) {
    if (response.has_end()) PrintEnd(response.end());
    if (response.has_frame()) PrintFrame(response.frame());
  }
  const grpc::Status status = stream->Finish();
  if (!status.ok()) {
    std::fprintf(stderr, "Servo failed: %s\n", FormatStatus(status).c_str());
    return kExitRpc;
  }
  return kExitOk;
}

}  // namespace graspd::client
