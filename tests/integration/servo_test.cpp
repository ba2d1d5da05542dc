// Integration tests of the Servo stream (proto/graspd/v1/servo_service.proto): a real graspd on a
// free loopback port with the build's plugins, driven with the generated C++ stubs.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "client/local_server.h"
#include "client/servo_scene.h"
#include "graspd/v1/grasp_service.grpc.pb.h"
#include "graspd/v1/servo_service.grpc.pb.h"
#include "tests/integration/plugin_dirs.h"

namespace graspd {
namespace {

namespace v1 = graspd::v1;
using grpc::StatusCode;

const std::string kGraspd = GRASPD_BINARY;
const std::string kPlugins = PLUGIN_DIR;

class ServoStream : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    client::LocalServerOptions options;
    options.binary = kGraspd;
    options.extra_args = {"--plugin-dir", kPlugins, "--workers", "2"};
    server_ = new client::LocalServer(options);
  }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }
  void SetUp() override {
    stub_ = v1::ServoService::NewStub(
        grpc::CreateChannel(server_->address(), grpc::InsecureChannelCredentials()));
    context_ = std::make_unique<grpc::ClientContext>();
    context_->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(240));
    stream_ = stub_->Servo(context_.get());
  }

  // Sends the messages, half-closes, and reads everything the server answers.
  grpc::Status Exchange(const std::vector<v1::ServoRequest>& requests,
                        std::vector<v1::ServoResponse>& responses) {
    for (const v1::ServoRequest& r : requests) {
      if (!stream_->Write(r)) break;
    }
    stream_->WritesDone();
    v1::ServoResponse response;
    while (stream_->Read(&response))
      responses.push_back(response);
    return stream_->Finish();
  }

  static client::LocalServer* server_;
  std::unique_ptr<v1::ServoService::Stub> stub_;
  std::unique_ptr<grpc::ClientContext> context_;
  std::unique_ptr<grpc::ClientReaderWriter<v1::ServoRequest, v1::ServoResponse>> stream_;
};
client::LocalServer* ServoStream::server_ = nullptr;

// The quickstart's block and the base-plane style: a grasp the lift holds.
v1::ServoSetup BlockSetup() {
  v1::ServoSetup setup;
  v1::BoxPrimitive* box = setup.mutable_object()->mutable_primitive()->mutable_box();
  box->mutable_size_m()->set_x(0.05);
  box->mutable_size_m()->set_y(0.07);
  box->mutable_size_m()->set_z(0.09);
  setup.mutable_object()->set_mass_kg(0.2);
  setup.set_friction_coefficient(1.0);
  v1::StyleSelection* style = setup.add_styles();
  style->set_plugin("graspd.style.base_plane");
  style->set_max_candidates(2);
  setup.mutable_controller()->set_plugin("graspd.controller.cga_servo");
  setup.mutable_object_pose_in_world()->mutable_orientation()->set_w(1.0);
  setup.set_seed(7);
  return setup;
}

v1::ServoRequest SetupRequest(const v1::ServoSetup& setup) {
  v1::ServoRequest r;
  *r.mutable_setup() = setup;
  return r;
}

v1::ServoRequest Step() {
  v1::ServoRequest r;
  r.mutable_frame()->set_step_simulated(true);
  return r;
}

// What driving a simulated stream to its end saw.
struct SimulatedRun {
  int frames = 0;
  int frames_ok = 0;     // frames answered FRAME_STATUS_OK
  bool in_order = true;  // every answer carried the number of the step it answered
  bool done = false;     // the server said done within the 900-frame budget
  bool ended = false;    // an end message followed
  v1::ServoEnd end;
  grpc::Status finish;
};
using Stream = grpc::ClientReaderWriter<v1::ServoRequest, v1::ServoResponse>;

