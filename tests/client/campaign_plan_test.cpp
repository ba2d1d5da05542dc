// Tests of client/campaign_plan.h: deterministic expansion, keys, poses, requests and shards.
#include "client/campaign_plan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "server/common/sha256.h"

namespace graspd::client {
namespace {

CampaignPlan PlanOf(const std::string& text) {
  auto spec = std::make_shared<CampaignSpec>(ParseCampaign(YamlValue::Parse(text, "c.yaml"), ""));
  return ExpandCampaign(spec);
}

std::vector<std::string> Keys(const CampaignPlan& plan) {
  std::vector<std::string> keys;
  for (const WorkItem& item : plan.items)
    keys.push_back(item.key);
  return keys;
}

constexpr const char* kCampaign = R"(campaign: grid
seed: 7
objects:
  - {name: ball, sphere: {radius_m: 0.04}, mass_kg: 0.2}
  - {name: can, cylinder: {radius_m: 0.03, height_m: 0.1}}
poses: {count: 3, x_m: [-0.01, 0.01], y_m: 0.002, yaw_rad: [0, 3]}
styles:
  - {plugin: a, options: {k: 1, clearance_m: 0.01}}
  - b
friction: [0.5, 0.8]
protocol: {lift: {lift_height_m: 0.1, hold_s: 1}, thresholds: {slip_distance_m: 0.01}}
)";

// The same mappings written in another key order: the same campaign.
constexpr const char* kReordered =
    R"(protocol: {thresholds: {slip_distance_m: 0.01}, lift: {hold_s: 1, lift_height_m: 0.1}}
friction: [0.5, 0.8]
styles:
  - {options: {clearance_m: 0.01, k: 1}, plugin: a}
  - b
poses: {yaw_rad: [0, 3], y_m: 0.002, x_m: [-0.01, 0.01], count: 3}
objects:
  - {mass_kg: 0.2, sphere: {radius_m: 0.04}, name: ball}
  - {cylinder: {height_m: 0.1, radius_m: 0.03}, name: can}
seed: 7
campaign: grid
)";

// One item per object x pose x style x friction, object-major, seq numbering the list.
TEST(CampaignPlan, ExpandsTheFullProduct) {
  CampaignPlan plan = PlanOf(kCampaign);
  ASSERT_EQ(plan.items.size(), 2u * 3u * 2u * 2u);
  for (std::size_t i = 0; i < plan.items.size(); ++i)
    EXPECT_EQ(plan.items[i].seq, int64_t(i));
  EXPECT_EQ(plan.ObjectName(plan.items.front()), "ball");
  EXPECT_EQ(plan.ObjectName(plan.items.back()), "can");
  EXPECT_EQ(plan.items[1].friction, 0.8);  // friction varies fastest
  EXPECT_EQ(plan.StyleName(plan.items[2]), "b");
  std::vector<std::string> keys = Keys(plan);
  EXPECT_EQ(std::set<std::string>(keys.begin(), keys.end()).size(), plan.items.size());
}

// Parsing and expanding the same text twice gives the same keys and campaign hash.
TEST(CampaignPlan, SameFileSameKeys) {
  CampaignPlan first = PlanOf(kCampaign);
  CampaignPlan second = PlanOf(kCampaign);
  EXPECT_EQ(Keys(first), Keys(second));
  EXPECT_EQ(first.hash, second.hash);
  EXPECT_EQ(first.hash.size(), 64u);
}

// The order of keys inside mappings changes neither the keys, their order, nor the hash.
TEST(CampaignPlan, KeysDoNotDependOnMapOrder) {
  CampaignPlan plan = PlanOf(kCampaign);
  CampaignPlan reordered = PlanOf(kReordered);
  EXPECT_EQ(Keys(plan), Keys(reordered));
  EXPECT_EQ(plan.hash, reordered.hash);
}

