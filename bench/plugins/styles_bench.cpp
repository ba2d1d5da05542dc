// graspd/bench/plugins/styles_bench.cpp: planning time per grasp style (three_point,
// base_plane, parallel) on a cylinder (r 30 mm, 100 mm), a sphere (r 40 mm) and the YCB
// mustard bottle (65k triangles), through the plugin registry with default options, seed 7
// and 8 candidates. Targets (issue 4): <= 50 ms on a primitive, <= 250 ms on the mesh.
// Floor_*: 1500 area-uniform samples plus one signed-distance query each, the least a search
// over the surface costs, timed in the same run so the ratios survive a noisy machine.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>
#include <string>

#include "server/geometry/mesh_object.h"
#include "server/geometry/primitive_object.h"
#include "server/hand/barrett_hand_model.h"
#include "server/plugin/registry.h"
#include "tests/support/oracle.h"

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

std::shared_ptr<const geometry::ObjectModel> Object(const std::string& name) {
  static const auto cylinder = geometry::PrimitiveObject::Create(geometry::Cylinder{0.03, 0.1});
  static const auto sphere = geometry::PrimitiveObject::Create(geometry::Sphere{0.04});
  static const std::shared_ptr<const geometry::ObjectModel> mustard =
      geometry::LoadMeshObjectFromFile(graspd::testing::DatasetsDir() / "ycb" / "mustard_bottle" /
                                       "nontextured.stl");
  if (name == "cylinder") return cylinder;
  if (name == "sphere") return sphere;
  return mustard;
}

void PlanStyle(benchmark::State& state, const std::string& style, const std::string& object_name) {
  const auto object = Object(object_name);
  absl::StatusOr<plugin::StyleHandle> handle = Registry().CreateGraspStyle(style);
  if (!handle.ok()) {
    state.SkipWithError(std::string(handle.status().message()).c_str());
    return;
  }
  plugin::StyleRequest request;
  request.object = object.get();
  request.hand = &Hand();
  request.options = *handle->ValidateOptions({});
  request.seed = 7;
  request.max_candidates = 8;
  std::size_t candidates = 0;
  bool reachable = false;
  for (auto _ : state) {
    absl::StatusOr<plugin::StyleResult> result = handle->Plan(request);
    if (!result.ok()) {
      state.SkipWithError(std::string(result.status().message()).c_str());
      return;
    }
    candidates = result->candidates.size();
    reachable = !result->candidates.empty() && result->candidates.front().reachable &&
                result->reason_if_empty.empty();
    benchmark::DoNotOptimize(result);
  }
  state.counters["candidates"] = static_cast<double>(candidates);
  state.counters["reachable"] = reachable ? 1.0 : 0.0;
}

void Floor(benchmark::State& state, const std::string& object_name) {
  const auto object = Object(object_name);
  geometry::SamplingOptions sampling;
  sampling.count = 1500;
  sampling.seed = 7;
  for (auto _ : state) {
    double sum = 0.0;
    for (const geometry::SurfaceSample& s : object->SampleSurface(sampling)) {
      sum += object->SignedDistance(s.p_OS + 0.01 * s.n_O);
    }
    benchmark::DoNotOptimize(sum);
  }
}

#define GRASPD_STYLE_BENCH(style, object)                                         \
  BENCHMARK_CAPTURE(PlanStyle, style##_##object, "graspd.style." #style, #object) \
      ->Unit(benchmark::kMillisecond)                                             \
      ->MinTime(0.5)

GRASPD_STYLE_BENCH(three_point, cylinder);
GRASPD_STYLE_BENCH(three_point, sphere);
GRASPD_STYLE_BENCH(three_point, mustard);
GRASPD_STYLE_BENCH(base_plane, cylinder);
GRASPD_STYLE_BENCH(base_plane, sphere);
GRASPD_STYLE_BENCH(base_plane, mustard);
GRASPD_STYLE_BENCH(parallel, cylinder);
GRASPD_STYLE_BENCH(parallel, sphere);
GRASPD_STYLE_BENCH(parallel, mustard);
BENCHMARK_CAPTURE(Floor, cylinder, "cylinder")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Floor, sphere, "sphere")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Floor, mustard, "mustard")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace graspd

BENCHMARK_MAIN();