// Sends the setup, steps the simulated cameras until the server says done, half-closes and
// reads the end. A stream that breaks early comes back with done or ended false.
SimulatedRun RunSimulated(Stream& stream, const v1::ServoSetup& setup) {
  SimulatedRun run;
  v1::ServoResponse response;
  if (!stream.Write(SetupRequest(setup))) return run;
  while (!run.done && run.frames < 900) {
    if (!stream.Write(Step()) || !stream.Read(&response) || !response.has_frame()) return run;
    run.in_order = run.in_order && response.frame().frame() == run.frames;
    run.frames_ok += response.frame().status() == v1::FRAME_STATUS_OK ? 1 : 0;
    run.done = response.frame().done();
    ++run.frames;
  }
  stream.WritesDone();
  run.ended = stream.Read(&response) && response.has_end();
  if (run.ended) run.end = response.end();
  run.finish = stream.Finish();
  return run;
}

// A 64 x 48 px parallel rig, 0.5 m from the origin along -y looking along +y.
v1::StereoCalibration Rig(double fx = 60.0) {
  v1::StereoCalibration c;
  for (v1::CameraIntrinsics* cam : {c.mutable_left(), c.mutable_right()}) {
    cam->set_width_px(64);
    cam->set_height_px(48);
    for (double k : {fx, 0.0, 31.5, 0.0, 60.0, 23.5, 0.0, 0.0, 1.0})
      cam->add_k(k);
  }
  for (double r : {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0})
    c.add_r(r);
  c.mutable_t_m()->set_x(-0.1);
  // Camera axes: x = x_W, y = -z_W (down), z = y_W (forward): the quaternion of that rotation.
  v1::Pose* p = c.mutable_left_camera_pose_in_world();
  p->mutable_position_m()->set_y(-0.5);
  p->mutable_orientation()->set_w(0.7071067811865476);
  p->mutable_orientation()->set_x(-0.7071067811865476);
  return c;
}

