// graspd/client/campaign_plan.h: a campaign expanded into its fixed, deterministic work list.
//
// One work item is one EvaluateGrasps call: one object at one pose, one style, one friction
// value. Its key is the SHA-256 of its canonical JSON (object, pose values, style and options,
// friction, protocol, mode, hand preset, trajectory settings and the campaign seed), so
//  * the same file gives the same keys on every machine and run, whatever the order of keys in
//    its mappings (lists keep their order: they define the work order);
//  * a key names the work itself: results stored under it are valid for any campaign that
//    contains the same item.
// The campaign hash is the SHA-256 of the canonical settings (not of the file's bytes, so
// comments and layout do not matter). Poses are drawn with SplitMix64 from the pose seed, with
// no std:: distributions, whose output differs between standard libraries.
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "client/campaign_spec.h"

namespace graspd::client {

struct SampledPose {
  int id = 0;
  double position_m[3] = {0.0, 0.0, 0.0};  // of O in W
  double yaw_rad = 0.0;                    // about W's +z
};

struct WorkItem {
  std::string key;  // 64 hex digits, SHA-256 of canonical.dump()
  int64_t seq = 0;  // position in the full (unsharded) list
  int object_index = 0;
  int pose_index = 0;
  int style_index = 0;
  int friction_index = 0;
  double friction = 0.0;
  uint64_t seed = 0;  // the request's seed: the key's first 64 bits (16 hex digits)
  nlohmann::json canonical;
};

struct CampaignPlan {
  std::shared_ptr<const CampaignSpec> spec;
  nlohmann::json settings;  // canonical campaign settings
  std::string hash;         // SHA-256 of settings.dump()
  std::vector<SampledPose> poses;
  std::vector<WorkItem> items;  // object-major, then pose, style, friction

  const std::string& ObjectName(const WorkItem& item) const {
    return spec->objects[item.object_index].name;
  }
  // The style entry's label (campaign_spec.h): distinct per entry, unlike its plugin.
  const std::string& StyleName(const WorkItem& item) const {
    return spec->styles[item.style_index].label;
  }
};

// @throws std::length_error above kMaxWorkItems items (ParseCampaign refuses such files first).
CampaignPlan ExpandCampaign(std::shared_ptr<const CampaignSpec> spec);

// The EvaluateGrasps request of one item (built on demand: mesh bytes are copied per call, not
// held per item).
v1::EvaluateGraspsRequest BuildRequest(const CampaignPlan& plan, const WorkItem& item);

// `--shard i/N`: shard i (0-based) of N. Items are ranked by key and item r goes to shard
// r mod N, so every machine computes the same split from the file alone, each item lands in
// exactly one shard and shard sizes differ by at most one.
struct Shard {
  int index = 0;
  int count = 1;
};
// @throws std::invalid_argument unless text is "i/N" with 0 <= i < N, 1 <= N <= 1000000.
Shard ParseShard(std::string_view text);
// The items of `shard`, in work-list order.
std::vector<const WorkItem*> SelectShard(const CampaignPlan& plan, Shard shard);

// Deterministic uniform doubles in [0, 1) from a 64-bit seed (SplitMix64, Steele et al. 2014).
class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}
  uint64_t Next();
  double Uniform01();  // 53 random bits

 private:
  uint64_t state_;
};

}  // namespace graspd::client
