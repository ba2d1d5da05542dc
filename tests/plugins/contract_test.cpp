// The plugin contract of grasp_style.h, for each of the three styles: they load with
// documented options, results are deterministic from the seed, ranked and bounded by
// max_candidates, cancellation returns early, concurrent calls on one instance agree, and
// every candidate is geometrically sound (contacts on the surface with unit normals, joints
// within the limits).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <string>
#include <thread>

#include "server/hand/hand_state.h"
#include "tests/plugins/style_fixture.h"

namespace graspd::styles::testing {
namespace {

constexpr double kOnSurface_m = 1e-4;  // meshes' closest points and parametric Newton
constexpr double kUnit = 1e-9;

std::shared_ptr<const geometry::ObjectModel> TestCylinder() {
  static const auto c = Primitive(geometry::Cylinder{0.03, 0.1});
  return c;
}

void ExpectSameResult(const plugin::StyleResult& a, const plugin::StyleResult& b) {
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  EXPECT_EQ(a.reason_if_empty, b.reason_if_empty);
  for (std::size_t i = 0; i < a.candidates.size(); ++i) {
    EXPECT_EQ(a.candidates[i].score, b.candidates[i].score);
    ASSERT_EQ(a.candidates[i].contacts.size(), b.candidates[i].contacts.size());
    for (std::size_t k = 0; k < a.candidates[i].contacts.size(); ++k) {
      EXPECT_EQ(a.candidates[i].contacts[k].p_O, b.candidates[i].contacts[k].p_O);
    }
    EXPECT_EQ(a.candidates[i].M_OH.coefficients(), b.candidates[i].M_OH.coefficients());
  }
}

class StyleContract : public ::testing::TestWithParam<const char*> {};

// The plugin is loaded from the build's plugin directory, and every option has a unit field,
// a description and a default inside its range.
TEST_P(StyleContract, LoadsWithDocumentedOptions) {
  const absl::StatusOr<plugin::PluginInfo> info = Registry().Find(GetParam());
  ASSERT_TRUE(info.ok()) << info.status();
  EXPECT_EQ(info->kind, GraspdPluginKind::kGraspStyle);
  EXPECT_FALSE(info->options.empty());
  for (const plugin::OptionSpec& o : info->options) {
    EXPECT_NE(o.unit, nullptr) << o.name;
    EXPECT_NE(std::string(o.description), "") << o.name;
    if (o.type == plugin::OptionType::kDouble || o.type == plugin::OptionType::kInteger) {
      EXPECT_LE(o.min, o.default_number) << o.name;
      EXPECT_LE(o.default_number, o.max) << o.name;
    }
  }
}

// The same seed gives the same result; the result is ranked best first.
TEST_P(StyleContract, DeterministicAndRanked) {
  const plugin::StyleResult a = Plan(GetParam(), *TestCylinder());
  const plugin::StyleResult b = Plan(GetParam(), *TestCylinder());
  ExpectSameResult(a, b);
  for (std::size_t i = 1; i < a.candidates.size(); ++i) {
    if (a.candidates[i].reachable == a.candidates[i - 1].reachable) {
      EXPECT_GE(a.candidates[i - 1].score, a.candidates[i].score);
    }
  }
}

// At most max_candidates come back; zero is a stated outcome.
TEST_P(StyleContract, BoundedByMaxCandidates) {
  RunOptions run;
  run.max_candidates = 1;
  EXPECT_LE(Plan(GetParam(), *TestCylinder(), run).candidates.size(), 1u);
  run.max_candidates = 0;
  const plugin::StyleResult none = Plan(GetParam(), *TestCylinder(), run);
  EXPECT_TRUE(none.candidates.empty());
  EXPECT_FALSE(none.reason_if_empty.empty());
}

// A request cancelled before it starts comes back at once with nothing but a reason.
TEST_P(StyleContract, HonoursCancellation) {
  std::atomic<bool> cancelled{true};
  RunOptions run;
  run.cancelled = &cancelled;
  const plugin::StyleResult r = Plan(GetParam(), *TestCylinder(), run);
  EXPECT_TRUE(r.candidates.empty());
  EXPECT_NE(r.reason_if_empty.find("cancelled"), std::string::npos) << r.reason_if_empty;
}

// Two threads planning on one instance get what one thread gets.
TEST_P(StyleContract, ConcurrentCallsAgree) {
  absl::StatusOr<plugin::StyleHandle> handle = Registry().CreateGraspStyle(GetParam());
  ASSERT_TRUE(handle.ok());
  plugin::StyleRequest request;
  request.object = TestCylinder().get();
  request.hand = &Hand();
  request.options = *handle->ValidateOptions({});
  request.seed = 7;
  const plugin::StyleResult serial = *handle->Plan(request);
  plugin::StyleResult results[2];
  std::thread threads[2];
  for (int i = 0; i < 2; ++i) {
    threads[i] = std::thread([&, i] { results[i] = *handle->Plan(request); });
  }
  for (std::thread& t : threads)
    t.join();
  for (const plugin::StyleResult& r : results)
    ExpectSameResult(serial, r);
}

// Contacts lie on the surface with unit normals, joints are inside the limits, M_OH is a
// proper motor, and the standard metrics are there.
TEST_P(StyleContract, CandidatesAreSound) {
  for (const auto& object : {TestCylinder(), Primitive(geometry::Box{{0.06, 0.08, 0.1}}),
                             Primitive(geometry::Sphere{0.04})}) {
    for (const plugin::GraspCandidate& c : Plan(GetParam(), *object).candidates) {
      ASSERT_GE(c.contacts.size(), 3u);
      for (const plugin::PlannedContact& k : c.contacts) {
        EXPECT_NEAR(object->SignedDistance(k.p_O), 0.0, kOnSurface_m) << object->name();
        EXPECT_NEAR(k.outward_normal_O.norm(), 1.0, kUnit);
        EXPECT_GT(k.force_weight, 0.0);
      }
      hand::HandState state;
      state.spread = c.joints.spread_rad;
      state.proximal = c.joints.proximal_rad;
      state.distal = c.joints.distal_rad;
      EXPECT_TRUE(hand::IsWithinLimits(Hand(), state, 1e-9)) << object->name();
      const Eigen::Matrix3d R = c.M_OH.RotationMatrix();
      EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-9);
      for (const char* name : {"epsilon_l1", "force_residual", "moment_residual", "reach_miss_m",
                               "pad_alignment", "force_closure"}) {
        const bool present = std::any_of(c.metrics.begin(), c.metrics.end(),
                                         [&](const auto& m) { return m.first == name; });
        EXPECT_TRUE(present) << name;
      }
      EXPECT_FALSE(c.note.empty());
    }
  }
}

// Bad option values are refused by the registry with the option named.
TEST_P(StyleContract, RefusesOutOfRangeOptions) {
  absl::StatusOr<plugin::StyleHandle> handle = Registry().CreateGraspStyle(GetParam());
  ASSERT_TRUE(handle.ok());
  const absl::StatusOr<plugin::OptionValues> bad =
      handle->ValidateOptions({{"reach_tolerance_m", 1.0}});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(std::string(bad.status().message()).find("reach_tolerance_m"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Styles, StyleContract, ::testing::ValuesIn(kStyleNames),
                         [](const auto& param_info) {
                           std::string name = param_info.param;
                           return name.substr(name.rfind('.') + 1);
                         });

// The paper's particle has no surface: each style says so.
TEST(StyleReasons, ParticleHasNoSurface) {
  const auto particle = Parametric(geometry::MakeTableOneParticle());
  for (const char* style : kStyleNames) {
    const plugin::StyleResult r = Plan(style, *particle);
    EXPECT_TRUE(r.candidates.empty()) << style;
    EXPECT_NE(r.reason_if_empty.find("no surface"), std::string::npos)
        << style << ": " << r.reason_if_empty;
  }
}

// The Table 1 plane: one normal everywhere, so three_point cannot balance three forces.
TEST(StyleReasons, PlaneHasParallelNormals) {
  const auto plane = Parametric(geometry::MakeTableOnePlane());
  const plugin::StyleResult r = Plan("graspd.style.three_point", *plane);
  EXPECT_TRUE(r.candidates.empty());
  EXPECT_NE(r.reason_if_empty.find("plane"), std::string::npos) << r.reason_if_empty;
}

// A box's critical points are its face centres, pairwise parallel or orthogonal: at the strict
// tolerances no balanced triple of distinct points (the parallel style grasps a box).
TEST(StyleReasons, BoxHasNoCriticalTriple) {
  RunOptions strict;
  strict.options = {{"tolerance_widenings", std::int64_t{0}}};
  const plugin::StyleResult r =
      Plan("graspd.style.three_point", *Primitive(geometry::Box{{0.06, 0.08, 0.1}}), strict);
  EXPECT_TRUE(r.candidates.empty());
  EXPECT_NE(r.reason_if_empty.find("critical points"), std::string::npos) << r.reason_if_empty;
}

}  // namespace
}  // namespace graspd::styles::testing
