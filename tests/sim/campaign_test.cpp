// The campaign-sized run of server/sim: a centred power grasp (power_grasp.h, until the style
// plugins supply candidates) of every primitive and all 16 YCB meshes, each at two friction
// values, under the lift protocol. It must finish without a crash and report an outcome with a
// reason for every trial; the table it prints is the campaign's result.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "server/sim/power_grasp.h"
#include "server/sim/trial.h"
#include "tests/sim/campaign_objects.h"

namespace graspd::sim {
namespace {

constexpr std::array<double, 2> kFrictions = {0.3, 0.8};
constexpr std::size_t kYcbCount = 16;

// Every trial of primitives and YCB meshes x 2 frictions completes and explains its outcome.
TEST(CampaignTest, PrimitivesAndYcbAtTwoFrictions) {
  std::vector<testing::CampaignObject> objects = testing::PrimitiveObjects();
  std::vector<testing::CampaignObject> ycb = testing::YcbObjects();
  if (ycb.size() < kYcbCount) {
    ADD_FAILURE() << "found " << ycb.size() << " of the 16 YCB meshes under "
                  << graspd::testing::DatasetsDir();
  }
  objects.insert(objects.end(), ycb.begin(), ycb.end());

  const auto hand = SimHand::Create(hand::BarrettHandModel::Builtin());
  std::map<Outcome, int> counts;
  int trials = 0;
  std::printf("%-20s %-44s %5s %-20s %8s %8s\n", "object", "collision shape", "mu", "outcome",
              "slip mm", "links");
  for (const testing::CampaignObject& o : objects) {
    SimObjectOptions options;
    options.mass_kg = o.mass_kg;
    const auto object = SimObject::Create(o.model, options);
    for (double mu : kFrictions) {
      TrialRequest request;
      request.hand = hand;
      request.object = object;
      request.grasp = CentredPowerGrasp(hand->articulation(), *o.model);
      request.protocol = LiftProtocol();
      request.object_friction = mu;
      const TrialResult result = RunTrial(request);
      ++trials;
      ++counts[result.outcome];
      EXPECT_FALSE(result.reason.empty()) << o.name;
      EXPECT_GT(result.steps, 0) << o.name << ": " << result.reason;
      std::printf("%-20s %-44.44s %5.2f %-20s %8.2f %8d\n", o.name.c_str(),
                  object->collision_description().c_str(), mu,
                  std::string(OutcomeName(result.outcome)).c_str(),
                  1e3 * result.metrics.slip_distance_m, result.metrics.closing_contact_links);
      if (result.outcome != Outcome::kHeld) {
        std::printf("    %s\n", result.reason.c_str());
      }
    }
  }
  EXPECT_EQ(trials, static_cast<int>(objects.size() * kFrictions.size()));
  std::printf("%d trials:", trials);
  for (const auto& [outcome, n] : counts)
    std::printf(" %s %d,", std::string(OutcomeName(outcome)).c_str(), n);
  std::printf("\n");
  // A campaign that never holds anything would mean a broken simulator, not bad grasps.
  EXPECT_GT(counts[Outcome::kHeld], trials / 4);
  EXPECT_EQ(counts[Outcome::kCancelled], 0);
}

}  // namespace
}  // namespace graspd::sim
