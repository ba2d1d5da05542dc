// Benchmarks of the grasp trials (server/sim): the lift protocol (2.2-2.6 s simulated:
// approach, close to stall, lift 0.1 m, hold 1 s) on the 35 mm cylinder (0.3 kg, an exact
// primitive) and on the YCB mustard bottle (0.603 kg, a 77-vertex hull of its scan), at 240 Hz
// and 1 kHz with the default solver settings (sim_settings.h). Each iteration is one trial whose
// object starts displaced by pose noise drawn from the iteration's seed (3 mm, 0.05 rad), so the
// runs differ and the success rate (share of trials held) means something.
// Counters, from the thread's CPU time:
//   trials_per_s   lift trials per second per core (the brief's targets: >= 50 on a primitive,
//                  >= 20 on a YCB mesh)
//   us_per_step    CPU time per physics step
//   success        share of trials with outcome held
//   steps          physics steps per trial
// Each "X" has an "X:baseline" beside it: the hand alone (no object within reach) closing for
// the same simulated time, the floor that a plain multibody pays per step, so that
// scripts/bench_table.py can print machine-independent ratios.
#include <benchmark/benchmark.h>

#include <ctime>
#include <filesystem>

#include "server/geometry/mesh_object.h"
#include "server/geometry/primitive_object.h"
#include "server/sim/power_grasp.h"
#include "server/sim/trial.h"
#include "tests/support/oracle.h"

namespace graspd::sim {
namespace {

double CpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

const std::shared_ptr<const SimHand>& Hand() {
  static const std::shared_ptr<const SimHand> hand =
      SimHand::Create(hand::BarrettHandModel::Builtin());
  return hand;
}

struct Scene {
  std::shared_ptr<const geometry::ObjectModel> model;
  std::shared_ptr<const SimObject> object;
};

const Scene& Cylinder() {
  static const Scene scene = [] {
    Scene s;
    s.model = geometry::PrimitiveObject::Create(geometry::Cylinder{0.035, 0.12});
    SimObjectOptions options;
    options.mass_kg = 0.3;
    s.object = SimObject::Create(s.model, options);
    return s;
  }();
  return scene;
}

const Scene* Mustard() {
  static const Scene scene = [] {
    Scene s;
    const std::filesystem::path path =
        graspd::testing::DatasetsDir() / "ycb" / "mustard_bottle" / "nontextured.stl";
    if (!std::filesystem::exists(path)) return s;
    s.model = geometry::LoadMeshObjectFromFile(path);
    SimObjectOptions options;
    options.mass_kg = 0.603;
    s.object = SimObject::Create(s.model, options);
    return s;
  }();
  return scene.object ? &scene : nullptr;
}

TrialRequest LiftRequest(const Scene& scene, double hz) {
  TrialRequest r;
  r.hand = Hand();
  r.object = scene.object;
  r.grasp = CentredPowerGrasp(Hand()->articulation(), *scene.model);
  r.protocol = LiftProtocol();
  r.solver.time_step_s = 1.0 / hz;
  r.object_pose_noise.position_m = 0.003;
  r.object_pose_noise.rotation_rad = 0.05;
  return r;
}

// The hand closing in free air for the lift's simulated time: no contact, nothing to solve
// but the articulation, its drives and the broadphase.
TrialRequest FreeHandRequest(const Scene& scene, double hz) {
  TrialRequest r = LiftRequest(scene, hz);
  r.grasp.M_OH = cga::Motor::Translation(Eigen::Vector3d(0.0, 0.0, -1.0));
  ClosePhase close;
  close.min_duration_s = close.max_duration_s = 2.3;
  r.protocol.phases = {close};
  return r;
}

void Run(benchmark::State& state, TrialRequest request) {
  double cpu = 0.0;
  long steps = 0, held = 0, trials = 0;
  for (auto _ : state) {
    request.seed = static_cast<std::uint64_t>(trials);
    const double t0 = CpuSeconds();
    const TrialResult result = RunTrial(request);
    cpu += CpuSeconds() - t0;
    benchmark::DoNotOptimize(result.metrics.slip_distance_m);
    steps += result.steps;
    held += result.outcome == Outcome::kHeld;
    ++trials;
  }
  state.counters["trials_per_s"] = static_cast<double>(trials) / cpu;
  state.counters["us_per_step"] = 1e6 * cpu / static_cast<double>(steps);
  state.counters["success"] = static_cast<double>(held) / static_cast<double>(trials);
  state.counters["steps"] = static_cast<double>(steps) / static_cast<double>(trials);
}

void LiftCylinder(benchmark::State& state, double hz) {
  Run(state, LiftRequest(Cylinder(), hz));
}
void FreeHandCylinder(benchmark::State& state, double hz) {
  Run(state, FreeHandRequest(Cylinder(), hz));
}
void LiftMustard(benchmark::State& state, double hz) {
  const Scene* scene = Mustard();
  if (scene == nullptr) {
    state.SkipWithError("YCB mustard bottle not found under ../shared/datasets");
    return;
  }
  Run(state, LiftRequest(*scene, hz));
}
void FreeHandMustard(benchmark::State& state, double hz) {
  const Scene* scene = Mustard();
  if (scene == nullptr) {
    state.SkipWithError("YCB mustard bottle not found under ../shared/datasets");
    return;
  }
  Run(state, FreeHandRequest(*scene, hz));
}

BENCHMARK_CAPTURE(LiftCylinder, 240, 240.0)
    ->Name("sim/lift_cylinder_240hz")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(FreeHandCylinder, 240, 240.0)
    ->Name("sim/lift_cylinder_240hz:baseline")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(LiftCylinder, 1000, 1000.0)
    ->Name("sim/lift_cylinder_1khz")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(FreeHandCylinder, 1000, 1000.0)
    ->Name("sim/lift_cylinder_1khz:baseline")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(LiftMustard, 240, 240.0)
    ->Name("sim/lift_mustard_240hz")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(FreeHandMustard, 240, 240.0)
    ->Name("sim/lift_mustard_240hz:baseline")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(LiftMustard, 1000, 1000.0)
    ->Name("sim/lift_mustard_1khz")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(FreeHandMustard, 1000, 1000.0)
    ->Name("sim/lift_mustard_1khz:baseline")
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace graspd::sim

BENCHMARK_MAIN();
