// graspd/client/cli_shorthand.h: graspctl's compact flags for objects, styles and protocols.
//
//   --primitive sphere:radius_m=0.04     --primitive 'box:size_m=[0.06,0.08,0.1]'
//   --surface torus:major_radius_m=0.05,minor_radius_m=0.015
//   --style graspd.style.parallel:max_candidates=2,some_option=0.01
//   --protocol shake:amplitude_m=0.02   --thresholds slip_distance_m=0.005
// "HEAD:key=value,key=value": values are YAML (numbers, true/false, 'quoted text', [lists]).
// Each flag becomes the same YAML node a campaign file would hold and goes through the same
// reader (request_parts.h), so flags and files accept the same keys with the same checks.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "client/request_parts.h"

namespace graspd::client {

struct Shorthand {
  std::string head;
  YAML::Node fields;  // a map; empty when the text has no ':'
};

// @throws CommandError(kExitUsage) naming `flag`.
Shorthand ParseShorthand(const std::string& text, const std::string& flag);

// The ways to give one object on the command line; exactly one of the first five.
struct ObjectFlags {
  std::string mesh_file;    // positional FILE
  std::string primitive;    // --primitive KIND:k=v,...
  std::string surface;      // --surface NAME[:k=v,...]
  std::string object_yaml;  // --object '{expression: {x: ..., y: ..., z: ...}}'
  std::string object_id;    // --object-id sha256:... (not for upload)
  std::string format;       // --format for mesh files
  double scale_to_m = 0.0;  // --scale-to-m for mesh files; 0: metres
  double mass_kg = 0.0;
  double density_kg_m3 = 0.0;
  std::string name;
};

// @throws CommandError(kExitUsage) or YamlError naming the flag.
ObjectEntry ObjectFromFlags(const ObjectFlags& flags, bool allow_object_id);
StyleEntry StyleFromFlag(const std::string& text);
// `protocol` empty: lift with the server's defaults.
ProtocolEntry ProtocolFromFlags(const std::string& protocol, const std::string& thresholds,
                                double time_step_s);

}  // namespace graspd::client