// The scene of tests/plugins/servo_closed_loop_test.cpp: the palm waits face up at the origin
// and the object is presented where the first reachable base-plane grasp takes it (from
// PlanGrasps with the same object, style, friction and seed); the palm starts 8 cm below.
void PresentObject(const std::string& address, v1::ServoSetup& setup) {
  auto grasp =
      v1::GraspService::NewStub(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  v1::PlanGraspsRequest plan;
  *plan.mutable_object() = setup.object();
  *plan.add_styles() = setup.styles(0);
  plan.set_friction_coefficient(setup.friction_coefficient());
  plan.set_seed(setup.seed());
  v1::PlanGraspsResponse planned;
  grpc::ClientContext context;
  ASSERT_TRUE(grasp->PlanGrasps(&context, plan, &planned).ok());
  ASSERT_EQ(planned.plans_size(), 1);
  const v1::GraspCandidate* first = client::FirstReachableCandidate(planned);
  ASSERT_NE(first, nullptr);
  client::PresentObjectToWaitingHand(*first, setup);
}

// A simulated stream (the pose seen as the truth plus 1 mm / 0.01 rad of noise) converges
// within the frame budget, every frame answered in order, and the lift check ends held.
TEST_F(ServoStream, SimulatedCamerasEndHeld) {
  v1::ServoSetup setup = BlockSetup();
  PresentObject(server_->address(), setup);
  setup.mutable_simulated()->set_use_truth(true);
  setup.mutable_simulated()->set_truth_noise_position_m(0.001);
  setup.mutable_simulated()->set_truth_noise_rotation_rad(0.01);
  const SimulatedRun run = RunSimulated(*stream_, setup);
  EXPECT_TRUE(run.done);
  EXPECT_TRUE(run.in_order);
  EXPECT_EQ(run.frames_ok, run.frames);
  ASSERT_TRUE(run.ended);
  EXPECT_EQ(run.end.outcome(), v1::OUTCOME_HELD) << run.end.reason();
  std::printf("simulated servo: %d frames, %s: %s\n", run.frames,
              v1::Outcome_Name(run.end.outcome()).c_str(), run.end.reason().c_str());
  EXPECT_EQ(run.end.frames(), run.frames);
  EXPECT_TRUE(run.finish.ok());
}

// The same scene seen by the server's simulated stereo cameras: each frame is rendered
// (object and hand) and the pose comes from the stereo pose estimator, never the truth. The
// loop converges within the budget with every frame estimated, and the lift ends held.
TEST_F(ServoStream, RenderedCamerasEndHeldWithThePoseEstimator) {
  v1::ServoSetup setup = BlockSetup();
  PresentObject(server_->address(), setup);
  setup.mutable_simulated()->set_noise_stddev(2.0);
  const SimulatedRun run = RunSimulated(*stream_, setup);
  EXPECT_TRUE(run.done);
  EXPECT_EQ(run.frames_ok, run.frames);
  ASSERT_TRUE(run.ended);
  EXPECT_EQ(run.end.outcome(), v1::OUTCOME_HELD) << run.end.reason();
  std::printf("rendered servo: %d frames (%d estimated), %s: %s\n", run.frames, run.frames_ok,
              v1::Outcome_Name(run.end.outcome()).c_str(), run.end.reason().c_str());
  EXPECT_TRUE(run.finish.ok());
}

// The closed loop through vision from six object poses: the presented block moved in the world
// (shifted up to 15 mm, turned up to 0.35 rad about z) before each stream starts, so the
// estimator and the servo must find and follow it. The bar: at least five poses end
// held; none may drop the object or blow up (the marginal case seen is a slip of 10.15 mm
// against the 10 mm limit at the largest turn).
TEST_F(ServoStream, RenderedCamerasHoldFromAtLeastFiveObjectPoses) {
  struct ObjectShift {
    double x_m, y_m, yaw_rad;
  };
  const ObjectShift shifts[] = {{0.015, 0.0, 0.2},    {-0.015, 0.01, -0.2}, {0.0, -0.015, 0.35},
                                {0.01, 0.015, -0.35}, {-0.01, -0.01, 0.1},  {0.005, 0.005, 0.0}};
  int held = 0;
  for (const ObjectShift& shift : shifts) {
    v1::ServoSetup setup = BlockSetup();
    PresentObject(server_->address(), setup);
    v1::Pose* X_WO = setup.mutable_object_pose_in_world();
    const Eigen::Quaterniond q_turn(Eigen::AngleAxisd(shift.yaw_rad, Eigen::Vector3d::UnitZ()));
    const Eigen::Vector3d p_WO =
        q_turn * Eigen::Vector3d(X_WO->position_m().x(), X_WO->position_m().y(),
                                 X_WO->position_m().z()) +
        Eigen::Vector3d(shift.x_m, shift.y_m, 0.0);
    const Eigen::Quaterniond q_WO =
        q_turn * Eigen::Quaterniond(X_WO->orientation().w(), X_WO->orientation().x(),
                                    X_WO->orientation().y(), X_WO->orientation().z());
    X_WO->mutable_position_m()->set_x(p_WO.x());
    X_WO->mutable_position_m()->set_y(p_WO.y());
    X_WO->mutable_position_m()->set_z(p_WO.z());
    X_WO->mutable_orientation()->set_w(q_WO.w());
    X_WO->mutable_orientation()->set_x(q_WO.x());
    X_WO->mutable_orientation()->set_y(q_WO.y());
    X_WO->mutable_orientation()->set_z(q_WO.z());
    setup.mutable_simulated()->set_noise_stddev(2.0);

    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
    const SimulatedRun run = RunSimulated(*stub_->Servo(&context), setup);
    EXPECT_TRUE(run.done);
    ASSERT_TRUE(run.ended);
    const v1::Outcome outcome = run.end.outcome();
    held += outcome == v1::OUTCOME_HELD ? 1 : 0;
    EXPECT_TRUE(outcome == v1::OUTCOME_HELD || outcome == v1::OUTCOME_SLIPPED)
        << v1::Outcome_Name(outcome) << ": " << run.end.reason();
    std::printf("object shifted (%g m, %g m, %g rad): %d frames, %s: %s\n", shift.x_m, shift.y_m,
                shift.yaw_rad, run.frames, v1::Outcome_Name(outcome).c_str(),
                run.end.reason().c_str());
    EXPECT_TRUE(run.finish.ok());
  }
  EXPECT_GE(held, 5);
  stream_->WritesDone();  // the fixture's own stream is unused here
}

// Bad frames to a client-camera stream each get their status and the stream goes on to its
// end: undecodable bytes, a raw buffer of the wrong size, an inconsistent per-frame
// calibration, a blank view (no object), and a simulated step to a client stream.
TEST_F(ServoStream, BadFramesGetStatusesAndTheStreamGoesOn) {
  v1::ServoSetup setup = BlockSetup();
  *setup.mutable_calibration() = Rig();
  std::vector<v1::ServoRequest> requests = {SetupRequest(setup)};
  v1::ServoRequest undecodable;
  undecodable.mutable_frame()->mutable_images()->mutable_left()->set_encoded("not a png");
  undecodable.mutable_frame()->mutable_images()->mutable_right()->set_encoded("not a png");
  requests.push_back(undecodable);
  // A frame of two uniform grey raw images of the given size.
  const auto grey_frame = [](int width_px, int height_px) {
    v1::ServoRequest request;
    for (v1::StereoImage* im : {request.mutable_frame()->mutable_images()->mutable_left(),
                                request.mutable_frame()->mutable_images()->mutable_right()}) {
      im->set_raw(std::string(static_cast<std::size_t>(width_px * height_px), '\x10'));
      im->set_width_px(width_px);
      im->set_height_px(height_px);
      im->set_channels(1);
    }
    return request;
  };
  requests.push_back(grey_frame(32, 24));  // the calibration says 64 x 48
  v1::ServoRequest bad_calibration = grey_frame(64, 48);
  *bad_calibration.mutable_frame()->mutable_images()->mutable_calibration() = Rig(-5.0);
  requests.push_back(bad_calibration);
  v1::ServoRequest blank = bad_calibration;
  blank.mutable_frame()->mutable_images()->clear_calibration();
  requests.push_back(blank);
  requests.push_back(Step());

  std::vector<v1::ServoResponse> responses;
  const grpc::Status status = Exchange(requests, responses);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_EQ(responses.size(), 6u);
  const std::vector<v1::FrameStatus> expected = {
      v1::FRAME_STATUS_UNDECODABLE, v1::FRAME_STATUS_WRONG_SIZE, v1::FRAME_STATUS_BAD_CALIBRATION};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    ASSERT_TRUE(responses[i].has_frame());
    EXPECT_EQ(responses[i].frame().status(), expected[i])
        << i << ": " << responses[i].frame().message();
    EXPECT_FALSE(responses[i].frame().message().empty());
  }
  EXPECT_NE(responses[3].frame().status(), v1::FRAME_STATUS_OK);  // nothing to see
  EXPECT_EQ(responses[4].frame().status(), v1::FRAME_STATUS_WRONG_SOURCE);
  ASSERT_TRUE(responses[5].has_end());
  EXPECT_EQ(responses[5].end().frames(), 5);
  EXPECT_EQ(responses[5].end().frames_ok(), 0);
}

