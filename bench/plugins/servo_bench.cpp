// graspd/bench/plugins/servo_bench.cpp: the cost of the visual servo per frame.
//   ServoControl           one graspd.controller.cga_servo step through the registry (4 targets:
//                          eps of each, eq. 59, eq. 40 by damped least squares)
//   ServoControl:baseline  the hand's kinematics and Jacobians at one state, which any
//                          Jacobian-based step computes at least once
//   StereoFrame            estimate the pose on a rendered 320 x 240 pair (from the previous
//                          pose) plus one control step: the per-frame work of the Servo RPC
//   StereoFrame:baseline   decoding nothing, segmenting nothing: rendering the same pair
//                          (the synthetic camera), the frame's other fixed cost
//   SimulatedFrame         one SimulatedServo frame with truth-plus-noise (pose, control, 4
//                          physics steps of 1/240 s)
// Target (issue 7): <= 5 ms per frame on one core. Pairs are read with scripts/bench_table.py.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>
#include <vector>

#include "server/geometry/primitive_object.h"
#include "server/hand/barrett_hand_model.h"
#include "server/hand/kinematics.h"
#include "server/plugin/registry.h"
#include "server/service/servo_session.h"
#include "server/sim/sim_hand.h"
#include "server/sim/sim_object.h"
#include "server/vision/pose_estimator.h"
#include "server/vision/synthetic_renderer.h"

