// The paper's Table 1 in the simulator: the three grasp styles' candidates for the Table 1
// cylinder are simulated (the open surface as its convex hull, sim_object.h: SimulationSolid)
// and their outcomes reported; the particle and the plane have no solid and stay unsimulated.
// The styles are the real plugins, loaded from the build's plugin directory as graspd loads
// them; candidates become trials as the service makes them (fingers open, the candidate's palm
// pose and spread).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "server/geometry/parametric_object.h"
#include "server/geometry/surface_library.h"
#include "server/plugin/registry.h"
#include "server/sim/trial.h"

#ifndef GRASPD_PLUGIN_DIR
#error "built with GRASPD_PLUGIN_DIR (tests/sim/CMakeLists.txt)"
#endif

namespace graspd::sim {
namespace {

constexpr const char* kStyles[3] = {"graspd.style.three_point", "graspd.style.base_plane",
                                    "graspd.style.parallel"};
constexpr double kWaterDensity_kg_m3 = 1000.0;  // the service's default density

const plugin::PluginRegistry& Registry() {
  static const auto* registry = [] {
    auto* r = new plugin::PluginRegistry();
    for (const plugin::LoadError& e : r->LoadDirectory(GRASPD_PLUGIN_DIR))
      ADD_FAILURE() << "plugin refused: " << e.path << ": " << e.message;
    return r;
  }();
  return *registry;
}

plugin::StyleResult Plan(const char* style, const geometry::ObjectModel& object,
                         const hand::BarrettHandModel& hand) {
  absl::StatusOr<plugin::StyleHandle> handle = Registry().CreateGraspStyle(style);
  EXPECT_TRUE(handle.ok()) << handle.status();
  if (!handle.ok()) return {};
  absl::StatusOr<plugin::OptionValues> options = handle->ValidateOptions({});
  EXPECT_TRUE(options.ok()) << options.status();
  if (!options.ok()) return {};
  plugin::StyleRequest request;
  request.object = &object;
  request.hand = &hand;
  request.options = *options;
  request.friction_coefficient = 0.8;
  request.seed = 20240601;
  request.max_candidates = 2;
  absl::StatusOr<plugin::StyleResult> result = handle->Plan(request);
  EXPECT_TRUE(result.ok()) << style << ": " << result.status();
  return result.ok() ? *result : plugin::StyleResult{};
}

// Both Table 1 cylinders (the paper's 1 rad arc and the whole tube) are simulated as their
// hulls: every style's candidate gets a simulated outcome whose reason names the approximation.
TEST(Table1TrialTest, CylinderCandidatesOfTheThreeStylesAreSimulated) {
  const hand::BarrettHandModel model = hand::BarrettHandModel::Builtin("bh8_282");
  const auto hand = SimHand::Create(model);
  int simulated = 0;
  std::printf("%-22s %-26s %4s %-20s %9s  %s\n", "object", "style", "cand", "outcome", "slip mm",
              "reason");
  for (geometry::TableOneMapping mapping :
       {geometry::TableOneMapping::kPaperTable1, geometry::TableOneMapping::kFullSurface}) {
    const auto surface =
        geometry::ParametricObject::Create(geometry::MakeTableOneCylinder(mapping));
    const SolidSupport solid = SimulationSolid(*surface);
    ASSERT_TRUE(solid.simulable) << solid.description;
    EXPECT_TRUE(solid.approximated);
    SimObjectOptions options;
    options.mass_kg = kWaterDensity_kg_m3 * solid.volume_m3;
    const auto object = SimObject::Create(surface, options);
    EXPECT_TRUE(object->approximated_solid());
    for (const char* style : kStyles) {
      const plugin::StyleResult plan = Plan(style, *surface, model);
      if (plan.candidates.empty()) {
        std::printf("%-22s %-26s %4s %-20s %9s  %s\n", surface->name().c_str(), style, "-",
                    "no candidate", "-", plan.reason_if_empty.c_str());
        EXPECT_FALSE(plan.reason_if_empty.empty()) << style;
        continue;
      }
      for (std::size_t k = 0; k < plan.candidates.size(); ++k) {
        const plugin::GraspCandidate& c = plan.candidates[k];
        TrialRequest request;
        request.hand = hand;
        request.object = object;
        request.grasp.M_OH = c.M_OH;
        request.grasp.spread_rad = c.joints.spread_rad;
        request.protocol = LiftProtocol();
        request.object_friction = 0.8;
        const TrialResult result = RunTrial(request);
        ++simulated;
        EXPECT_GT(result.steps, 0) << style << ": " << result.reason;
        EXPECT_NE(result.reason.find("simulated as the convex hull of the open surface"),
                  std::string::npos)
            << result.reason;
        std::printf("%-22s %-26s %4zu %-20s %9.2f  %s\n", surface->name().c_str(), style, k,
                    std::string(OutcomeName(result.outcome)).c_str(),
                    1e3 * result.metrics.slip_distance_m, result.reason.c_str());
      }
    }
  }
  // The styles plan on the cylinder's lateral surface: at least one of them finds a candidate.
  EXPECT_GT(simulated, 0);
}

// The particle and the plane enclose no volume: nothing to simulate, and SimObject says why.
TEST(Table1TrialTest, ParticleAndPlaneHaveNoSolid) {
  for (const auto& surface : {geometry::MakeTableOneParticle(), geometry::MakeTableOnePlane()}) {
    const auto object = geometry::ParametricObject::Create(surface);
    const SolidSupport solid = SimulationSolid(*object);
    EXPECT_FALSE(solid.simulable) << object->name();
    EXPECT_NE(solid.description.find("no volume"), std::string::npos) << solid.description;
    EXPECT_THROW((void)SimObject::Create(object), std::invalid_argument) << object->name();
  }
}

}  // namespace
}  // namespace graspd::sim
