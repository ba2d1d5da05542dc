// graspd/client/request_parts.h: the wire's building blocks (objects, grasp styles, trial
// protocols, typed plugin options) read from YAML, each with its canonical description.
//
// Campaign files and graspctl's flags share these readers (flags are turned into small YAML
// nodes), so both accept the same keys and report errors the same way. The canonical JSON of a
// part is what identifies it in work-item keys: values as given, keys sorted (nlohmann::json
// objects are ordered maps), so it does not depend on the order of keys in the file. A mesh is
// identified by the SHA-256 of its bytes, not by its path, so two machines with the file in
// different places agree.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "client/yaml_reader.h"
#include "graspd/v1/grasp_service.pb.h"

namespace graspd::client {

namespace v1 = ::graspd::v1;

// The proto's limit on mesh bytes (types.proto, MeshData).
inline constexpr std::size_t kMaxMeshBytes = 64u << 20;

struct ObjectEntry {
  std::string name;     // from `name:` or made from the shape ("sphere", the mesh file's stem)
  v1::ObjectSpec spec;  // ready for the wire, mesh bytes included
  nlohmann::json canonical;
};

// One object: a mapping with exactly one shape key
//   sphere: {radius_m}            box: {size_m: [x, y, z]}
//   cylinder: {radius_m, height_m}  capsule: {radius_m, length_m}
//   surface: NAME | {name, parameters: {k: v}}
//   expression: {x, y, z, parameters: {k: v}}
//   mesh: PATH | {file, scale_to_m, format: auto|stl|obj|ply}
//   object_id: "sha256:..."
// plus optional name, mass_kg or density_kg_m3. Relative mesh paths are read from `base_dir`.
// @throws YamlError naming the key and position.
ObjectEntry ParseObject(const YamlValue& value, const std::string& base_dir);

struct StyleEntry {
  v1::StyleSelection selection;
  nlohmann::json canonical;  // plugin, max_candidates, options; never the label
  // The entry's name in summaries, exports and reports; campaign_spec.h gives every entry a
  // distinct one. Presentation only: not part of the canonical form, so not of any key.
  std::string label;
  // Where the entry and each of its options are in the file ("file:line:col: path"), for
  // checks against the server's plugin list after reading.
  std::string location;
  std::map<std::string, std::string> option_locations;
};

// A plugin name, or {plugin, max_candidates, options: {name: value}, label}. @throws YamlError.
StyleEntry ParseStyle(const YamlValue& value);

// A typed option: a plain scalar is a flag (true/false), an integer, a number or text, in that
// order of preference; a quoted scalar is always text; {number|integer|flag|text: v} forces the
// type. @throws YamlError.
v1::OptionValue ParseOptionValue(const YamlValue& value);
nlohmann::json OptionValueToJson(const v1::OptionValue& value);  // {"number": 2.0}, ...

struct ProtocolEntry {
  v1::TrialProtocol protocol;  // friction_coefficient left 0: campaigns vary it per item
  nlohmann::json canonical;
};

// lift | shake | gravity6 | tug, or a mapping with exactly one of those keys (their parameters
// as in types.proto) plus optional thresholds: {slip_distance_m, slip_rotation_rad,
// drop_distance_m} and time_step_s. An absent value means the server's default (lift).
// @throws YamlError.
ProtocolEntry ParseProtocol(const YamlValue& value);

// "physics" or "kinematic". @throws YamlError.
v1::EvaluationMode ParseMode(const YamlValue& value);
std::string ModeName(v1::EvaluationMode mode);

}  // namespace graspd::client
