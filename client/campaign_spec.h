// graspd/client/campaign_spec.h: a campaign file (YAML) read into typed settings.
//
// A campaign is: objects x poses x styles x friction values, all evaluated with one protocol
// and mode. This header only reads and checks the file; campaign_plan.h expands it into the
// fixed work list. Format (every key but campaign, objects and styles is optional):
//
//   campaign: quickstart          # name, stored in the results database
//   seed: 42                      # every random draw (poses, server-side seeds) comes from it
//   mode: physics                 # physics | kinematic
//   hand_preset: bh8_282
//   objects:                      # list; see request_parts.h for the shape keys
//     - {name: ball, sphere: {radius_m: 0.035}, mass_kg: 0.2}
//     - {name: mug, mesh: {file: mug.stl, scale_to_m: 0.001}}
//   poses: {count: 3, seed: 7, x_m: [-0.01, 0.01], y_m: 0, z_m: 0, yaw_rad: [0, 6.283]}
//     # or a list: [{position_m: [x, y, z], yaw_rad: a}, ...]; absent: one identity pose
//   styles: [graspd.style.three_point, {plugin: graspd.style.parallel, max_candidates: 2,
//            options: {finger_offset_m: 0.03}, label: parallel-wide}]
//     # label (optional) names the entry in summaries, exports and reports. Without one an
//     # entry is its plugin's name, or, when the plugin is listed more than once, the name plus
//     # its settings: graspd.style.three_point[max_candidates=3]
//   friction: [0.5, 0.8]          # hand-object Coulomb mu per work item; absent: [0.8]
//   protocol: {lift: {lift_height_m: 0.1, hold_s: 1}, thresholds: {...}, time_step_s: 0.004}
//   trajectory: {rate_hz: 0, max_samples: 2000}   # rate 0: no trajectories stored
//
// The work list (objects x poses x styles x friction) may hold at most kMaxWorkItems items.
// Units are SI, as on the wire. Poses place the object in the world (X_WO): position in
// metres, yaw in radians about world +z.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "client/request_parts.h"
#include "client/yaml_reader.h"

namespace graspd::client {

// The most work items a campaign expands to. Each item carries its canonical JSON (a few kB),
// so this bounds the client's memory; a bigger study is several campaign files (or --shard of
// one that fits).
inline constexpr std::size_t kMaxWorkItems = 100000;

// [low, high] in the unit of the field that holds it; low == high is a fixed value.
struct ValueRange {
  double low = 0.0;
  double high = 0.0;
};

struct ExplicitPose {
  double position_m[3] = {0.0, 0.0, 0.0};
  double yaw_rad = 0.0;
};

struct PoseSampling {
  int count = 1;
  uint64_t seed = 0;  // the campaign's seed unless given
  ValueRange x_m, y_m, z_m, yaw_rad;
  std::vector<ExplicitPose> explicit_poses;  // non-empty: use these instead of sampling
  nlohmann::json canonical;
};

struct CampaignSpec {
  std::string name;
  uint64_t seed = 0;
  v1::EvaluationMode mode = v1::EVALUATION_MODE_PHYSICS;
  std::string hand_preset;
  std::vector<ObjectEntry> objects;
  PoseSampling poses;
  std::vector<StyleEntry> styles;
  std::vector<double> friction;
  ProtocolEntry protocol;
  double trajectory_rate_hz = 0.0;
  int32_t max_trajectory_samples = 0;
  std::string source_path;  // as given, for messages; not part of the campaign's identity
  // The file as an absolute path (source_path when not read from a file): stored in the
  // results database, so the report finds the file and its meshes from any folder.
  std::string absolute_source_path;
};

// @throws YamlError naming file, line, column and key for any problem.
CampaignSpec ParseCampaign(const YamlValue& root, const std::string& base_dir);
// Reads `path`; relative mesh paths are taken from the file's folder. @throws YamlError.
CampaignSpec LoadCampaignFile(const std::string& path);

}  // namespace graspd::client
