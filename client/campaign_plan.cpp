#include "client/campaign_plan.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>
#include <set>
#include <stdexcept>

#include "server/common/sha256.h"
#include "server/common/strings.h"

namespace graspd::client {
namespace {

using nlohmann::json;

// Bump when the meaning of the canonical form changes: old databases then refuse new files
// instead of mixing results computed under different rules.
constexpr std::string_view kCanonicalFormat = "graspd.campaign.v1";

// The first 64 bits of a hex digest: the request seed of an item.
uint64_t HexPrefixToUint64(std::string_view hex) {
  uint64_t value = 0;
  std::from_chars(hex.data(), hex.data() + std::min<std::size_t>(16, hex.size()), value, 16);
  return value;
}

double Draw(SplitMix64& random, const ValueRange& range) {
  // Always draw, even for a fixed value, so one field's range does not shift the others.
  double u = random.Uniform01();
  return range.low == range.high ? range.low : range.low + (range.high - range.low) * u;
}

std::vector<SampledPose> SamplePoses(const PoseSampling& sampling) {
  std::vector<SampledPose> poses;
  if (!sampling.explicit_poses.empty()) {
    for (std::size_t i = 0; i < sampling.explicit_poses.size(); ++i) {
      SampledPose pose;
      pose.id = static_cast<int>(i);
      std::copy(std::begin(sampling.explicit_poses[i].position_m),
                std::end(sampling.explicit_poses[i].position_m), pose.position_m);
      pose.yaw_rad = sampling.explicit_poses[i].yaw_rad;
      poses.push_back(pose);
    }
    return poses;
  }
  SplitMix64 random(sampling.seed);
  for (int i = 0; i < sampling.count; ++i) {
    SampledPose pose;
    pose.id = i;
    pose.position_m[0] = Draw(random, sampling.x_m);
    pose.position_m[1] = Draw(random, sampling.y_m);
    pose.position_m[2] = Draw(random, sampling.z_m);
    pose.yaw_rad = Draw(random, sampling.yaw_rad);
    poses.push_back(pose);
  }
  return poses;
}

json TrajectoryCanonical(const CampaignSpec& spec) {
  return {{"rate_hz", spec.trajectory_rate_hz}, {"max_samples", spec.max_trajectory_samples}};
}

}  // namespace

uint64_t SplitMix64::Next() {
  state_ += 0x9e3779b97f4a7c15ULL;
  uint64_t z = state_;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double SplitMix64::Uniform01() {
  return static_cast<double>(Next() >> 11) * 0x1.0p-53;
}

CampaignPlan ExpandCampaign(std::shared_ptr<const CampaignSpec> spec) {
  CampaignPlan plan;
  plan.spec = spec;
  const CampaignSpec& s = *spec;

  json objects = json::array();
  for (const ObjectEntry& object : s.objects)
    objects.push_back(object.canonical);
  json styles = json::array();
  for (const StyleEntry& style : s.styles)
    styles.push_back(style.canonical);
  plan.settings = {{"format", kCanonicalFormat},
                   {"name", s.name},
                   {"seed", s.seed},
                   {"mode", ModeName(s.mode)},
                   {"hand_preset", s.hand_preset},
                   {"objects", objects},
                   {"poses", s.poses.canonical},
                   {"styles", styles},
                   {"friction", s.friction},
                   {"protocol", s.protocol.canonical},
                   {"trajectory", TrajectoryCanonical(s)}};
  plan.hash = Sha256Hex(plan.settings.dump());
  plan.poses = SamplePoses(s.poses);
  const double item_count =
      static_cast<double>(s.objects.size()) * static_cast<double>(plan.poses.size()) *
      static_cast<double>(s.styles.size()) * static_cast<double>(s.friction.size());
  if (item_count > static_cast<double>(kMaxWorkItems)) {
    throw std::length_error(Cat("campaign '", s.name, "' has ", item_count,
                                " work items; the limit is ", kMaxWorkItems));
  }
  plan.items.reserve(static_cast<std::size_t>(item_count));

  std::set<std::string> keys;
  for (std::size_t o = 0; o < s.objects.size(); ++o) {
    for (std::size_t p = 0; p < plan.poses.size(); ++p) {
      const SampledPose& pose = plan.poses[p];
      for (std::size_t st = 0; st < s.styles.size(); ++st) {
        for (std::size_t f = 0; f < s.friction.size(); ++f) {
          WorkItem item;
          item.seq = static_cast<int64_t>(plan.items.size());
          item.object_index = static_cast<int>(o);
          item.pose_index = static_cast<int>(p);
          item.style_index = static_cast<int>(st);
          item.friction_index = static_cast<int>(f);
          item.friction = s.friction[f];
          item.canonical = {
              {"format", kCanonicalFormat},
              {"campaign_seed", s.seed},
              {"object", s.objects[o].canonical},
              {"pose",
               {{"id", pose.id},
                {"position_m", {pose.position_m[0], pose.position_m[1], pose.position_m[2]}},
                {"yaw_rad", pose.yaw_rad}}},
              {"style", s.styles[st].canonical},
              {"friction", item.friction},
              {"protocol", s.protocol.canonical},
              {"mode", ModeName(s.mode)},
              {"hand_preset", s.hand_preset},
              {"trajectory", TrajectoryCanonical(s)}};
          item.key = Sha256Hex(item.canonical.dump());
          item.seed = HexPrefixToUint64(item.key);
          if (!keys.insert(item.key).second) {
            // Unreachable with the parser's duplicate checks; a collision would lose results.
            throw std::logic_error(Cat("two work items share the key ", item.key));
          }
          plan.items.push_back(std::move(item));
        }
      }
    }
  }
  return plan;
}

v1::EvaluateGraspsRequest BuildRequest(const CampaignPlan& plan, const WorkItem& item) {
  const CampaignSpec& s = *plan.spec;
  v1::EvaluateGraspsRequest request;
  *request.mutable_object() = s.objects[item.object_index].spec;
  *request.add_styles() = s.styles[item.style_index].selection;
  *request.mutable_protocol() = s.protocol.protocol;
  request.mutable_protocol()->set_friction_coefficient(item.friction);
  request.set_mode(s.mode);
  request.set_seed(item.seed);
  request.set_trajectory_rate_hz(s.trajectory_rate_hz);
  request.set_max_trajectory_samples(s.max_trajectory_samples);
  request.set_hand_preset(s.hand_preset);
  const SampledPose& pose = plan.poses[item.pose_index];
  v1::Pose* X_WO = request.mutable_object_pose_in_world();
  X_WO->mutable_position_m()->set_x(pose.position_m[0]);
  X_WO->mutable_position_m()->set_y(pose.position_m[1]);
  X_WO->mutable_position_m()->set_z(pose.position_m[2]);
  // A yaw about +z as a unit quaternion: (cos(yaw/2), 0, 0, sin(yaw/2)).
  X_WO->mutable_orientation()->set_w(std::cos(0.5 * pose.yaw_rad));
  X_WO->mutable_orientation()->set_z(std::sin(0.5 * pose.yaw_rad));
  return request;
}

Shard ParseShard(std::string_view text) {
  auto slash = text.find('/');
  Shard shard;
  auto parse = [&](std::string_view part, int* out) {
    auto [ptr, error] = std::from_chars(part.data(), part.data() + part.size(), *out);
    return error == std::errc() && ptr == part.data() + part.size() && !part.empty();
  };
  if (slash == std::string_view::npos || !parse(text.substr(0, slash), &shard.index) ||
      !parse(text.substr(slash + 1), &shard.count) || shard.count < 1 || shard.count > 1000000 ||
      shard.index < 0 || shard.index >= shard.count) {
    throw std::invalid_argument(
        Cat("--shard '", text, "': expected i/N with 0 <= i < N (e.g. 0/4 ... 3/4)"));
  }
  return shard;
}

std::vector<const WorkItem*> SelectShard(const CampaignPlan& plan, Shard shard) {
  std::vector<std::size_t> by_key(plan.items.size());
  std::iota(by_key.begin(), by_key.end(), 0);
  std::sort(by_key.begin(), by_key.end(),
            [&](std::size_t a, std::size_t b) { return plan.items[a].key < plan.items[b].key; });
  std::vector<bool> selected(plan.items.size(), false);
  for (std::size_t rank = 0; rank < by_key.size(); ++rank) {
    if (static_cast<int>(rank % static_cast<std::size_t>(shard.count)) == shard.index) {
      selected[by_key[rank]] = true;
    }
  }
  std::vector<const WorkItem*> items;
  for (std::size_t i = 0; i < plan.items.size(); ++i) {
    if (selected[i]) items.push_back(&plan.items[i]);
  }
  return items;
}

}  // namespace graspd::client
