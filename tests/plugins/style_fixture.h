// graspd/tests/plugins/style_fixture.h: what the style tests share: the real plugins loaded
// from the build's plugin directory through the registry, the BH8 model, and the objects of
// issue 4 (the paper's Table 1, the four primitives and the 16 YCB meshes).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "server/geometry/mesh_object.h"
#include "server/geometry/object_model.h"
#include "server/geometry/parametric_object.h"
#include "server/geometry/primitive_object.h"
#include "server/geometry/surface_library.h"
#include "server/hand/barrett_hand_model.h"
#include "server/plugin/registry.h"
#include "tests/support/oracle.h"

#ifndef GRASPD_PLUGIN_DIR
#error "style tests are built with GRASPD_PLUGIN_DIR (tests/plugins/CMakeLists.txt)"
#endif

namespace graspd::styles::testing {

inline constexpr const char* kStyleNames[3] = {"graspd.style.three_point",
                                               "graspd.style.base_plane", "graspd.style.parallel"};

// The registry with graspd's plugin directory loaded once; a refusal fails the test that asks.
inline const plugin::PluginRegistry& Registry() {
  static const auto* registry = [] {
    auto* r = new plugin::PluginRegistry();
    for (const plugin::LoadError& e : r->LoadDirectory(GRASPD_PLUGIN_DIR)) {
      ADD_FAILURE() << "plugin refused: " << e.path << ": " << e.message;
    }
    return r;
  }();
  return *registry;
}

inline const hand::BarrettHandModel& Hand() {
  static const hand::BarrettHandModel model = hand::BarrettHandModel::Builtin("bh8_282");
  return model;
}

struct RunOptions {
  std::map<std::string, plugin::OptionValue> options;
  std::uint64_t seed = 7;
  int max_candidates = 8;
  double mu = 0.5;
  const std::atomic<bool>* cancelled = nullptr;
};

// Plans `style` on `object` through the registry; fails the test on an error status.
inline plugin::StyleResult Plan(std::string_view style, const geometry::ObjectModel& object,
                                const RunOptions& run = {}) {
  absl::StatusOr<plugin::StyleHandle> handle = Registry().CreateGraspStyle(style);
  EXPECT_TRUE(handle.ok()) << handle.status();
  if (!handle.ok()) return {};
  absl::StatusOr<plugin::OptionValues> options = handle->ValidateOptions(run.options);
  EXPECT_TRUE(options.ok()) << options.status();
  if (!options.ok()) return {};
  plugin::StyleRequest request;
  request.object = &object;
  request.hand = &Hand();
  request.options = *options;
  request.friction_coefficient = run.mu;
  request.seed = run.seed;
  request.max_candidates = run.max_candidates;
  request.cancelled = run.cancelled;
  absl::StatusOr<plugin::StyleResult> result = handle->Plan(request);
  EXPECT_TRUE(result.ok()) << style << " on " << object.name() << ": " << result.status();
  return result.ok() ? *result : plugin::StyleResult{};
}

struct NamedObject {
  std::string name;
  std::shared_ptr<const geometry::ObjectModel> object;
};

inline std::shared_ptr<const geometry::ObjectModel> Primitive(const geometry::Primitive& p) {
  return geometry::PrimitiveObject::Create(p);
}

inline std::shared_ptr<const geometry::ObjectModel> Parametric(
    std::shared_ptr<const geometry::ParametricSurface> surface) {
  return geometry::ParametricObject::Create(std::move(surface));
}

inline std::vector<std::string> YcbNames() {
  std::vector<std::string> names;
  const std::filesystem::path root = graspd::testing::DatasetsDir() / "ycb";
  if (!std::filesystem::exists(root)) return names;
  for (const auto& entry : std::filesystem::directory_iterator(root)) {
    if (std::filesystem::exists(entry.path() / "nontextured.stl")) {
      names.push_back(entry.path().filename().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

inline std::shared_ptr<const geometry::ObjectModel> Ycb(const std::string& name) {
  static std::map<std::string, std::shared_ptr<const geometry::ObjectModel>> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  auto object = geometry::LoadMeshObjectFromFile(graspd::testing::DatasetsDir() / "ycb" / name /
                                                 "nontextured.stl");
  cache[name] = object;
  return object;
}

// Table 1 and the primitives (cheap to build).
inline std::vector<NamedObject> AnalyticObjects() {
  using namespace geometry;
  return {
      {"table1_particle", Parametric(MakeTableOneParticle())},
      {"table1_cylinder_paper", Parametric(MakeTableOneCylinder(TableOneMapping::kPaperTable1))},
      {"table1_cylinder_full", Parametric(MakeTableOneCylinder(TableOneMapping::kFullSurface))},
      {"table1_plane", Parametric(MakeTableOnePlane())},
      {"sphere", Primitive(Sphere{0.04})},
      {"box", Primitive(Box{{0.06, 0.08, 0.1}})},
      {"cylinder", Primitive(Cylinder{0.03, 0.1})},
      {"capsule", Primitive(Capsule{0.02, 0.08})},
  };
}

}  // namespace graspd::styles::testing