// Lists are ordered: swapping objects reorders the work but each item keeps its key.
TEST(CampaignPlan, ListOrderMovesItemsButKeepsTheirKeys) {
  std::string swapped = kCampaign;
  const std::string ball = "  - {name: ball, sphere: {radius_m: 0.04}, mass_kg: 0.2}\n";
  const std::string can = "  - {name: can, cylinder: {radius_m: 0.03, height_m: 0.1}}\n";
  swapped.replace(swapped.find(ball), ball.size() + can.size(), can + ball);
  CampaignPlan plan = PlanOf(kCampaign);
  CampaignPlan other = PlanOf(swapped);
  EXPECT_NE(Keys(plan), Keys(other));
  std::vector<std::string> a = Keys(plan), b = Keys(other);
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a, b);
  EXPECT_NE(plan.hash, other.hash);  // a different campaign, sharing all its work items
}

// Changing one friction value changes exactly the keys of the items that use it.
TEST(CampaignPlan, ChangingAValueChangesOnlyItsItems) {
  std::string changed = kCampaign;
  changed.replace(changed.find("[0.5, 0.8]"), 10, "[0.5, 0.7]");
  CampaignPlan plan = PlanOf(kCampaign);
  CampaignPlan other = PlanOf(changed);
  ASSERT_EQ(plan.items.size(), other.items.size());
  for (std::size_t i = 0; i < plan.items.size(); ++i) {
    EXPECT_EQ(plan.items[i].key == other.items[i].key, plan.items[i].friction == 0.5) << i;
  }
}

// The key is the SHA-256 of the item's canonical JSON and the seed its first 64 bits.
TEST(CampaignPlan, KeyIsTheHashOfTheCanonicalItem) {
  CampaignPlan plan = PlanOf(kCampaign);
  for (const WorkItem& item : plan.items) {
    EXPECT_EQ(item.key, Sha256Hex(item.canonical.dump()));
    EXPECT_EQ(item.seed, std::stoull(item.key.substr(0, 16), nullptr, 16));
  }
}