// An unknown controller plugin ends the stream NOT_FOUND, naming the field.
TEST_F(ServoStream, UnknownControllerIsNotFound) {
  v1::ServoSetup setup = BlockSetup();
  setup.mutable_simulated()->set_use_truth(true);
  setup.mutable_controller()->set_plugin("graspd.controller.nonexistent");
  std::vector<v1::ServoResponse> responses;
  const grpc::Status status = Exchange({SetupRequest(setup)}, responses);
  EXPECT_EQ(status.error_code(), StatusCode::NOT_FOUND);
  EXPECT_NE(status.error_message().find("setup.controller.plugin"), std::string::npos);
  EXPECT_TRUE(responses.empty());
}

// A grasp style named as the controller is FAILED_PRECONDITION (a plugin of the wrong kind).
TEST_F(ServoStream, StyleAsControllerIsFailedPrecondition) {
  v1::ServoSetup setup = BlockSetup();
  setup.mutable_simulated()->set_use_truth(true);
  setup.mutable_controller()->set_plugin("graspd.style.base_plane");
  std::vector<v1::ServoResponse> responses;
  EXPECT_EQ(Exchange({SetupRequest(setup)}, responses).error_code(),
            StatusCode::FAILED_PRECONDITION);
}

// A calibration with a negative focal length is INVALID_ARGUMENT naming it.
TEST_F(ServoStream, BadCalibrationIsInvalidArgument) {
  v1::ServoSetup setup = BlockSetup();
  *setup.mutable_calibration() = Rig(-5.0);
  std::vector<v1::ServoResponse> responses;
  const grpc::Status status = Exchange({SetupRequest(setup)}, responses);
  EXPECT_EQ(status.error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(status.error_message().find("setup.calibration"), std::string::npos);
}

// A controller option out of range is INVALID_ARGUMENT naming the option.
TEST_F(ServoStream, ControllerOptionOutOfRangeIsInvalidArgument) {
  v1::ServoSetup setup = BlockSetup();
  setup.mutable_simulated()->set_use_truth(true);
  (*setup.mutable_controller()->mutable_options())["length_scale_m"].set_number(-1.0);
  std::vector<v1::ServoResponse> responses;
  const grpc::Status status = Exchange({SetupRequest(setup)}, responses);
  EXPECT_EQ(status.error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(status.error_message().find("length_scale_m"), std::string::npos);
}

// A setup alone on a new stream of `stub`: the status the stream ends with.
grpc::Status SetupAlone(v1::ServoService::Stub& stub, const v1::ServoSetup& setup) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  auto stream = stub.Servo(&context);
  stream->Write(SetupRequest(setup));
  stream->WritesDone();
  v1::ServoResponse response;
  while (stream->Read(&response)) {
  }
  return stream->Finish();
}

// The simulated cameras' own pose is validated like every other pose: a zero quaternion or a
// NaN position is INVALID_ARGUMENT naming it (it once aborted the server), and the server
// goes on serving.
TEST_F(ServoStream, BadSimulatedCameraPoseIsInvalidArgument) {
  for (const bool nan_position : {false, true}) {
    v1::ServoSetup setup = BlockSetup();
    v1::Pose* camera = setup.mutable_simulated()->mutable_left_camera_pose_in_world();
    if (nan_position) {
      camera->mutable_position_m()->set_x(std::nan(""));
    } else {
      camera->mutable_orientation();  // all zero
    }
    const grpc::Status status = SetupAlone(*stub_, setup);
    EXPECT_EQ(status.error_code(), StatusCode::INVALID_ARGUMENT) << status.error_message();
    EXPECT_NE(status.error_message().find("setup.simulated.left_camera_pose_in_world"),
              std::string::npos)
        << status.error_message();
  }
  v1::ServoSetup good = BlockSetup();
  PresentObject(server_->address(), good);
  good.mutable_simulated()->set_use_truth(true);
  good.set_max_frames(1);
  EXPECT_TRUE(SetupAlone(*stub_, good).ok()) << "the server stopped serving";
  stream_->WritesDone();
}

// SimulatedCameras' fields are checked whatever the pose source: with use_truth the rig is
// not rendered, but a width of 10 px or a NaN focal length or noise is still refused.
TEST_F(ServoStream, SimulatedCameraSettingsAreCheckedWithTruthToo) {
  const std::vector<std::pair<std::function<void(v1::SimulatedCameras&)>, std::string>> cases = {
      {[](v1::SimulatedCameras& c) { c.set_width_px(10); }, "setup.simulated.width_px = 10"},
      {[](v1::SimulatedCameras& c) { c.set_focal_px(std::nan("")); }, "setup.simulated.focal_px"},
      {[](v1::SimulatedCameras& c) { c.set_noise_stddev(std::nan("")); },
       "setup.simulated.noise_stddev"},
  };
  for (const auto& [change, field] : cases) {
    v1::ServoSetup setup = BlockSetup();
    setup.mutable_simulated()->set_use_truth(true);
    change(*setup.mutable_simulated());
    const grpc::Status status = SetupAlone(*stub_, setup);
    EXPECT_EQ(status.error_code(), StatusCode::INVALID_ARGUMENT) << field;
    EXPECT_NE(status.error_message().find(field), std::string::npos) << status.error_message();
  }
  stream_->WritesDone();
}

// A client frame's palm pose and joints are checked: a NaN position, a zero quaternion or a
// joint beyond its limit makes a bad frame naming the field (it was once replaced silently by
// the last good value and answered OK).
TEST_F(ServoStream, BadFrameHandStateIsABadFrame) {
  v1::ServoSetup setup = BlockSetup();
  *setup.mutable_calibration() = Rig();
  std::vector<v1::ServoRequest> requests = {SetupRequest(setup)};
  v1::ServoRequest frame;
  for (v1::StereoImage* im : {frame.mutable_frame()->mutable_images()->mutable_left(),
                              frame.mutable_frame()->mutable_images()->mutable_right()}) {
    im->set_raw(std::string(64 * 48, '\x10'));
    im->set_width_px(64);
    im->set_height_px(48);
    im->set_channels(1);
  }
  v1::ServoRequest nan_palm = frame;
  nan_palm.mutable_frame()->mutable_palm_pose_in_world()->mutable_position_m()->set_z(std::nan(""));
  v1::ServoRequest zero_quaternion = frame;
  zero_quaternion.mutable_frame()->mutable_palm_pose_in_world()->mutable_orientation();
  v1::ServoRequest bad_joints = frame;
  for (double proximal : {9.0, 1.0, 1.0})
    bad_joints.mutable_frame()->mutable_joints()->add_proximal_rad(proximal);
  requests.insert(requests.end(), {nan_palm, zero_quaternion, bad_joints});
  std::vector<v1::ServoResponse> responses;
  const grpc::Status status = Exchange(requests, responses);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_EQ(responses.size(), 4u);
  const char* fields[] = {"frame 0 palm_pose_in_world.position_m",
                          "frame 1 palm_pose_in_world.orientation", "frame 2 joints"};
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(responses[i].has_frame());
    EXPECT_EQ(responses[i].frame().status(), v1::FRAME_STATUS_UNDECODABLE)
        << i << ": " << responses[i].frame().message();
    EXPECT_NE(responses[i].frame().message().find(fields[i]), std::string::npos)
        << responses[i].frame().message();
  }
  ASSERT_TRUE(responses[3].has_end());
  EXPECT_EQ(responses[3].end().frames_ok(), 0);
}

