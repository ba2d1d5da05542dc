#include "client/campaign_spec.h"

#include <filesystem>
#include <map>
#include <set>

#include "server/common/strings.h"

namespace graspd::client {
namespace {

using nlohmann::json;

constexpr int kMaxPoses = 100000;

// A number (fixed) or [low, high].
ValueRange ReadRange(const YamlValue& value, json* canonical) {
  if (!value.defined()) {
    *canonical = json::array({0.0, 0.0});
    return {};
  }
  std::vector<double> numbers = value.AsDoubleList();
  if (numbers.size() == 1) numbers.push_back(numbers[0]);
  if (numbers.size() != 2) value.Fail("expected a number or [low, high]");
  if (numbers[0] > numbers[1]) value.Fail(Cat("low ", numbers[0], " is above high ", numbers[1]));
  *canonical = numbers;
  return {numbers[0], numbers[1]};
}

PoseSampling ReadPoses(const YamlValue& value, uint64_t campaign_seed) {
  PoseSampling poses;
  poses.seed = campaign_seed;
  poses.canonical = json::object();
  if (!value.defined()) {
    poses.canonical["count"] = 1;
    return poses;
  }
  if (value.is_sequence()) {
    if (value.size() == 0) value.Fail("expected at least one pose");
    json list = json::array();
    for (std::size_t i = 0; i < value.size(); ++i) {
      YamlValue item = value.At(i);
      item.RequireKeys({"position_m", "yaw_rad"});
      ExplicitPose pose;
      if (item["position_m"].defined()) {
        std::vector<double> position = item["position_m"].AsDoubleList();
        if (position.size() != 3) item["position_m"].Fail("expected [x, y, z]");
        for (int k = 0; k < 3; ++k)
          pose.position_m[k] = position[k];
      }
      if (item["yaw_rad"].defined()) pose.yaw_rad = item["yaw_rad"].AsDouble();
      poses.explicit_poses.push_back(pose);
      list.push_back({{"position_m", {pose.position_m[0], pose.position_m[1], pose.position_m[2]}},
                      {"yaw_rad", pose.yaw_rad}});
    }
    poses.count = static_cast<int>(poses.explicit_poses.size());
    poses.canonical["list"] = list;
    return poses;
  }
  value.RequireKeys({"count", "seed", "x_m", "y_m", "z_m", "yaw_rad"});
  if (value["count"].defined()) {
    int64_t count = value["count"].AsInt();
    if (count < 1 || count > kMaxPoses) {
      value["count"].Fail(Cat("must be in [1, ", kMaxPoses, "], got ", count));
    }
    poses.count = static_cast<int>(count);
  }
  if (value["seed"].defined()) {
    int64_t seed = value["seed"].AsInt();
    if (seed < 0) value["seed"].Fail("must not be negative");
    poses.seed = static_cast<uint64_t>(seed);
  }
  json range;
  poses.x_m = ReadRange(value["x_m"], &range);
  poses.canonical["x_m"] = range;
  poses.y_m = ReadRange(value["y_m"], &range);
  poses.canonical["y_m"] = range;
  poses.z_m = ReadRange(value["z_m"], &range);
  poses.canonical["z_m"] = range;
  poses.yaw_rad = ReadRange(value["yaw_rad"], &range);
  poses.canonical["yaw_rad"] = range;
  poses.canonical["count"] = poses.count;
  poses.canonical["seed"] = poses.seed;
  return poses;
}

// Refuses a work list above kMaxWorkItems before it is expanded (and allocated).
void CheckWorkItemCount(const YamlValue& root, const CampaignSpec& spec) {
  const std::size_t counts[] = {spec.objects.size(), static_cast<std::size_t>(spec.poses.count),
                                spec.styles.size(), spec.friction.size()};
  double items = 1.0;  // a double: the product of long lists must not wrap around
  for (std::size_t count : counts)
    items *= static_cast<double>(count);
  if (items <= static_cast<double>(kMaxWorkItems)) return;
  const std::string total =
      items < 1e18 ? std::to_string(static_cast<unsigned long long>(items)) : Cat(items);
  root.Fail(Cat("the campaign expands to ", counts[0], " objects x ", counts[1], " poses x ",
                counts[2], " styles x ", counts[3], " friction values = ", total,
                " work items; the limit is ", kMaxWorkItems,
                ": split it into several campaign files"));
}

// The settings of a style entry other than its plugin, as "max_candidates=3,width=0.1".
std::string DescribeSettings(const nlohmann::json& canonical) {
  std::string text;
  auto add = [&](const std::string& name, const json& value) {
    text += Cat(text.empty() ? "" : ",", name, "=",
                value.is_string() ? Cat("'", value.get<std::string>(), "'") : value.dump());
  };
  if (canonical.contains("max_candidates")) add("max_candidates", canonical["max_candidates"]);
  if (canonical.contains("options")) {
    for (const auto& [name, typed] : canonical["options"].items()) {
      // {"number": 2.0} -> its value
      if (!typed.empty()) add(name, typed.begin().value());
    }
  }
  return text;
}

// Gives every style entry without a label: its plugin's name when the plugin is listed once,
// else the name plus the entry's settings; then refuses two entries with one label, which
// would merge their rows in summaries and exports.
void LabelStyles(const YamlValue& styles, std::vector<StyleEntry>* entries) {
  std::map<std::string, int> per_plugin;
  for (const StyleEntry& entry : *entries)
    ++per_plugin[entry.selection.plugin()];
  std::map<std::string, std::size_t> labelled;
  for (std::size_t i = 0; i < entries->size(); ++i) {
    StyleEntry& entry = (*entries)[i];
    if (entry.label.empty()) {
      entry.label = entry.selection.plugin();
      const std::string settings = DescribeSettings(entry.canonical);
      if (per_plugin[entry.selection.plugin()] > 1 && !settings.empty()) {
        entry.label += "[" + settings + "]";
      }
    }
    auto [first, inserted] = labelled.emplace(entry.label, i);
    if (!inserted) {
      styles.At(i).Fail(Cat("styles[", first->second, "] has the same label '", entry.label,
                            "'; give each entry its own label: key"));
    }
  }
}

}  // namespace

CampaignSpec ParseCampaign(const YamlValue& root, const std::string& base_dir) {
  if (!root.is_map())
    root.Fail("a campaign file is a mapping with at least campaign, objects, styles");
  root.RequireKeys({"campaign", "seed", "mode", "hand_preset", "objects", "poses", "styles",
                    "friction", "protocol", "trajectory"});
  CampaignSpec spec;
  spec.source_path = root.source();
  spec.absolute_source_path = root.source();
  if (!root["campaign"].defined()) root.Fail("missing key 'campaign' (the campaign's name)");
  spec.name = root["campaign"].AsString();
  if (spec.name.empty()) root["campaign"].Fail("the name is empty");
  if (root["seed"].defined()) {
    int64_t seed = root["seed"].AsInt();
    if (seed < 0) root["seed"].Fail("must not be negative");
    spec.seed = static_cast<uint64_t>(seed);
  }
  if (root["mode"].defined()) spec.mode = ParseMode(root["mode"]);
  if (root["hand_preset"].defined()) spec.hand_preset = root["hand_preset"].AsString();

  YamlValue objects = root["objects"];
  if (!objects.defined()) root.Fail("missing key 'objects'");
  objects.RequireSequence();
  if (objects.size() == 0) objects.Fail("expected at least one object");
  std::set<std::string> names;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    ObjectEntry entry = ParseObject(objects.At(i), base_dir);
    if (!names.insert(entry.name).second) {
      objects.At(i).Fail(
          Cat("two objects are named '", entry.name, "'; give each its own name: key"));
    }
    spec.objects.push_back(std::move(entry));
  }

