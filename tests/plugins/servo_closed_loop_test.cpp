// graspd/tests/plugins/servo_closed_loop_test.cpp: the visual servo closed in the Bullet world
// (server/service/servo_session.h): grasps planned by a style plugin, the cga_servo controller
// loaded through the registry, the pose seen as the truth plus noise (TruthPlusNoise), and the
// lift check at the end. GRASPD_SERVO_TRACE=1 prints every 20th frame (eps, target, the object
// in the palm frame, joints, contacts) for diagnosing a loop that does not converge.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "server/geometry/primitive_object.h"
#include "server/hand/barrett_hand_model.h"
#include "server/plugin/registry.h"
#include "server/service/servo_session.h"
#include "server/sim/sim_hand.h"
#include "server/sim/sim_object.h"

#ifndef GRASPD_PLUGIN_DIR
#error "built with GRASPD_PLUGIN_DIR (tests/plugins/CMakeLists.txt)"
#endif

namespace graspd::service {
namespace {

// The frames a grasp may take: 10 s of camera frames at 60 Hz.
constexpr int kFrameBudget = 600;

const plugin::PluginRegistry& Registry() {
  static const auto* registry = [] {
    auto* r = new plugin::PluginRegistry();
    for (const plugin::LoadError& e : r->LoadDirectory(GRASPD_PLUGIN_DIR)) {
      ADD_FAILURE() << "plugin refused: " << e.path << ": " << e.message;
    }
    return r;
  }();
  return *registry;
}

struct Scene {
  std::shared_ptr<const geometry::ObjectModel> object;
  std::shared_ptr<const sim::SimObject> sim_object;
  std::shared_ptr<const sim::SimHand> hand;
  std::vector<plugin::ControllerTarget> targets;
};

// The quickstart's block (5 x 7 x 9 cm, 0.3 kg), planned once with the base-plane style.
const Scene& Block() {
  static const Scene* scene = [] {
    auto* s = new Scene();
    const hand::BarrettHandModel model = hand::BarrettHandModel::Builtin("bh8_282");
    s->hand = sim::SimHand::Create(model);
    s->object = geometry::PrimitiveObject::Create(geometry::Box{{0.05, 0.07, 0.09}});
    sim::SimObjectOptions options;
    options.mass_kg = 0.2;
    s->sim_object = sim::SimObject::Create(s->object, options);
    absl::StatusOr<plugin::StyleHandle> style =
        Registry().CreateGraspStyle("graspd.style.base_plane");
    EXPECT_TRUE(style.ok()) << style.status();
    if (!style.ok()) return s;
    plugin::StyleRequest request;
    request.object = s->object.get();
    request.hand = &s->hand->model();
    request.options = *style->ValidateOptions({});
    request.friction_coefficient = 0.8;
    request.seed = 7;
    request.max_candidates = 2;
    absl::StatusOr<plugin::StyleResult> plan = style->Plan(request);
    EXPECT_TRUE(plan.ok()) << plan.status();
    if (plan.ok()) s->targets = TargetsFromCandidates("graspd.style.base_plane", plan->candidates);
    return s;
  }();
  return *scene;
}

Eigen::Isometry3d Pose(double x, double y, double z, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

struct LoopResult {
  sim::ServoOutcome outcome;
  int frames = 0;
  bool converged = false;
};

// The scene of the paper's sec. 9.1: the hand waits, palm up, and the object is presented to
// it. Nominally the object stands where target 0 grasps it with the palm at the origin; each
// case moves it by `offset` (in W). The palm starts 8 cm below the origin, 2 cm off to the
// side and turned 0.15 rad.
LoopResult RunLoop(const Eigen::Isometry3d& offset, std::uint64_t seed) {
  const Scene& scene = Block();
  LoopResult r;
  if (scene.targets.empty()) {
    ADD_FAILURE() << "the base-plane style planned no reachable grasp";
    return r;
  }
  sim::ServoSetup setup;
  setup.hand = scene.hand;
  setup.object = scene.sim_object;
  setup.X_WO = offset * scene.targets[0].M_HO.ToIsometry();
  setup.X_WH =
      Eigen::Translation3d(0.02, 0.0, -0.08) * Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitX());
  setup.settings.object_friction = 1.0;
  absl::StatusOr<plugin::ControllerHandle> controller =
      Registry().CreateController("graspd.controller.cga_servo");
  EXPECT_TRUE(controller.ok()) << controller.status();
  if (!controller.ok()) return r;
  absl::StatusOr<plugin::OptionValues> options = controller->ValidateOptions({});
  SimulatedServo servo(setup, scene.targets, *std::move(controller), *options,
                       std::make_unique<sim::TruthPlusNoise>(0.001, 0.01, seed));
  ServoLoopSettings loop;
  if (std::getenv("GRASPD_SERVO_TRACE") != nullptr) {
    for (const plugin::ControllerTarget& t : scene.targets) {
      const Eigen::Vector3d p = t.M_HO.Translation();
      std::printf("target p_HO %.4f %.4f %.4f spread %.3f prox %.3f %.3f %.3f\n", p.x(), p.y(),
                  p.z(), t.joints.spread_rad, t.joints.proximal_rad[0], t.joints.proximal_rad[1],
                  t.joints.proximal_rad[2]);
    }
  }
  while (!servo.done()) {
    absl::StatusOr<ServoFrameReport> frame = servo.Step();
    if (!frame.ok()) {
      ADD_FAILURE() << frame.status();
      return r;
    }
    if (std::getenv("GRASPD_SERVO_TRACE") != nullptr && frame->frame % 20 == 0) {
      const Eigen::Isometry3d X_HO = frame->truth.X_WH.inverse() * frame->truth.X_WO;
      std::printf(
          "f %d eps %.3f tgt %d p_HO %.4f %.4f %.4f sp %.3f prox %.3f %.3f %.3f v %.3f "
          "links %d\n",
          frame->frame, frame->pose_error, frame->chosen_target, X_HO.translation().x(),
          X_HO.translation().y(), X_HO.translation().z(), frame->truth.joints.spread,
          frame->truth.joints.proximal[0], frame->truth.joints.proximal[1],
          frame->truth.joints.proximal[2], frame->velocity_rad_s.proximal_rad[0],
          frame->truth.contact_links);
    }
    if (servo.frames() > kFrameBudget) break;
  }
  r.frames = servo.frames();
  if (std::getenv("GRASPD_SERVO_TRACE") != nullptr) {
    const sim::ServoObservation& o = servo.world().Observe();
    const Eigen::Vector3d z = o.X_WH.linear().col(2);
    std::printf("end: z_H in W %.3f %.3f %.3f links %d\n", z.x(), z.y(), z.z(), o.contact_links);
    for (int l = 0; l < sim::kHandLinkCount; ++l) {
      if (o.link_touching[static_cast<std::size_t>(l)]) {
        std::printf("  touching %s\n",
                    std::string(sim::HandLinkName(static_cast<sim::HandLink>(l))).c_str());
      }
    }
  }
  r.converged = servo.done() && r.frames < loop.max_frames;
  absl::StatusOr<sim::ServoOutcome> outcome = servo.Finish();
  EXPECT_TRUE(outcome.ok()) << outcome.status();
  if (outcome.ok()) r.outcome = *outcome;
  return r;
}

// From five object poses (shifted up to 3 cm, turned up to 0.4 rad about the vertical) the
// servo converges within the frame budget and the lift check ends held.
TEST(ServoClosedLoop, HoldsFromFiveObjectPoses) {
  const std::vector<Eigen::Isometry3d> poses = {
      Pose(0.0, 0.0, 0.0, 0.0), Pose(0.03, 0.0, 0.0, 0.2), Pose(-0.02, 0.02, 0.0, -0.3),
      Pose(0.01, -0.03, 0.01, 0.4), Pose(-0.03, -0.01, -0.01, -0.1)};
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const LoopResult r = RunLoop(poses[i], 100 + i);
    EXPECT_TRUE(r.converged) << "pose " << i << ": " << r.frames << " frames";
    EXPECT_LE(r.frames, kFrameBudget) << "pose " << i;
    EXPECT_EQ(r.outcome.outcome, sim::Outcome::kHeld) << "pose " << i << ": " << r.outcome.reason;
    std::printf("pose %zu: %d frames, %s: %s\n", i, r.frames,
                std::string(sim::OutcomeName(r.outcome.outcome)).c_str(), r.outcome.reason.c_str());
  }
}

// The same seed gives the same loop: frame count and outcome (no clock, no global RNG).
TEST(ServoClosedLoop, IsDeterministic) {
  const LoopResult a = RunLoop(Pose(0.01, 0.0, 0.0, 0.1), 5);
  const LoopResult b = RunLoop(Pose(0.01, 0.0, 0.0, 0.1), 5);
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(a.outcome.reason, b.outcome.reason);
}

// A pose source that never sees the object (every frame "out of view").
class Blind final : public sim::PoseSource {
 public:
  sim::PoseReading Estimate(const sim::ServoObservation&) override {
    sim::PoseReading r;
    r.ok = false;
    r.status = "out of view";
    return r;
  }
};

// A blind loop never moves the hand and ends not reached, with the frames counted.
TEST(ServoClosedLoop, BlindLoopEndsNotReached) {
  const Scene& scene = Block();
  ASSERT_FALSE(scene.targets.empty());
  sim::ServoSetup setup;
  setup.hand = scene.hand;
  setup.object = scene.sim_object;
  setup.X_WH = Pose(0.0, 0.0, -0.3, 0.0);
  ServoLoopSettings loop;
  loop.max_frames = 30;
  SimulatedServo servo(setup, scene.targets,
                       *Registry().CreateController("graspd.controller.cga_servo"),
                       plugin::OptionValues{}, std::make_unique<Blind>(), loop);
  while (!servo.done()) {
    absl::StatusOr<ServoFrameReport> frame = servo.Step();
    ASSERT_TRUE(frame.ok()) << frame.status();
    EXPECT_FALSE(frame->controlled);
  }
  EXPECT_EQ(servo.frames(), 30);
  EXPECT_TRUE(servo.world().Observe().X_WH.isApprox(setup.X_WH));
  EXPECT_EQ(servo.Finish()->outcome, sim::Outcome::kNotReached);
}

}  // namespace
}  // namespace graspd::service
