// The campaign-sized run of server/sim: every primitive and all 16 YCB meshes, each at two
// friction values, under the lift protocol, grasped
//  * by the three grasp styles of the paper (the real plugins, up to two candidates each, made
//    into trials as the service makes them: fingers open, the candidate's palm pose and
//    spread), and
//  * by the centred power grasp (power_grasp.h), the simulator's own reference grasp.
// Every planning must end with candidates or a reason, and every trial with an outcome and a
// reason, without a crash; the tables printed are the campaign's result. Labelled `long`.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <string>

#include "server/common/strings.h"
#include "server/plugin/registry.h"
#include "server/sim/power_grasp.h"
#include "server/sim/trial.h"
#include "tests/sim/campaign_objects.h"

#ifndef GRASPD_PLUGIN_DIR
#error "built with GRASPD_PLUGIN_DIR (tests/sim/CMakeLists.txt)"
#endif

namespace graspd::sim {
namespace {

constexpr std::array<double, 2> kFrictions = {0.3, 0.8};
constexpr std::size_t kYcbCount = 16;
constexpr int kCandidatesPerStyle = 2;
constexpr const char* kStyles[3] = {"graspd.style.three_point", "graspd.style.base_plane",
                                    "graspd.style.parallel"};
constexpr const char* kPowerGrasp = "centred power grasp";

const plugin::PluginRegistry& Registry() {
  static const auto* registry = [] {
    auto* r = new plugin::PluginRegistry();
    for (const plugin::LoadError& e : r->LoadDirectory(GRASPD_PLUGIN_DIR))
      ADD_FAILURE() << "plugin refused: " << e.path << ": " << e.message;
    return r;
  }();
  return *registry;
}

std::vector<testing::CampaignObject> AllObjects() {
  std::vector<testing::CampaignObject> objects = testing::PrimitiveObjects();
  std::vector<testing::CampaignObject> ycb = testing::YcbObjects();
  if (ycb.size() < kYcbCount) {
    ADD_FAILURE() << "found " << ycb.size() << " of the 16 YCB meshes under "
                  << graspd::testing::DatasetsDir();
  }
  objects.insert(objects.end(), ycb.begin(), ycb.end());
  return objects;
}

// The grasps of one object at one friction: each style's candidates, then the power grasp.
struct NamedGrasp {
  std::string source;
  GraspPose pose;
};

std::vector<NamedGrasp> Grasps(const testing::CampaignObject& o,
                               const hand::BarrettHandModel& model, const SimHand& hand, double mu,
                               std::vector<std::string>& empty) {
  std::vector<NamedGrasp> out;
  for (const char* style : kStyles) {
    absl::StatusOr<plugin::StyleHandle> handle = Registry().CreateGraspStyle(style);
    EXPECT_TRUE(handle.ok()) << handle.status();
    if (!handle.ok()) continue;
    absl::StatusOr<plugin::OptionValues> options = handle->ValidateOptions({});
    EXPECT_TRUE(options.ok()) << options.status();
    if (!options.ok()) continue;
    plugin::StyleRequest request;
    request.object = o.model.get();
    request.hand = &model;
    request.options = *options;
    request.friction_coefficient = mu;
    request.seed = 20240601;
    request.max_candidates = kCandidatesPerStyle;
    absl::StatusOr<plugin::StyleResult> plan = handle->Plan(request);
    EXPECT_TRUE(plan.ok()) << style << " on " << o.name << ": " << plan.status();
    if (!plan.ok()) continue;
    if (plan->candidates.empty()) {
      EXPECT_FALSE(plan->reason_if_empty.empty()) << style << " on " << o.name;
      empty.push_back(Cat(style, " on ", o.name, " (mu ", mu, "): ", plan->reason_if_empty));
    }
    for (const plugin::GraspCandidate& c : plan->candidates) {
      GraspPose pose;
      pose.M_OH = c.M_OH;
      pose.spread_rad = c.joints.spread_rad;
      out.push_back({style, pose});
    }
  }
  out.push_back({kPowerGrasp, CentredPowerGrasp(hand.articulation(), *o.model)});
  return out;
}

// Every trial of primitives and YCB meshes x 2 frictions x (three styles + power grasp)
// completes and explains its outcome.
TEST(CampaignTest, StylesAndPowerGraspOnPrimitivesAndYcbAtTwoFrictions) {
  const std::vector<testing::CampaignObject> objects = AllObjects();
  const hand::BarrettHandModel model = hand::BarrettHandModel::Builtin("bh8_282");
  const auto hand = SimHand::Create(model);
  std::map<std::string, std::map<Outcome, int>> counts;  // by grasp source
  std::vector<std::string> empty;
  int trials = 0;
  std::printf("%-18s %-26s %5s %-20s %8s %5s\n", "object", "grasp", "mu", "outcome", "slip mm",
              "links");
  for (const testing::CampaignObject& o : objects) {
    SimObjectOptions options;
    options.mass_kg = o.mass_kg;
    const auto object = SimObject::Create(o.model, options);
    for (double mu : kFrictions) {
      for (const NamedGrasp& g : Grasps(o, model, *hand, mu, empty)) {
        TrialRequest request;
        request.hand = hand;
        request.object = object;
        request.grasp = g.pose;
        request.protocol = LiftProtocol();
        request.object_friction = mu;
        const TrialResult result = RunTrial(request);
        ++trials;
        ++counts[g.source][result.outcome];
        EXPECT_FALSE(result.reason.empty()) << o.name << ", " << g.source;
        EXPECT_NE(result.outcome, Outcome::kCancelled) << o.name << ", " << g.source;
        std::printf("%-18s %-26s %5.2f %-20s %8.2f %5d\n", o.name.c_str(), g.source.c_str(), mu,
                    std::string(OutcomeName(result.outcome)).c_str(),
                    1e3 * result.metrics.slip_distance_m, result.metrics.closing_contact_links);
        if (result.outcome != Outcome::kHeld) std::printf("    %s\n", result.reason.c_str());
      }
    }
  }
  std::printf("\nno candidate (%zu plans):\n", empty.size());
  for (const std::string& e : empty)
    std::printf("    %s\n", e.c_str());
  std::printf("\n%d trials\n%-26s %6s", trials, "grasp", "trials");
  constexpr std::array<Outcome, 7> kOutcomes = {Outcome::kHeld,     Outcome::kSlipped,
                                                Outcome::kDropped,  Outcome::kNotReached,
                                                Outcome::kUnstable, Outcome::kPenetratingAtStart,
                                                Outcome::kCancelled};
  for (Outcome outcome : kOutcomes)
    std::printf(" %10.10s", std::string(OutcomeName(outcome)).c_str());
  std::printf("\n");
  for (const auto& [source, by_outcome] : counts) {
    int n = 0;
    for (const auto& [outcome, k] : by_outcome)
      n += k;
    std::printf("%-26s %6d", source.c_str(), n);
    for (Outcome outcome : kOutcomes) {
      const auto it = by_outcome.find(outcome);
      std::printf(" %10d", it == by_outcome.end() ? 0 : it->second);
    }
    std::printf("\n");
  }
  // The power grasp: one trial per object and friction.
  int power = 0;
  for (const auto& [outcome, k] : counts[kPowerGrasp])
    power += k;
  EXPECT_EQ(power, static_cast<int>(objects.size() * kFrictions.size()));
  // A campaign that never holds anything would mean a broken simulator, not bad grasps.
  EXPECT_GT(counts[kPowerGrasp][Outcome::kHeld], power / 4);
  for (const char* style : kStyles)
    EXPECT_GT(counts[style][Outcome::kHeld], 0) << style << " never holds anything";
}

}  // namespace
}  // namespace graspd::sim