// A grey PNG of `width` x `height` black pixels: a few hundred kilobytes of deflate for
// 400 MB of pixels.
std::string BlackPng(std::uint32_t width, std::uint32_t height) {
  const auto big_endian = [](std::uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16),
                       static_cast<char>(v >> 8), static_cast<char>(v)};
  };
  const auto chunk = [&](const std::string& type, const std::string& data) {
    const std::string body = type + data;
    const auto crc = static_cast<std::uint32_t>(
        crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size())));
    return big_endian(static_cast<std::uint32_t>(data.size())) + body + big_endian(crc);
  };
  z_stream z{};
  deflateInit(&z, 9);
  const std::string row(width + 1, '\0');  // filter byte 0, then the pixels
  std::string idat;
  std::vector<unsigned char> out(1 << 16);
  for (std::uint32_t y = 0; y <= height; ++y) {
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(row.data()));
    z.avail_in = y < height ? static_cast<uInt>(row.size()) : 0;
    const int flush = y < height ? Z_NO_FLUSH : Z_FINISH;
    do {
      z.next_out = out.data();
      z.avail_out = static_cast<uInt>(out.size());
      deflate(&z, flush);
      idat.append(reinterpret_cast<char*>(out.data()), out.size() - z.avail_out);
    } while (z.avail_out == 0);
  }
  deflateEnd(&z);
  const std::string ihdr = big_endian(width) + big_endian(height) + std::string{8, 0, 0, 0, 0};
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + chunk("IDAT", idat) +
         chunk("IEND", "");
}

