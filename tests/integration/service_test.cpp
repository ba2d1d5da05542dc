// Integration tests of graspd through its gRPC contract: a real graspd process on a free
// loopback port (client/local_server.h), driven with the generated C++ stubs.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "client/local_server.h"
#include "graspd/v1/grasp_service.grpc.pb.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace graspd {
namespace {

using grpc::StatusCode;
namespace v1 = graspd::v1;

const std::string kGraspd = GRASPD_BINARY;
const std::string kTestPlugins = TEST_PLUGIN_DIR;
const std::string kPlugins = PLUGIN_DIR;  // the build's grasp styles and controller
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::unique_ptr<client::LocalServer> StartServer(std::vector<std::string> args = {}) {
  client::LocalServerOptions options;
  options.binary = kGraspd;
  options.extra_args = {"--plugin-dir", kTestPlugins};
  if (std::find(args.begin(), args.end(), "--workers") == args.end()) {
    args.insert(args.end(), {"--workers", "2"});
  }
  options.extra_args.insert(options.extra_args.end(), args.begin(), args.end());
  return std::make_unique<client::LocalServer>(options);
}

std::shared_ptr<grpc::Channel> Connect(const std::string& address) {
  grpc::ChannelArguments arguments;
  arguments.SetMaxSendMessageSize(256 << 20);
  return grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), arguments);
}

std::unique_ptr<grpc::ClientContext> Context(double timeout_s = 60.0) {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() +
                        std::chrono::milliseconds(static_cast<long>(timeout_s * 1000)));
  return context;
}

bool Serving(const std::shared_ptr<grpc::Channel>& channel) {
  auto health = grpc::health::v1::Health::NewStub(channel);
  grpc::health::v1::HealthCheckRequest request;
  grpc::health::v1::HealthCheckResponse response;
  auto context = Context(5);
  return health->Check(context.get(), request, &response).ok() &&
         response.status() == grpc::health::v1::HealthCheckResponse::SERVING;
}

v1::ObjectSpec Cylinder(double radius = 0.035, double height = 0.15) {
  v1::ObjectSpec spec;
  spec.mutable_primitive()->mutable_cylinder()->set_radius_m(radius);
  spec.mutable_primitive()->mutable_cylinder()->set_height_m(height);
  spec.set_mass_kg(0.3);
  return spec;
}

v1::StyleSelection Style(const std::string& plugin) {
  v1::StyleSelection s;
  s.set_plugin(plugin);
  return s;
}

// Collects an EvaluateGrasps stream.
grpc::Status Evaluate(v1::GraspService::Stub& stub, const v1::EvaluateGraspsRequest& request,
                      std::vector<v1::EvaluateGraspsEvent>* events, double timeout_s = 120) {
  auto context = Context(timeout_s);
  auto reader = stub.EvaluateGrasps(context.get(), request);
  v1::EvaluateGraspsEvent event;
  while (reader->Read(&event))
    events->push_back(event);
  return reader->Finish();
}

class GraspdService : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { server_ = StartServer().release(); }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }
  void SetUp() override {
    channel_ = Connect(server_->address());
    stub_ = v1::GraspService::NewStub(channel_);
  }
  static client::LocalServer* server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::GraspService::Stub> stub_;
};
client::LocalServer* GraspdService::server_ = nullptr;

// Every RPC answers: health, plugins, upload (content-addressed, cached), plan, evaluate, FK.
TEST_F(GraspdService, EveryRpcServes) {
  EXPECT_TRUE(Serving(channel_));

  v1::ListPluginsResponse plugins;
  ASSERT_TRUE(stub_->ListPlugins(Context().get(), {}, &plugins).ok());
  bool found = false;
  for (const auto& p : plugins.plugins()) {
    if (p.name() == "graspd.test.good_style") {
      found = true;
      EXPECT_EQ(p.kind(), v1::PLUGIN_KIND_GRASP_STYLE);
      ASSERT_EQ(p.options_size(), 3);
    }
  }
  EXPECT_TRUE(found);

  v1::UploadObjectRequest upload;
  *upload.mutable_object() = Cylinder();
  v1::UploadObjectResponse first, second;
  ASSERT_TRUE(stub_->UploadObject(Context().get(), upload, &first).ok());
  ASSERT_TRUE(stub_->UploadObject(Context().get(), upload, &second).ok());
  EXPECT_EQ(first.summary().object_id(), second.summary().object_id());
  EXPECT_EQ(first.summary().object_id().rfind("sha256:", 0), 0u);
  EXPECT_TRUE(second.already_cached());
  EXPECT_NEAR(first.summary().volume_m3(), M_PI * 0.035 * 0.035 * 0.15, 1e-9);
  EXPECT_DOUBLE_EQ(first.summary().mass_kg(), 0.3);

  v1::PlanGraspsRequest plan;
  plan.mutable_object()->set_object_id(first.summary().object_id());
  *plan.add_styles() = Style("graspd.test.good_style");
  (*plan.mutable_styles(0)->mutable_options())["count"].set_integer(3);
  v1::PlanGraspsResponse planned;
  ASSERT_TRUE(stub_->PlanGrasps(Context().get(), plan, &planned).ok());
  ASSERT_EQ(planned.plans_size(), 1);
  EXPECT_EQ(planned.plans(0).candidates_size(), 3);

  v1::EvaluateGraspsRequest evaluate;
  *evaluate.mutable_object() = Cylinder();
  *evaluate.add_styles() = Style("graspd.test.good_style");
  std::vector<v1::EvaluateGraspsEvent> events;
  ASSERT_TRUE(Evaluate(*stub_, evaluate, &events).ok());
  ASSERT_FALSE(events.empty());
  EXPECT_TRUE(events.back().has_done());
  int outcomes = 0;
  for (const auto& e : events) {
    if (e.has_outcome()) {
      ++outcomes;
      // The test style puts the palm at the object's centre: an outcome, not an error.
      EXPECT_EQ(e.outcome().trial().outcome(), v1::OUTCOME_PENETRATING_AT_START);
    }
  }
  EXPECT_EQ(outcomes, 1);

  v1::GetHandKinematicsRequest fk;
  fk.mutable_joints()->set_spread_rad(0.3);
  v1::GetHandKinematicsResponse kinematics;
  ASSERT_TRUE(stub_->GetHandKinematics(Context().get(), fk, &kinematics).ok());
  ASSERT_EQ(kinematics.fingers_size(), 3);
  EXPECT_EQ(kinematics.fingers(0).fingertip_jacobian_size(), 9);
  EXPECT_EQ(kinematics.fingers(2).fingertip_jacobian_size(), 6);
}