// SHA-256 matches the FIPS 180-2 test vector for "abc".
TEST(CampaignPlan, Sha256KnownAnswer) {
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

// SplitMix64 from seed 0 gives the reference sequence (Vigna's splitmix64.c).
TEST(CampaignPlan, SplitMix64KnownAnswer) {
  SplitMix64 random(0);
  EXPECT_EQ(random.Next(), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(random.Next(), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(random.Next(), 0x06c45d188009454fULL);
}

// Sampled poses stay in their ranges, fixed values stay fixed, and the seed decides them.
TEST(CampaignPlan, PosesAreSeededAndInRange) {
  CampaignPlan plan = PlanOf(kCampaign);
  ASSERT_EQ(plan.poses.size(), 3u);
  std::set<double> xs;
  for (const SampledPose& pose : plan.poses) {
    EXPECT_GE(pose.position_m[0], -0.01);
    EXPECT_LT(pose.position_m[0], 0.01);
    EXPECT_EQ(pose.position_m[1], 0.002);
    EXPECT_EQ(pose.position_m[2], 0.0);
    EXPECT_GE(pose.yaw_rad, 0.0);
    EXPECT_LT(pose.yaw_rad, 3.0);
    xs.insert(pose.position_m[0]);
  }
  EXPECT_EQ(xs.size(), 3u);
  std::string reseeded = kCampaign;
  reseeded.replace(reseeded.find("count: 3"), 8, "count: 3, seed: 8");
  CampaignPlan other = PlanOf(reseeded);
  EXPECT_NE(other.poses[0].position_m[0], plan.poses[0].position_m[0]);
  // Draw order is x, y, z, yaw per pose: recompute pose 0 independently.
  SplitMix64 random(7);
  double u = random.Uniform01();
  EXPECT_EQ(plan.poses[0].position_m[0], -0.01 + 0.02 * u);
}

// An explicit pose list is used as given.
TEST(CampaignPlan, ExplicitPoses) {
  CampaignPlan plan = PlanOf(R"(campaign: t
objects: [{sphere: {radius_m: 0.04}}]
styles: [s]
poses: [{position_m: [0.1, 0.2, 0.3], yaw_rad: 1.5}, {yaw_rad: -1}]
)");
  ASSERT_EQ(plan.poses.size(), 2u);
  EXPECT_EQ(plan.poses[0].position_m[2], 0.3);
  EXPECT_EQ(plan.poses[1].yaw_rad, -1.0);
  EXPECT_EQ(plan.items.size(), 2u);
}

// A work item's request carries its object, one style, friction, pose, seed and settings.
TEST(CampaignPlan, BuildsTheItemsRequest) {
  CampaignPlan plan = PlanOf(kCampaign);
  const WorkItem& item = plan.items[7];  // ball, pose 1, style b, mu 0.8
  v1::EvaluateGraspsRequest request = BuildRequest(plan, item);
  EXPECT_EQ(request.object().name(), "ball");
  EXPECT_EQ(request.object().mass_kg(), 0.2);
  ASSERT_EQ(request.styles_size(), 1);
  EXPECT_EQ(request.styles(0).plugin(), "b");
  EXPECT_EQ(request.protocol().friction_coefficient(), 0.8);
  EXPECT_EQ(request.protocol().lift().hold_s(), 1.0);
  EXPECT_EQ(request.protocol().thresholds().slip_distance_m(), 0.01);
  EXPECT_EQ(request.seed(), item.seed);
  EXPECT_EQ(request.mode(), v1::EVALUATION_MODE_PHYSICS);
  const SampledPose& pose = plan.poses[1];
  EXPECT_EQ(request.object_pose_in_world().position_m().x(), pose.position_m[0]);
  // The quaternion of a yaw about +z: rotating e_x gives (cos yaw, sin yaw, 0).
  const auto& q = request.object_pose_in_world().orientation();
  EXPECT_NEAR(q.w() * q.w() - q.z() * q.z(), std::cos(pose.yaw_rad), 1e-15);
  EXPECT_NEAR(2.0 * q.w() * q.z(), std::sin(pose.yaw_rad), 1e-15);
  EXPECT_EQ(plan.items[4].canonical["pose"]["id"], 1);
}

// Across N shards every item is in exactly one shard, and sizes differ by at most one.
TEST(CampaignPlan, ShardsCoverEveryItemExactlyOnce) {
  CampaignPlan plan = PlanOf(kCampaign);
  for (int count : {1, 2, 3, 5, 7, 24, 30}) {
    SCOPED_TRACE(count);
    std::map<std::string, int> seen;
    std::size_t smallest = plan.items.size(), largest = 0;
    for (int index = 0; index < count; ++index) {
      std::vector<const WorkItem*> shard = SelectShard(plan, Shard{index, count});
      smallest = std::min(smallest, shard.size());
      largest = std::max(largest, shard.size());
      for (std::size_t i = 1; i < shard.size(); ++i)
        EXPECT_LT(shard[i - 1]->seq, shard[i]->seq);
      for (const WorkItem* item : shard)
        ++seen[item->key];
    }
    EXPECT_EQ(seen.size(), plan.items.size());
    for (const auto& [key, times] : seen)
      EXPECT_EQ(times, 1) << key;
    EXPECT_LE(largest - smallest, 1u);
  }
}

// The shard of an item depends on the keys only, so reordering the file keeps the split.
TEST(CampaignPlan, ShardSplitFollowsKeysNotFileOrder) {
  CampaignPlan plan = PlanOf(kCampaign);
  CampaignPlan reordered = PlanOf(kReordered);
  std::vector<std::string> a, b;
  for (const WorkItem* item : SelectShard(plan, Shard{1, 3}))
    a.push_back(item->key);
  for (const WorkItem* item : SelectShard(reordered, Shard{1, 3}))
    b.push_back(item->key);
  EXPECT_EQ(a, b);
}

// --shard accepts i/N with 0 <= i < N only.
TEST(CampaignPlan, ParsesShards) {
  Shard shard = ParseShard("2/5");
  EXPECT_EQ(shard.index, 2);
  EXPECT_EQ(shard.count, 5);
  for (const char* bad : {"3/3", "-1/2", "a/b", "1", "0/0", "1/", "/2", "1/2/3", ""}) {
    EXPECT_THROW(ParseShard(bad), std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace graspd::client