// The server's peak resident memory, kB (VmHWM of /proc/<pid>/status).
long PeakResidentKb(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

// A PNG declaring 20000 x 20000 px is refused from its header: the server's peak memory does
// not grow by the 400 MB a decode would allocate (it once decoded first and checked after).
TEST(ServoImages, HugePngHeaderIsRefusedBeforeDecoding) {
  client::LocalServerOptions options;
  options.binary = kGraspd;
  options.extra_args = {"--plugin-dir", kPlugins, "--workers", "1"};
  client::LocalServer server(options);
  auto stub = v1::ServoService::NewStub(
      grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials()));
  v1::ServoSetup setup = BlockSetup();
  *setup.mutable_calibration() = Rig();
  v1::ServoRequest frame;
  const std::string png = BlackPng(20000, 20000);
  frame.mutable_frame()->mutable_images()->mutable_left()->set_encoded(png);
  frame.mutable_frame()->mutable_images()->mutable_right()->set_encoded(png);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  auto stream = stub->Servo(&context);
  ASSERT_TRUE(stream->Write(SetupRequest(setup)));
  const long before_kb = PeakResidentKb(server.pid());
  ASSERT_TRUE(stream->Write(frame));
  v1::ServoResponse response;
  ASSERT_TRUE(stream->Read(&response));
  stream->WritesDone();
  while (stream->Read(&response)) {
  }
  EXPECT_TRUE(stream->Finish().ok());
  const long after_kb = PeakResidentKb(server.pid());
  std::printf("PNG of %zu bytes for 20000 x 20000 px: server peak %ld -> %ld kB\n", png.size(),
              before_kb, after_kb);
  ASSERT_GT(before_kb, 0);
  EXPECT_LT(after_kb - before_kb, 100 * 1024) << "the server allocated for the declared size";
}