// EVALUATION_MODE_KINEMATIC closes each candidate with FCL instead of simulating it: the test
// style's palm sits at the cylinder's centre, so the open hand overlaps the object, with a
// depth measured by FCL's signed distance and nothing simulated.
TEST_F(GraspdService, KinematicModeChecksEachCandidate) {
  v1::EvaluateGraspsRequest evaluate;
  *evaluate.mutable_object() = Cylinder();
  *evaluate.add_styles() = Style("graspd.test.good_style");
  (*evaluate.mutable_styles(0)->mutable_options())["count"].set_integer(2);
  evaluate.set_mode(v1::EVALUATION_MODE_KINEMATIC);
  std::vector<v1::EvaluateGraspsEvent> events;
  const grpc::Status status = Evaluate(*stub_, evaluate, &events);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_FALSE(events.empty());
  EXPECT_TRUE(events.back().has_done());
  int outcomes = 0;
  for (const auto& e : events) {
    if (!e.has_outcome()) continue;
    ++outcomes;
    const v1::TrialResult& trial = e.outcome().trial();
    EXPECT_EQ(trial.outcome(), v1::OUTCOME_PENETRATING_AT_START) << trial.reason();
    ASSERT_TRUE(trial.has_kinematic());
    const v1::KinematicResult& k = trial.kinematic();
    EXPECT_TRUE(k.collides_at_start());
    EXPECT_GT(k.penetration_at_start_m(), 0.0);
    EXPECT_EQ(trial.peak_penetration_m(), k.penetration_at_start_m());
    EXPECT_EQ(k.penetration_method(), "fcl_signed_distance");
    EXPECT_EQ(k.fingers_size(), 3);
    EXPECT_EQ(trial.simulated_s(), 0.0);
    EXPECT_NE(trial.reason().find("overlaps"), std::string::npos) << trial.reason();
  }
  EXPECT_EQ(outcomes, 2);
}

struct BadRequest {
  const char* what;
  StatusCode code;
  const char* fragment;  // the message must name the field or rule
  std::function<grpc::Status(v1::GraspService::Stub&)> call;
};

grpc::Status Plan(v1::GraspService::Stub& stub, const v1::PlanGraspsRequest& request) {
  v1::PlanGraspsResponse response;
  return stub.PlanGrasps(Context().get(), request, &response);
}

v1::PlanGraspsRequest PlanOf(const v1::ObjectSpec& object, const std::string& style) {
  v1::PlanGraspsRequest request;
  *request.mutable_object() = object;
  *request.add_styles() = Style(style);
  return request;
}

grpc::Status PlanObject(v1::GraspService::Stub& stub, const v1::ObjectSpec& object) {
  return Plan(stub, PlanOf(object, "graspd.test.good_style"));
}

v1::ObjectSpec Expression(const std::string& x, const std::string& y, const std::string& z) {
  v1::ObjectSpec spec;
  auto* e = spec.mutable_parametric()->mutable_expression();
  e->set_x(x);
  e->set_y(y);
  e->set_z(z);
  return spec;
}

v1::ObjectSpec Mesh(std::string bytes, v1::MeshFormat format = v1::MESH_FORMAT_STL) {
  v1::ObjectSpec spec;
  spec.mutable_mesh()->set_data(std::move(bytes));
  spec.mutable_mesh()->set_format(format);
  return spec;
}

// A binary STL with one triangle whose first vertex is NaN.
std::string NanStl() {
  std::string bytes(84 + 50, '\0');
  const std::uint32_t count = 1;
  std::memcpy(&bytes[80], &count, 4);
  const float values[12] = {0, 0, 1, NAN, 0, 0, 1, 0, 0, 0, 1, 0};
  std::memcpy(&bytes[84], values, sizeof values);
  return bytes;
}

// A closed box of `edge` units as OBJ text (outward faces, counter-clockwise).
std::string CubeObj(double edge = 0.05) {
  std::ostringstream obj;
  for (int i = 0; i < 8; ++i)
    obj << "v " << edge * (i & 1) << ' ' << edge * ((i >> 1) & 1) << ' ' << edge * ((i >> 2) & 1)
        << '\n';
  obj << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  return obj.str();
}