  spec.poses = ReadPoses(root["poses"], spec.seed);

  YamlValue styles = root["styles"];
  if (!styles.defined()) root.Fail("missing key 'styles'");
  styles.RequireSequence();
  if (styles.size() == 0) styles.Fail("expected at least one style");
  std::set<std::string> seen_styles;
  for (std::size_t i = 0; i < styles.size(); ++i) {
    StyleEntry entry = ParseStyle(styles.At(i));
    if (!seen_styles.insert(entry.canonical.dump()).second) {
      styles.At(i).Fail(
          Cat("style '", entry.selection.plugin(), "' is listed twice with the same options"));
    }
    spec.styles.push_back(std::move(entry));
  }
  LabelStyles(styles, &spec.styles);

  if (root["friction"].defined()) {
    spec.friction = root["friction"].AsDoubleList();
    std::set<double> seen;
    for (double mu : spec.friction) {
      if (mu <= 0.0) root["friction"].Fail(Cat("friction values must be positive, got ", mu));
      if (!seen.insert(mu).second) root["friction"].Fail(Cat("friction ", mu, " is listed twice"));
    }
  } else {
    spec.friction = {0.8};
  }

  spec.protocol = ParseProtocol(root["protocol"]);

  YamlValue trajectory = root["trajectory"];
  if (trajectory.defined()) {
    trajectory.RequireKeys({"rate_hz", "max_samples"});
    if (trajectory["rate_hz"].defined()) {
      spec.trajectory_rate_hz = trajectory["rate_hz"].AsDouble();
      if (spec.trajectory_rate_hz < 0.0) trajectory["rate_hz"].Fail("must not be negative");
    }
    if (trajectory["max_samples"].defined()) {
      int64_t samples = trajectory["max_samples"].AsInt();
      if (samples < 0 || samples > 100000) {
        trajectory["max_samples"].Fail(Cat("must be in [0, 100000], got ", samples));
      }
      spec.max_trajectory_samples = static_cast<int32_t>(samples);
    }
  }
  CheckWorkItemCount(root, spec);
  return spec;
}

CampaignSpec LoadCampaignFile(const std::string& path) {
  YamlValue root = YamlValue::ParseFile(path);
  std::string base_dir = std::filesystem::path(path).parent_path().string();
  CampaignSpec spec = ParseCampaign(root, base_dir);
  spec.absolute_source_path = std::filesystem::absolute(path).lexically_normal().string();
  return spec;
}

}  // namespace graspd::client