// A controller that fails gives frames CONTROL_FAILED, not OK: the pose and the truth are still
// reported, the hand holds still (no command), the message says why, and the stream goes on;
// the frame after the failures is OK again. (Its first Step throws, its second chooses a target
// that does not exist: tests/plugin/test_plugins/failing_controller.cpp.)
TEST(ServoController, FailuresAreReportedPerFrameAndTheStreamGoesOn) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("graspd_servo_plugins_" + std::to_string(getpid()));
  fs::remove_all(dir);
  integration::PluginDirWith(dir, kPlugins, FAILING_CONTROLLER);
  client::LocalServerOptions options;
  options.binary = kGraspd;
  options.extra_args = {"--plugin-dir", dir.string(), "--workers", "1"};
  client::LocalServer server(options);

  v1::ServoSetup setup = BlockSetup();
  PresentObject(server.address(), setup);
  setup.mutable_simulated()->set_use_truth(true);
  setup.mutable_controller()->set_plugin("graspd.test.failing_controller");
  auto stub = v1::ServoService::NewStub(
      grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  auto stream = stub->Servo(&context);
  ASSERT_TRUE(stream->Write(SetupRequest(setup)));
  std::vector<v1::ServoFrameResult> frames;
  for (int i = 0; i < 3; ++i) {
    v1::ServoResponse response;
    ASSERT_TRUE(stream->Write(Step()) && stream->Read(&response) && response.has_frame()) << i;
    frames.push_back(response.frame());
  }
  stream->WritesDone();
  v1::ServoResponse response;
  while (stream->Read(&response)) {
  }
  EXPECT_TRUE(stream->Finish().ok());
  fs::remove_all(dir);

  EXPECT_EQ(frames[0].status(), v1::FRAME_STATUS_CONTROL_FAILED);
  EXPECT_NE(frames[0].message().find("lost its sensor"), std::string::npos) << frames[0].message();
  EXPECT_EQ(frames[1].status(), v1::FRAME_STATUS_CONTROL_FAILED);
  EXPECT_NE(frames[1].message().find("chose target"), std::string::npos) << frames[1].message();
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(frames[i].has_object_pose_in_world()) << i;
    EXPECT_TRUE(frames[i].has_true_object_pose_in_world()) << i;
    EXPECT_TRUE(frames[i].chosen_style().empty()) << i;  // no command
    EXPECT_FALSE(frames[i].has_desired_joints()) << i;
  }
  EXPECT_EQ(frames[2].status(), v1::FRAME_STATUS_OK) << frames[2].message();
  EXPECT_TRUE(frames[2].has_desired_joints());
  EXPECT_EQ(frames[2].frame(), 2);
}

// A frame before any setup is INVALID_ARGUMENT.
TEST_F(ServoStream, FrameBeforeSetupIsInvalidArgument) {
  std::vector<v1::ServoResponse> responses;
  EXPECT_EQ(Exchange({Step()}, responses).error_code(), StatusCode::INVALID_ARGUMENT);
}

}  // namespace
}  // namespace graspd