// The same box as ASCII PLY.
std::string CubePly(double edge = 0.05) {
  std::ostringstream ply;
  ply << "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
         "property float z\nelement face 6\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 8; ++i)
    ply << edge * (i & 1) << ' ' << edge * ((i >> 1) & 1) << ' ' << edge * ((i >> 2) & 1) << '\n';
  ply << "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";
  return ply.str();
}

// EvaluateGrasps of the cylinder with the test style, `change` applied to the request.
grpc::Status EvaluateChanged(v1::GraspService::Stub& stub,
                             const std::function<void(v1::EvaluateGraspsRequest&)>& change) {
  v1::EvaluateGraspsRequest r;
  *r.mutable_object() = Cylinder();
  *r.add_styles() = Style("graspd.test.good_style");
  change(r);
  std::vector<v1::EvaluateGraspsEvent> events;
  return Evaluate(stub, r, &events);
}

// Over 30 malformed requests, each answered with the right status and a message naming the
// problem, while the server stays healthy and keeps serving.
TEST_F(GraspdService, BadRequestsGetClearErrorsAndTheServerStaysHealthy) {
  using S = v1::GraspService::Stub;
  const std::vector<BadRequest> table = {
      {"unknown plugin", StatusCode::NOT_FOUND, "graspd.style.nope",
       [](S& s) { return Plan(s, PlanOf(Cylinder(), "graspd.style.nope")); }},
      {"plugin of the wrong kind", StatusCode::FAILED_PRECONDITION, "not a grasp style",
       [](S& s) { return Plan(s, PlanOf(Cylinder(), "graspd.test.good_controller")); }},
      {"no styles", StatusCode::INVALID_ARGUMENT, "styles",
       [](S& s) {
         v1::PlanGraspsRequest r;
         *r.mutable_object() = Cylinder();
         return Plan(s, r);
       }},
      {"17 styles", StatusCode::INVALID_ARGUMENT, "between 1 and 16",
       [](S& s) {
         v1::PlanGraspsRequest r = PlanOf(Cylinder(), "graspd.test.good_style");
         for (int i = 0; i < 16; ++i)
           *r.add_styles() = Style("graspd.test.good_style");
         return Plan(s, r);
       }},
      {"unknown option", StatusCode::INVALID_ARGUMENT, "has no option 'width'",
       [](S& s) {
         auto r = PlanOf(Cylinder(), "graspd.test.good_style");
         (*r.mutable_styles(0)->mutable_options())["width"].set_number(1);
         return Plan(s, r);
       }},
      {"option out of range", StatusCode::INVALID_ARGUMENT, "must lie in [0, 10]",
       [](S& s) {
         auto r = PlanOf(Cylinder(), "graspd.test.good_style");
         (*r.mutable_styles(0)->mutable_options())["scale"].set_number(11);
         return Plan(s, r);
       }},
      {"option NaN", StatusCode::INVALID_ARGUMENT, "must be finite",
       [](S& s) {
         auto r = PlanOf(Cylinder(), "graspd.test.good_style");
         (*r.mutable_styles(0)->mutable_options())["scale"].set_number(kNaN);
         return Plan(s, r);
       }},
      {"option of the wrong type", StatusCode::INVALID_ARGUMENT, "must be an integer",
       [](S& s) {
         auto r = PlanOf(Cylinder(), "graspd.test.good_style");
         (*r.mutable_styles(0)->mutable_options())["count"].set_text("three");
         return Plan(s, r);
       }},
      {"option unset", StatusCode::INVALID_ARGUMENT, "not set",
       [](S& s) {
         auto r = PlanOf(Cylinder(), "graspd.test.good_style");
         (*r.mutable_styles(0)->mutable_options())["count"];
         return Plan(s, r);
       }},
      {"max_candidates too large", StatusCode::INVALID_ARGUMENT, "max_candidates",
       [](S& s) {
         auto r = PlanOf(Cylinder(), "graspd.test.good_style");
         r.mutable_styles(0)->set_max_candidates(65);
         return Plan(s, r);
       }},
      {"negative friction", StatusCode::INVALID_ARGUMENT, "friction_coefficient",
       [](S& s) {
         auto r = PlanOf(Cylinder(), "graspd.test.good_style");
         r.set_friction_coefficient(-0.5);
         return Plan(s, r);
       }},
      {"unknown hand preset", StatusCode::NOT_FOUND, "bh9",
       [](S& s) {
         auto r = PlanOf(Cylinder(), "graspd.test.good_style");
         r.set_hand_preset("bh9");
         return Plan(s, r);
       }},
      {"no object", StatusCode::INVALID_ARGUMENT, "no shape set",
       [](S& s) { return PlanObject(s, v1::ObjectSpec()); }},
      {"unknown object id", StatusCode::NOT_FOUND, "not on this server",
       [](S& s) {
         v1::ObjectSpec o;
         o.set_object_id("sha256:0000");
         return PlanObject(s, o);
       }},
      {"object id not from upload", StatusCode::INVALID_ARGUMENT, "not an id from UploadObject",
       [](S& s) {
         v1::ObjectSpec o;
         o.set_object_id("my-object");
         return PlanObject(s, o);
       }},
      {"negative radius", StatusCode::INVALID_ARGUMENT, "radius_m = -0.1",
       [](S& s) { return PlanObject(s, Cylinder(-0.1)); }},
      {"NaN size", StatusCode::INVALID_ARGUMENT, "height_m",
       [](S& s) { return PlanObject(s, Cylinder(0.03, kNaN)); }},
      {"absurd size", StatusCode::INVALID_ARGUMENT, "must lie in (0, 1] m",
       [](S& s) {
         v1::ObjectSpec o;
         o.mutable_primitive()->mutable_sphere()->set_radius_m(1000);
         return PlanObject(s, o);
       }},
      {"empty primitive", StatusCode::INVALID_ARGUMENT, "no shape set",
       [](S& s) {
         v1::ObjectSpec o;
         o.mutable_primitive();
         return PlanObject(s, o);
       }},
      {"negative mass", StatusCode::INVALID_ARGUMENT, "mass_kg = -1",
       [](S& s) {
         auto o = Cylinder();
         o.set_mass_kg(-1);
         return PlanObject(s, o);
       }},
      {"absurd density", StatusCode::INVALID_ARGUMENT, "density_kg_m3",
       [](S& s) {
         auto o = Cylinder();
         o.set_density_kg_m3(1e9);
         return PlanObject(s, o);
       }},
      {"expression syntax error", StatusCode::INVALID_ARGUMENT, "sin(",
       [](S& s) { return PlanObject(s, Expression("sin(", "t", "s")); }},
      {"expression unknown variable", StatusCode::INVALID_ARGUMENT, "foo",
       [](S& s) { return PlanObject(s, Expression("foo*s", "t", "s")); }},
      {"expression division by zero", StatusCode::INVALID_ARGUMENT, "1/0",
       [](S& s) { return PlanObject(s, Expression("1/0", "t", "s")); }},
      {"expression sqrt of negative", StatusCode::INVALID_ARGUMENT, "sqrt(-1)",
       [](S& s) { return PlanObject(s, Expression("sqrt(-1)", "t", "s")); }},
      {"unknown library surface", StatusCode::INVALID_ARGUMENT, "not a library surface",
       [](S& s) {
         v1::ObjectSpec o;
         o.mutable_parametric()->mutable_named()->set_name("teapot");
         return PlanObject(s, o);
       }},
      {"unknown surface parameter", StatusCode::INVALID_ARGUMENT, "has no parameter 'r'",
       [](S& s) {
         v1::ObjectSpec o;
         o.mutable_parametric()->mutable_named()->set_name("sphere");
         (*o.mutable_parametric()->mutable_named()->mutable_parameters())["r"] = 1;
         return PlanObject(s, o);
       }},
      {"malformed mesh bytes", StatusCode::INVALID_ARGUMENT, "STL",
       [](S& s) { return PlanObject(s, Mesh("this is not a mesh")); }},
      {"empty mesh", StatusCode::INVALID_ARGUMENT, "empty",
       [](S& s) { return PlanObject(s, Mesh("")); }},
      {"NaN mesh vertex", StatusCode::INVALID_ARGUMENT, "finite",
       [](S& s) { return PlanObject(s, Mesh(NanStl())); }},
      {"mesh claiming 10^8 triangles", StatusCode::INVALID_ARGUMENT, "triangles",
       [](S& s) {
         std::string bytes(84 + 50, '\0');
         const std::uint32_t count = 100'000'000;
         std::memcpy(&bytes[80], &count, 4);
         return PlanObject(s, Mesh(bytes));
       }},
      {"garbage OBJ", StatusCode::INVALID_ARGUMENT, "",
       [](S& s) { return PlanObject(s, Mesh("v 1 2\nf 1 2 3 4 5\n", v1::MESH_FORMAT_OBJ)); }},
      {"zero deadline", StatusCode::DEADLINE_EXCEEDED, "",
       [](S& s) {
         grpc::ClientContext context;
         context.set_deadline(std::chrono::system_clock::now());
         v1::PlanGraspsResponse response;
         return s.PlanGrasps(&context, PlanOf(Cylinder(), "graspd.test.good_style"), &response);
       }},
      {"upload by id", StatusCode::INVALID_ARGUMENT, "not an object_id",
       [](S& s) {
         v1::UploadObjectRequest r;
         r.mutable_object()->set_object_id("sha256:abc");
         v1::UploadObjectResponse response;
         return s.UploadObject(Context().get(), r, &response);
       }},
      {"FK with NaN spread", StatusCode::INVALID_ARGUMENT, "spread",
       [](S& s) {
         v1::GetHandKinematicsRequest r;
         r.mutable_joints()->set_spread_rad(kNaN);
         v1::GetHandKinematicsResponse response;
         return s.GetHandKinematics(Context().get(), r, &response);
       }},
      {"FK beyond the proximal limit", StatusCode::INVALID_ARGUMENT, "proximal",
       [](S& s) {
         v1::GetHandKinematicsRequest r;
         for (int k = 0; k < 3; ++k)
           r.mutable_joints()->add_proximal_rad(3.0);
         v1::GetHandKinematicsResponse response;
         return s.GetHandKinematics(Context().get(), r, &response);
       }},
      {"FK with two proximal angles", StatusCode::INVALID_ARGUMENT, "need 3",
       [](S& s) {
         v1::GetHandKinematicsRequest r;
         r.mutable_joints()->add_proximal_rad(0.1);
         r.mutable_joints()->add_proximal_rad(0.1);
         v1::GetHandKinematicsResponse response;
         return s.GetHandKinematics(Context().get(), r, &response);
       }},
      {"plugin that throws", StatusCode::INTERNAL, "plan exploded",
       [](S& s) { return Plan(s, PlanOf(Cylinder(), "graspd.test.throws_in_plan")); }},
      {"plugin whose factory throws", StatusCode::INTERNAL, "constructor exploded",
       [](S& s) { return Plan(s, PlanOf(Cylinder(), "graspd.test.throws_in_create")); }},
      {"evaluate with a negative trajectory rate", StatusCode::INVALID_ARGUMENT,
       "trajectory_rate_hz",
       [](S& s) {
         v1::EvaluateGraspsRequest r;
         *r.mutable_object() = Cylinder();
         *r.add_styles() = Style("graspd.test.good_style");
         r.set_trajectory_rate_hz(-5);
         std::vector<v1::EvaluateGraspsEvent> events;
         return Evaluate(s, r, &events);
       }},
      {"evaluate with a NaN pose", StatusCode::INVALID_ARGUMENT, "object_pose_in_world",
       [](S& s) {
         v1::EvaluateGraspsRequest r;
         *r.mutable_object() = Cylinder();
         *r.add_styles() = Style("graspd.test.good_style");
         r.mutable_object_pose_in_world()->mutable_position_m()->set_x(kNaN);
         std::vector<v1::EvaluateGraspsEvent> events;
         return Evaluate(s, r, &events);
       }},
      {"evaluate with a zero quaternion", StatusCode::INVALID_ARGUMENT, "quaternion",
       [](S& s) {
         v1::EvaluateGraspsRequest r;
         *r.mutable_object() = Cylinder();
         *r.add_styles() = Style("graspd.test.good_style");
         r.mutable_object_pose_in_world()->mutable_orientation();
         std::vector<v1::EvaluateGraspsEvent> events;
         return Evaluate(s, r, &events);
       }},
      {"evaluate with an absurd time step", StatusCode::INVALID_ARGUMENT, "time_step_s",
       [](S& s) {
         v1::EvaluateGraspsRequest r;
         *r.mutable_object() = Cylinder();
         *r.add_styles() = Style("graspd.test.good_style");
         r.mutable_protocol()->set_time_step_s(1.0);
         std::vector<v1::EvaluateGraspsEvent> events;
         return Evaluate(s, r, &events);
       }},
      // Every field of the trial protocol is read and checked, none ignored.
      {"lift height NaN", StatusCode::INVALID_ARGUMENT, "protocol.lift.lift_height_m",
       [](S& s) {
         return EvaluateChanged(
             s, [](auto& r) { r.mutable_protocol()->mutable_lift()->set_lift_height_m(kNaN); });
       }},
      {"lift height 2 m", StatusCode::INVALID_ARGUMENT, "protocol.lift.lift_height_m = 2",
       [](S& s) {
         return EvaluateChanged(
             s, [](auto& r) { r.mutable_protocol()->mutable_lift()->set_lift_height_m(2.0); });
       }},
      {"negative hold", StatusCode::INVALID_ARGUMENT, "protocol.lift.hold_s = -1",
       [](S& s) {
         return EvaluateChanged(
             s, [](auto& r) { r.mutable_protocol()->mutable_lift()->set_hold_s(-1.0); });
       }},
      {"hold of 1e9 s", StatusCode::INVALID_ARGUMENT, "protocol.lift.hold_s",
       [](S& s) {
         return EvaluateChanged(
             s, [](auto& r) { r.mutable_protocol()->mutable_lift()->set_hold_s(1e9); });
       }},
      {"shake's lift NaN", StatusCode::INVALID_ARGUMENT, "protocol.shake.lift.hold_s",
       [](S& s) {
         return EvaluateChanged(s, [](auto& r) {
           r.mutable_protocol()->mutable_shake()->mutable_lift()->set_hold_s(kNaN);
         });
       }},
      {"negative shake duration", StatusCode::INVALID_ARGUMENT, "protocol.shake.duration_s",
       [](S& s) {
         return EvaluateChanged(
             s, [](auto& r) { r.mutable_protocol()->mutable_shake()->set_duration_s(-2.0); });
       }},
      {"unknown evaluation mode", StatusCode::INVALID_ARGUMENT, "mode = 99",
       [](S& s) {
         return EvaluateChanged(s,
                                [](auto& r) { r.set_mode(static_cast<v1::EvaluationMode>(99)); });
       }},
      {"name of 500 characters by object id", StatusCode::INVALID_ARGUMENT, "name",
       [](S& s) {
         v1::ObjectSpec o;
         o.set_object_id("sha256:0000");
         o.set_name(std::string(500, 'n'));
         return PlanObject(s, o);
       }},
      {"mesh of no format anyone can tell", StatusCode::INVALID_ARGUMENT,
       "cannot tell the mesh format",
       [](S& s) { return PlanObject(s, Mesh("this is not a mesh", v1::MESH_FORMAT_UNSPECIFIED)); }},
      {"unknown mesh format", StatusCode::INVALID_ARGUMENT, "format = 9",
       [](S& s) { return PlanObject(s, Mesh(CubeObj(), static_cast<v1::MeshFormat>(9))); }},
      {"NaN mesh scale", StatusCode::INVALID_ARGUMENT, "scale_to_m",
       [](S& s) {
         v1::ObjectSpec o = Mesh(CubeObj(), v1::MESH_FORMAT_OBJ);
         o.mutable_mesh()->set_scale_to_m(kNaN);
         return PlanObject(s, o);
       }},
  };
  ASSERT_GE(table.size(), 30u);
  for (const BadRequest& bad : table) {
    const grpc::Status status = bad.call(*stub_);
    EXPECT_EQ(status.error_code(), bad.code) << bad.what << ": " << status.error_message();
    EXPECT_NE(status.error_message().find(bad.fragment), std::string::npos)
        << bad.what << ": " << status.error_message();
    ASSERT_TRUE(Serving(channel_)) << "server unhealthy after: " << bad.what;
  }
  // And it still does real work.
  EXPECT_TRUE(PlanObject(*stub_, Cylinder()).ok());
}