namespace graspd {
namespace {

const plugin::PluginRegistry& Registry() {
  static const auto* registry = [] {
    auto* r = new plugin::PluginRegistry();
    for (const plugin::LoadError& e : r->LoadDirectory(GRASPD_PLUGIN_DIR)) {
      std::fprintf(stderr, "plugin refused: %s: %s\n", e.path.c_str(), e.message.c_str());
    }
    return r;
  }();
  return *registry;
}

const hand::BarrettHandModel& Hand() {
  static const hand::BarrettHandModel model = hand::BarrettHandModel::Builtin("bh8_282");
  return model;
}

std::vector<plugin::ControllerTarget> Targets() {
  std::vector<plugin::ControllerTarget> t(4);
  for (std::size_t i = 0; i < t.size(); ++i) {
    t[i].M_HO = cga::Motor::Translation({0.01 * static_cast<double>(i), 0.0, 0.12});
    t[i].joints.spread_rad = 0.5;
    t[i].joints.proximal_rad = {1.0, 1.1, 1.2};
    t[i].joints.distal_rad = {1.0 / 3, 1.1 / 3, 1.2 / 3};
  }
  return t;
}

void ServoControl(benchmark::State& state) {
  absl::StatusOr<plugin::ControllerHandle> c =
      Registry().CreateController("graspd.controller.cga_servo");
  if (!c.ok()) {
    state.SkipWithError(std::string(c.status().message()).c_str());
    return;
  }
  const std::vector<plugin::ControllerTarget> targets = Targets();
  plugin::ControlInput in;
  in.hand = &Hand();
  in.M_HO_estimated = cga::Motor::Translation({0.012, 0.003, 0.125});
  in.joints_actual.spread_rad = 0.3;
  in.joints_actual.proximal_rad = {0.4, 0.5, 0.6};
  in.joints_actual.distal_rad = {0.4 / 3, 0.5 / 3, 0.6 / 3};
  in.targets = targets;
  in.dt_s = 1.0 / 60.0;
  in.options = *c->ValidateOptions({});
  for (auto _ : state) {
    benchmark::DoNotOptimize(c->Step(in));
  }
}
BENCHMARK(ServoControl);

void ServoControlBaseline(benchmark::State& state) {
  hand::HandState s = hand::CoupledHandState(Hand(), 0.3, {0.4, 0.5, 0.6});
  hand::HandKinematics kin;
  hand::HandJacobians jac;
  for (auto _ : state) {
    hand::ComputeHandKinematics(Hand(), s, kin);
    hand::ComputeHandJacobians(Hand(), s, kin, jac);
    benchmark::DoNotOptimize(jac.motors.data());
    s.spread += 1e-9;  // a new state each time
  }
}
BENCHMARK(ServoControlBaseline)->Name("ServoControl:baseline");

struct StereoScene {
  std::shared_ptr<const geometry::ObjectModel> object =
      geometry::PrimitiveObject::Create(geometry::Box{{0.05, 0.07, 0.09}});
  vision::StereoCalibration rig;
  std::unique_ptr<vision::SyntheticStereoRenderer> renderer;
  std::unique_ptr<vision::StereoPoseEstimator> estimator;
  vision::Scene scene;
  StereoScene() {
    Eigen::Isometry3d X_W_Cl = Eigen::Isometry3d::Identity();
    X_W_Cl.linear() << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // x_C = x_W, y_C = -z_W, z_C = y_W
    X_W_Cl.translation() = Eigen::Vector3d(-0.05, -0.5, 0.0);
    rig = vision::MakeParallelStereoRig(320, 240, 300.0, 0.1, X_W_Cl);
    renderer = std::make_unique<vision::SyntheticStereoRenderer>(rig);
    estimator = *vision::StereoPoseEstimator::Create(rig, object);
    scene.object = object;
    scene.X_W_O = Eigen::Isometry3d::Identity();
  }
};

void StereoFrame(benchmark::State& state) {
  StereoScene s;
  vision::StereoImages images = s.renderer->Render(s.scene, 1);
  vision::StereoFrame frame{images.left, images.right, false, std::nullopt};
  Eigen::Isometry3d prior = Eigen::Isometry3d::Identity();
  prior.translation() = Eigen::Vector3d(0.003, -0.002, 0.002);
  absl::StatusOr<plugin::ControllerHandle> c =
      Registry().CreateController("graspd.controller.cga_servo");
  const std::vector<plugin::ControllerTarget> targets = Targets();
  plugin::ControlInput in;
  in.hand = &Hand();
  in.targets = targets;
  in.dt_s = 1.0 / 60.0;
  in.options = *c->ValidateOptions({});
  for (auto _ : state) {
    const vision::PoseEstimate e = s.estimator->Estimate(frame, prior);
    in.M_HO_estimated = cga::Motor::FromIsometry(e.X_W_O);
    benchmark::DoNotOptimize(c->Step(in));
  }
}
BENCHMARK(StereoFrame)->Unit(benchmark::kMillisecond);

void StereoFrameBaseline(benchmark::State& state) {
  StereoScene s;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.renderer->Render(s.scene, ++seed));
  }
}
BENCHMARK(StereoFrameBaseline)->Name("StereoFrame:baseline")->Unit(benchmark::kMillisecond);

void SimulatedFrame(benchmark::State& state) {
  auto object = geometry::PrimitiveObject::Create(geometry::Box{{0.05, 0.07, 0.09}});
  sim::SimObjectOptions options;
  options.mass_kg = 0.3;
  sim::ServoSetup setup;
  setup.hand = sim::SimHand::Create(Hand());
  setup.object = sim::SimObject::Create(object, options);
  std::vector<plugin::ControllerTarget> targets = Targets();
  setup.X_WH = targets[0].M_HO.Reverse().ToIsometry() * Eigen::Translation3d(0.0, 0.0, -0.3);
  service::ServoLoopSettings loop;
  loop.max_frames = 1 << 30;
  service::SimulatedServo servo(
      setup, targets, *Registry().CreateController("graspd.controller.cga_servo"),
      plugin::OptionValues{}, std::make_unique<sim::TruthPlusNoise>(0.001, 0.01, 1), loop);
  for (auto _ : state) {
    benchmark::DoNotOptimize(servo.Step());
  }
}
BENCHMARK(SimulatedFrame)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace graspd

BENCHMARK_MAIN();
