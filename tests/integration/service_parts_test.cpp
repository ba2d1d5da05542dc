// Tests of the service's parts without a server: the trial settings EvaluateGrasps builds from
// a request (server/service/evaluation.h), the bound on EvaluateGrasps' queue of unwritten
// events (evaluate_reactor.h) and the image size read from a PNG/JPEG header
// (server/vision/image.h). They live with the integration tests, whose suites drive the same
// code through a real graspd.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <thread>
#include <variant>

#include "server/service/evaluate_reactor.h"
#include "server/service/evaluation.h"
#include "server/vision/image.h"

namespace graspd::service {
namespace {

using namespace std::chrono_literals;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <class PhaseT>
std::vector<PhaseT> PhasesOf(const sim::TrialProtocol& protocol) {
  std::vector<PhaseT> out;
  for (const sim::Phase& phase : protocol.phases) {
    if (const auto* p = std::get_if<PhaseT>(&phase)) out.push_back(*p);
  }
  return out;
}

// TrialThresholds.slip_rotation_rad: 0 means 0.35 rad, as types.proto says (the simulator's own
// default: the API and the C++ callers judge slips alike).
TEST(PrepareEvaluation, DefaultSlipRotationIsTheDocumentedOne) {
  const absl::StatusOr<EvaluationSettings> settings = PrepareEvaluation({});
  ASSERT_TRUE(settings.ok()) << settings.status();
  EXPECT_DOUBLE_EQ(settings->protocol.thresholds.slip_rotation_rad, 0.35);
  v1::EvaluateGraspsRequest request;
  request.mutable_protocol()->mutable_thresholds()->set_slip_rotation_rad(0.5);
  EXPECT_DOUBLE_EQ(PrepareEvaluation(request)->protocol.thresholds.slip_rotation_rad, 0.5);
}

// A lift of 0.3 m held 2.5 s: the Lift phase rises 0.3 m (over more time than the preset's
// 0.5 s, its peak acceleration unchanged), the Hold phase lasts 2.5 s.
TEST(PrepareEvaluation, LiftFieldsReachThePhases) {
  v1::EvaluateGraspsRequest request;
  request.mutable_protocol()->mutable_lift()->set_lift_height_m(0.3);
  request.mutable_protocol()->mutable_lift()->set_hold_s(2.5);
  const absl::StatusOr<EvaluationSettings> settings = PrepareEvaluation(request);
  ASSERT_TRUE(settings.ok()) << settings.status();
  const auto lifts = PhasesOf<sim::LiftPhase>(settings->protocol);
  const auto holds = PhasesOf<sim::HoldPhase>(settings->protocol);
  ASSERT_EQ(lifts.size(), 1u);
  ASSERT_EQ(holds.size(), 1u);
  EXPECT_DOUBLE_EQ(lifts[0].distance_m, 0.3);
  EXPECT_DOUBLE_EQ(lifts[0].duration_s, 0.5 * std::sqrt(3.0));
  EXPECT_DOUBLE_EQ(holds[0].duration_s, 2.5);
  // 0 for both: the preset.
  const absl::StatusOr<EvaluationSettings> preset = PrepareEvaluation({});
  EXPECT_DOUBLE_EQ(PhasesOf<sim::LiftPhase>(preset->protocol)[0].distance_m, 0.1);
  EXPECT_DOUBLE_EQ(PhasesOf<sim::LiftPhase>(preset->protocol)[0].duration_s, 0.5);
  EXPECT_DOUBLE_EQ(PhasesOf<sim::HoldPhase>(preset->protocol)[0].duration_s, 1.0);
}

// Shake: its lift, and a total duration the two shakes (z, then x) share.
TEST(PrepareEvaluation, ShakeFieldsReachThePhases) {
  v1::EvaluateGraspsRequest request;
  v1::ShakeProtocol* shake = request.mutable_protocol()->mutable_shake();
  shake->mutable_lift()->set_lift_height_m(0.05);
  shake->mutable_lift()->set_hold_s(0.4);
  shake->set_duration_s(3.0);
  const absl::StatusOr<EvaluationSettings> settings = PrepareEvaluation(request);
  ASSERT_TRUE(settings.ok()) << settings.status();
  EXPECT_DOUBLE_EQ(PhasesOf<sim::LiftPhase>(settings->protocol)[0].distance_m, 0.05);
  EXPECT_DOUBLE_EQ(PhasesOf<sim::HoldPhase>(settings->protocol)[0].duration_s, 0.4);
  const auto shakes = PhasesOf<sim::ShakePhase>(settings->protocol);
  ASSERT_EQ(shakes.size(), 2u);
  EXPECT_DOUBLE_EQ(shakes[0].duration_s + shakes[1].duration_s, 3.0);
}

// Out-of-range protocol numbers and an unknown mode are InvalidArgument naming the field.
TEST(PrepareEvaluation, BadProtocolFieldsAreRefusedByName) {
  struct Case {
    std::function<void(v1::EvaluateGraspsRequest&)> change;
    const char* field;
  };
  const Case cases[] = {
      {[](auto& r) { r.mutable_protocol()->mutable_lift()->set_lift_height_m(kNaN); },
       "protocol.lift.lift_height_m"},
      {[](auto& r) { r.mutable_protocol()->mutable_lift()->set_lift_height_m(-0.1); },
       "protocol.lift.lift_height_m"},
      {[](auto& r) { r.mutable_protocol()->mutable_lift()->set_hold_s(1e9); },
       "protocol.lift.hold_s"},
      {[](auto& r) { r.mutable_protocol()->mutable_shake()->mutable_lift()->set_hold_s(-1); },
       "protocol.shake.lift.hold_s"},
      {[](auto& r) { r.mutable_protocol()->mutable_shake()->set_duration_s(kNaN); },
       "protocol.shake.duration_s"},
      {[](auto& r) { r.mutable_protocol()->mutable_gravity6()->set_per_direction_s(6); },
       "protocol.gravity6.per_direction_s"},
      {[](auto& r) { r.mutable_protocol()->mutable_tug()->set_per_direction_s(kNaN); },
       "protocol.tug.per_direction_s"},
      {[](auto& r) { r.set_mode(static_cast<v1::EvaluationMode>(99)); }, "mode = 99"},
  };
  for (const Case& c : cases) {
    v1::EvaluateGraspsRequest request;
    c.change(request);
    const absl::StatusOr<EvaluationSettings> settings = PrepareEvaluation(request);
    ASSERT_FALSE(settings.ok()) << c.field;
    EXPECT_EQ(settings.status().code(), absl::StatusCode::kInvalidArgument) << c.field;
    EXPECT_NE(settings.status().message().find(c.field), std::string::npos)
        << settings.status().message();
  }
}

v1::EvaluateGraspsEvent EventOfBytes(std::size_t bytes) {
  v1::EvaluateGraspsEvent event;
  event.mutable_progress()->set_stage(std::string(bytes, 's'));
  return event;
}

// Polls `done` for up to 5 s (the machine may be busy); then waits 100 ms more so that a job
// that should be blocked has had the time to run past its bound if it could.
template <class Predicate>
bool SettlesOn(Predicate done) {
  const auto until = std::chrono::steady_clock::now() + 5s;
  while (!done() && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(5ms);
  std::this_thread::sleep_for(100ms);
  return done();
}

// A reactor not bound to a call: gRPC keeps its StartWrite/Finish until a call binds it (never
// here), so a test plays the client by calling OnWriteDone.
struct UnboundCall {
  explicit UnboundCall(EvaluateStreamLimits limits)
      : stream(std::make_shared<EvaluateStream>(limits)), reactor(new EvaluateReactor(stream)) {}
  ~UnboundCall() { reactor->OnDone(); }  // deletes it
  std::shared_ptr<EvaluateStream> stream;
  EvaluateReactor* reactor;
};

// A job pushing faster than the client reads waits once the queue is over its bound, and goes
// on as writes complete: the queue never holds more than the bound and one event.
TEST(EvaluateStream, PushWaitsWhileTheQueueIsFull) {
  EvaluateStreamLimits limits;
  limits.max_queued_events = 4;
  limits.max_queued_bytes = 1 << 20;
  limits.max_stall = 10s;
  UnboundCall call(limits);
  std::atomic<int> pushed{0};
  std::thread job([&] {
    for (int i = 0; i < 20; ++i) {
      if (!call.stream->Push(EventOfBytes(100))) return;
      ++pushed;
    }
  });
  // One event is in flight (its write does not complete), five queued: the sixth Push waits.
  EXPECT_TRUE(SettlesOn([&] { return pushed.load() == 5; })) << pushed.load();
  EXPECT_EQ(call.stream->queued_events(), 5u);
  for (int written = 1; written <= 15; ++written) {
    call.reactor->OnWriteDone(true);
    EXPECT_TRUE(SettlesOn([&] { return pushed.load() == 5 + written; })) << written;
    EXPECT_LE(call.stream->queued_events(), 5u);
  }
  job.join();
  EXPECT_EQ(pushed.load(), 20);
}

// The byte bound holds as the event bound does.
TEST(EvaluateStream, TheByteBoundHoldsToo) {
  EvaluateStreamLimits limits;
  limits.max_queued_events = 1000;
  limits.max_queued_bytes = 10'000;
  limits.max_stall = 10s;
  UnboundCall call(limits);
  std::atomic<int> pushed{0};
  std::thread job([&] {
    for (int i = 0; i < 10; ++i) {
      if (!call.stream->Push(EventOfBytes(4'000))) return;
      ++pushed;
    }
  });
  // 1 in flight, 3 queued (12 kB: over the bound, so the fourth Push waits).
  EXPECT_TRUE(SettlesOn([&] { return pushed.load() == 3; })) << pushed.load();
  EXPECT_LE(call.stream->queued_bytes(), 10'000u + 4'100u);
  for (int written = 1; written <= 7; ++written) {
    call.reactor->OnWriteDone(true);
    EXPECT_TRUE(SettlesOn([&] { return pushed.load() == 3 + written; })) << written;
  }
  job.join();
  EXPECT_EQ(pushed.load(), 10);
}

// A client that reads nothing for max_stall: the job's Push gives up, the queue is dropped and
// the call is marked cancelled so the job stops.
TEST(EvaluateStream, AStalledClientStopsTheJob) {
  EvaluateStreamLimits limits;
  limits.max_queued_events = 2;
  limits.max_stall = 100ms;
  UnboundCall call(limits);
  bool accepted = true;
  for (int i = 0; i < 10 && accepted; ++i)
    accepted = call.stream->Push(EventOfBytes(10));
  EXPECT_FALSE(accepted);
  EXPECT_TRUE(call.stream->cancelled());
  EXPECT_EQ(call.stream->queued_events(), 0u);
  EXPECT_FALSE(call.stream->Push(EventOfBytes(10)));
}

// A cancelled call wakes a waiting job at once.
TEST(EvaluateStream, CancelWakesAWaitingJob) {
  EvaluateStreamLimits limits;
  limits.max_queued_events = 1;
  limits.max_stall = 60s;
  UnboundCall call(limits);
  std::thread job([&] {
    while (call.stream->Push(EventOfBytes(10))) {
    }
  });
  EXPECT_TRUE(SettlesOn([&] { return call.stream->queued_events() == 2; }));
  const auto start = std::chrono::steady_clock::now();
  call.reactor->OnCancel();
  job.join();
  EXPECT_LT(std::chrono::steady_clock::now() - start, 1s);
}

std::string PngHeader(std::uint32_t width, std::uint32_t height) {
  std::string b = "\x89PNG\r\n\x1a\n";
  b += std::string("\0\0\0\x0dIHDR", 8);
  for (std::uint32_t v : {width, height}) {
    for (int shift = 24; shift >= 0; shift -= 8)
      b += static_cast<char>((v >> shift) & 0xFF);
  }
  b += std::string("\x08\x00\x00\x00\x00", 5);
  return b;
}

// SOI, an APP0 segment, a fill byte, then SOF0 with height and width.
std::string JpegHeader(std::uint16_t width, std::uint16_t height) {
  std::string b = "\xFF\xD8";
  b += std::string("\xFF\xE0\x00\x06JFIF", 8);
  b += "\xFF";
  b += std::string("\xFF\xC0\x00\x0B\x08", 5);
  b += {static_cast<char>(height >> 8), static_cast<char>(height & 0xFF),
        static_cast<char>(width >> 8), static_cast<char>(width & 0xFF)};
  b += std::string("\x01\x01\x11\x00", 4);
  return b;
}

// The header alone gives the size, and DecodeImage refuses an over-limit one from it.
TEST(EncodedImageSize, ReadsPngAndJpegHeaders) {
  const auto png = vision::ReadEncodedImageSize(PngHeader(20000, 30000));
  ASSERT_TRUE(png.ok()) << png.status();
  EXPECT_EQ(png->width, 20000);
  EXPECT_EQ(png->height, 30000);
  const auto jpeg = vision::ReadEncodedImageSize(JpegHeader(640, 480));
  ASSERT_TRUE(jpeg.ok()) << jpeg.status();
  EXPECT_EQ(jpeg->width, 640);
  EXPECT_EQ(jpeg->height, 480);
  const auto huge = vision::DecodeImage(PngHeader(20000, 20000), "frame 0 left");
  ASSERT_FALSE(huge.ok());
  EXPECT_NE(huge.status().message().find("frame 0 left size 20000x20000"), std::string::npos)
      << huge.status().message();
  for (const std::string& cut : {PngHeader(1, 1).substr(0, 20), JpegHeader(1, 1).substr(0, 14),
                                 std::string("\xFF\xD8\xFF\xDA", 4)}) {
    EXPECT_FALSE(vision::ReadEncodedImageSize(cut).ok());
  }
}

}  // namespace
}  // namespace graspd::service