// The name rule holds for an object already cached: a re-upload with a 500-character name is
// refused like a first upload.
TEST_F(GraspdService, LongNameIsRefusedOnACachedReUpload) {
  v1::UploadObjectRequest upload;
  *upload.mutable_object() = Cylinder(0.0311);
  v1::UploadObjectResponse response;
  ASSERT_TRUE(stub_->UploadObject(Context().get(), upload, &response).ok());
  upload.mutable_object()->set_name(std::string(500, 'n'));
  const grpc::Status again = stub_->UploadObject(Context().get(), upload, &response);
  EXPECT_EQ(again.error_code(), StatusCode::INVALID_ARGUMENT) << again.error_message();
  EXPECT_NE(again.error_message().find("object.name"), std::string::npos) << again.error_message();
}

v1::UploadObjectResponse UploadMesh(v1::GraspService::Stub& stub, const v1::ObjectSpec& mesh,
                                    grpc::Status* status) {
  v1::UploadObjectRequest upload;
  *upload.mutable_object() = mesh;
  v1::UploadObjectResponse response;
  *status = stub.UploadObject(Context().get(), upload, &response);
  return response;
}

// MESH_FORMAT_UNSPECIFIED: the format is told from the bytes (OBJ and PLY here, which were
// once read as STL and refused).
TEST_F(GraspdService, UnnamedMeshFormatIsGuessedFromTheBytes) {
  for (const std::string& bytes : {CubeObj(), CubePly()}) {
    grpc::Status status;
    const v1::UploadObjectResponse r =
        UploadMesh(*stub_, Mesh(bytes, v1::MESH_FORMAT_UNSPECIFIED), &status);
    ASSERT_TRUE(status.ok()) << status.error_message() << "\n" << bytes.substr(0, 40);
    EXPECT_NEAR(r.summary().volume_m3(), 1.25e-4, 1e-9);
  }
}

// scale_to_m: a box of 50 file units at 1 mm each is 5 cm, 1.25e-4 m^3.
TEST_F(GraspdService, MeshScaleTurnsFileUnitsIntoMetres) {
  v1::ObjectSpec mesh = Mesh(CubeObj(50.0), v1::MESH_FORMAT_OBJ);
  mesh.mutable_mesh()->set_scale_to_m(0.001);
  grpc::Status status;
  const v1::UploadObjectResponse r = UploadMesh(*stub_, mesh, &status);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_NEAR(r.summary().volume_m3(), 1.25e-4, 1e-9);
  EXPECT_NEAR(r.summary().bounding_box_max_m().x(), 0.05, 1e-7);
}

// A mesh over --max-mesh-triangles is RESOURCE_EXHAUSTED (a limit, as the proto says), and a
// malformed one is still INVALID_ARGUMENT.
TEST(GraspdLimits, MeshOverTheTriangleLimitIsResourceExhausted) {
  auto server = StartServer({"--max-mesh-triangles", "8"});
  auto stub = v1::GraspService::NewStub(Connect(server->address()));
  grpc::Status status;
  UploadMesh(*stub, Mesh(CubeObj(), v1::MESH_FORMAT_OBJ), &status);  // 12 triangles
  EXPECT_EQ(status.error_code(), StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_NE(status.error_message().find("max_triangles = 8"), std::string::npos)
      << status.error_message();
  UploadMesh(*stub, Mesh("v 1 2\nf 1 2 3 4 5\n", v1::MESH_FORMAT_OBJ), &status);
  EXPECT_EQ(status.error_code(), StatusCode::INVALID_ARGUMENT) << status.error_message();
}

// A style that honours the SDK's cancellation flag stops when its PlanGrasps call passes its
// deadline: the only worker is free again at once, not when the style would have finished.
TEST(GraspdLimits, PlanGraspsDeadlineStopsTheStyle) {
  auto server = StartServer({"--workers", "1"});
  auto stub = v1::GraspService::NewStub(Connect(server->address()));
  v1::PlanGraspsRequest slow = PlanOf(Cylinder(), "graspd.test.good_style");
  (*slow.mutable_styles(0)->mutable_options())["delay_s"].set_number(5.0);
  v1::PlanGraspsResponse response;
  EXPECT_EQ(stub->PlanGrasps(Context(0.3).get(), slow, &response).error_code(),
            StatusCode::DEADLINE_EXCEEDED);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_TRUE(PlanObject(*stub, Cylinder()).ok());
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(waited, 2.0) << "the next call waited for the cancelled style";
}

// The lift protocol's fields reach the trial: a 0.25 m lift with a 0.2 s hold raises the palm
// 0.25 m (not the preset's 0.1 m) and simulates less time than the preset's 1 s hold.
TEST(GraspdEvaluation, LiftHeightAndHoldTimeShapeTheTrial) {
  client::LocalServerOptions options;
  options.binary = kGraspd;
  options.extra_args = {"--plugin-dir", kPlugins, "--workers", "2"};
  client::LocalServer server(options);
  auto stub = v1::GraspService::NewStub(Connect(server.address()));
  v1::EvaluateGraspsRequest request;
  v1::BoxPrimitive* box = request.mutable_object()->mutable_primitive()->mutable_box();
  box->mutable_size_m()->set_x(0.05);
  box->mutable_size_m()->set_y(0.07);
  box->mutable_size_m()->set_z(0.09);
  request.mutable_object()->set_mass_kg(0.3);
  *request.add_styles() = Style("graspd.style.base_plane");
  request.mutable_styles(0)->set_max_candidates(1);
  request.set_seed(20240601);
  request.set_trajectory_rate_hz(30);
  struct Trial {
    double simulated_s = 0.0, palm_rise_m = 0.0;
    v1::Outcome outcome = v1::OUTCOME_UNSPECIFIED;
  };
  const auto run = [&](double height_m, double hold_s) {
    request.mutable_protocol()->mutable_lift()->set_lift_height_m(height_m);
    request.mutable_protocol()->mutable_lift()->set_hold_s(hold_s);
    std::vector<v1::EvaluateGraspsEvent> events;
    const grpc::Status status = Evaluate(*stub, request, &events);
    EXPECT_TRUE(status.ok()) << status.error_message();
    Trial trial;
    for (const auto& e : events) {
      if (!e.has_outcome()) continue;
      const v1::TrialResult& t = e.outcome().trial();
      trial.simulated_s = t.simulated_s();
      trial.outcome = t.outcome();
      const auto& samples = t.trajectory().samples();
      if (samples.empty()) continue;
      double top = samples[0].palm_pose_in_world().position_m().z();
      for (const auto& sample : samples)
        top = std::max(top, sample.palm_pose_in_world().position_m().z());
      trial.palm_rise_m = top - samples[0].palm_pose_in_world().position_m().z();
    }
    return trial;
  };
  const Trial preset = run(0.0, 0.0);
  const Trial changed = run(0.25, 0.2);
  ASSERT_EQ(preset.outcome, v1::OUTCOME_HELD);
  ASSERT_EQ(changed.outcome, v1::OUTCOME_HELD);
  std::printf("preset: %.3f s, palm up %.4f m; 0.25 m / 0.2 s: %.3f s, palm up %.4f m\n",
              preset.simulated_s, preset.palm_rise_m, changed.simulated_s, changed.palm_rise_m);
  EXPECT_NEAR(preset.palm_rise_m, 0.1, 0.01);
  EXPECT_NEAR(changed.palm_rise_m, 0.25, 0.01);
  // 0.8 s less hold, 0.29 s more lift (0.25 m takes 0.5 sqrt(2.5) s).
  EXPECT_NEAR(preset.simulated_s - changed.simulated_s, 0.8 - (0.5 * std::sqrt(2.5) - 0.5), 0.05);
}

// A message beyond the server's limit is RESOURCE_EXHAUSTED, and the server goes on.
TEST(GraspdLimits, OversizeMessageIsRefused) {
  auto server = StartServer({"--max-message-bytes", "1048576"});
  auto channel = Connect(server->address());
  auto stub = v1::GraspService::NewStub(channel);
  v1::PlanGraspsRequest request = PlanOf(Mesh(std::string(2 << 20, 'x')), "graspd.test.good_style");
  const grpc::Status status = Plan(*stub, request);
  EXPECT_EQ(status.error_code(), StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_TRUE(Serving(channel));
}

// With one worker and no queue, a burst of work gets RESOURCE_EXHAUSTED for the excess.
TEST(GraspdLimits, FullQueueAnswersResourceExhausted) {
  auto server = StartServer({"--workers", "1", "--queue-capacity", "0"});
  auto channel = Connect(server->address());
  auto stub = v1::GraspService::NewStub(channel);
  std::vector<std::future<grpc::Status>> calls;
  for (int i = 0; i < 8; ++i) {
    calls.push_back(std::async(std::launch::async, [&stub] {
      v1::EvaluateGraspsRequest r;
      *r.mutable_object() = Cylinder();
      *r.add_styles() = Style("graspd.test.good_style");
      // Each call holds the one worker for 0.5 s, so the burst must overflow.
      (*r.mutable_styles(0)->mutable_options())["delay_s"].set_number(0.5);
      std::vector<v1::EvaluateGraspsEvent> events;
      return Evaluate(*stub, r, &events);
    }));
  }
  int exhausted = 0, ok = 0;
  for (auto& c : calls) {
    const grpc::Status s = c.get();
    if (s.error_code() == StatusCode::RESOURCE_EXHAUSTED) ++exhausted;
    if (s.ok()) ++ok;
  }
  EXPECT_GE(ok, 1);
  EXPECT_GE(exhausted, 1);
  EXPECT_TRUE(Serving(channel));
}

// A bearer token: missing or wrong is UNAUTHENTICATED, right is served.
TEST(GraspdSecurity, BearerTokenIsRequired) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("graspd_token_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "token") << "0123456789abcdef0123\n";
  auto server = StartServer({"--auth-token-file", (dir / "token").string()});
  auto stub = v1::GraspService::NewStub(Connect(server->address()));
  v1::ListPluginsResponse response;
  EXPECT_EQ(stub->ListPlugins(Context().get(), {}, &response).error_code(),
            StatusCode::UNAUTHENTICATED);
  auto wrong = Context();
  wrong->AddMetadata("authorization", "Bearer not-the-token-at-all");
  EXPECT_EQ(stub->ListPlugins(wrong.get(), {}, &response).error_code(),
            StatusCode::UNAUTHENTICATED);
  auto right = Context();
  right->AddMetadata("authorization", "Bearer 0123456789abcdef0123");
  EXPECT_TRUE(stub->ListPlugins(right.get(), {}, &response).ok());
  std::filesystem::remove_all(dir);
}

// A graspd started with a pipe on its stdout, for servers LocalServer cannot health-check.
class RawServer {
 public:
  explicit RawServer(const std::vector<std::string>& args) {
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("pipe");
    pid_ = fork();
    if (pid_ == 0) {
      dup2(fds[1], STDOUT_FILENO);
      close(fds[0]);
      std::vector<std::string> all = {kGraspd, "--listen", "127.0.0.1:0", "--plugin-dir",
                                      kTestPlugins};
      all.insert(all.end(), args.begin(), args.end());
      std::vector<char*> argv;
      for (std::string& a : all)
        argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(fds[1]);
    out_ = fdopen(fds[0], "r");
    char line[256] = {};
    while (out_ != nullptr && fgets(line, sizeof line, out_) != nullptr) {
      const std::string text = line;
      const std::string prefix = "graspd listening on ";
      if (text.rfind(prefix, 0) == 0) {
        address_ = text.substr(prefix.size());
        address_.erase(address_.find_last_not_of('\n') + 1);
        break;
      }
    }
    if (address_.empty()) throw std::runtime_error("graspd did not print its address");
  }
  ~RawServer() {
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
    if (out_ != nullptr) fclose(out_);
  }
  const std::string& address() const { return address_; }

 private:
  pid_t pid_ = -1;
  FILE* out_ = nullptr;
  std::string address_;
};

// TLS with a self-signed certificate: a client that does not trust it cannot connect; one
// that does is served.
TEST(GraspdSecurity, TlsRefusesClientsWithoutTheCertificate) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("graspd_tls_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string command =
      "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost "
      "-addext subjectAltName=DNS:localhost,IP:127.0.0.1 -keyout " +
      (dir / "key.pem").string() + " -out " + (dir / "cert.pem").string() + " 2>/dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << "openssl failed";
  // LocalServer checks health over plaintext, so this one is started and read by hand.
  RawServer server_process(
      {"--tls-cert", (dir / "cert.pem").string(), "--tls-key", (dir / "key.pem").string()});
  const RawServer* server = &server_process;
  std::ifstream in(dir / "cert.pem");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string cert = buffer.str();
  grpc::SslCredentialsOptions trusted;
  trusted.pem_root_certs = cert;
  auto good = v1::GraspService::NewStub(
      grpc::CreateChannel(server->address(), grpc::SslCredentials(trusted)));
  v1::ListPluginsResponse response;
  EXPECT_TRUE(good->ListPlugins(Context(10).get(), {}, &response).ok());
  auto plain = v1::GraspService::NewStub(
      grpc::CreateChannel(server->address(), grpc::InsecureChannelCredentials()));
  EXPECT_EQ(plain->ListPlugins(Context(5).get(), {}, &response).error_code(),
            StatusCode::UNAVAILABLE);
  auto untrusted =
      v1::GraspService::NewStub(grpc::CreateChannel(server->address(), grpc::SslCredentials({})));
  EXPECT_EQ(untrusted->ListPlugins(Context(5).get(), {}, &response).error_code(),
            StatusCode::UNAVAILABLE);
  std::filesystem::remove_all(dir);
}

// SIGTERM: health goes NOT_SERVING, a call in flight completes, graspd exits 0.
TEST(GraspdLifecycle, SigtermDrainsInFlightWork) {
  auto server = StartServer({"--grace-period", "30"});
  auto channel = Connect(server->address());
  auto stub = v1::GraspService::NewStub(channel);
  auto call = std::async(std::launch::async, [&stub] {
    v1::EvaluateGraspsRequest r;
    *r.mutable_object() = Cylinder();
    *r.add_styles() = Style("graspd.test.good_style");
    // Still planning when SIGTERM arrives: the drain must let it finish.
    (*r.mutable_styles(0)->mutable_options())["delay_s"].set_number(1.0);
    std::vector<v1::EvaluateGraspsEvent> events;
    grpc::Status status = Evaluate(*stub, r, &events);
    return std::make_pair(status, events.empty() ? false : events.back().has_done());
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(kill(server->pid(), SIGTERM), 0);
  const auto [status, finished] = call.get();
  EXPECT_TRUE(status.ok()) << status.error_message();
  EXPECT_TRUE(finished);
  const int wait_status = server->Stop();
  EXPECT_TRUE(WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0) << wait_status;
}

// Two servers cannot share a port: the second refuses to start (exit 3).
TEST(GraspdLifecycle, PortInUseIsRefused) {
  auto server = StartServer();
  const std::string port = server->address().substr(server->address().rfind(':') + 1);
  const std::string command = kGraspd + " --listen 127.0.0.1:" + port + " --plugin-dir " +
                              kTestPlugins + " >/dev/null 2>&1";
  const int status = std::system(command.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 3) << status;
}

// A bad config file exits 2 with a message naming the key.
TEST(GraspdLifecycle, BadConfigExitsNonZero) {
  const auto file =
      std::filesystem::temp_directory_path() / ("graspd_bad_" + std::to_string(getpid()) + ".yaml");
  std::ofstream(file) << "listen: 127.0.0.1:0\nworkerz: 4\n";
  const std::string command = kGraspd + " --config " + file.string() + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[256];
  while (fgets(buffer, sizeof buffer, pipe))
    output += buffer;
  const int status = pclose(pipe);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << status;
  EXPECT_NE(output.find("unknown key 'workerz'"), std::string::npos) << output;
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace graspd
