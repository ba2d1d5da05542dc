#include "client/cli_shorthand.h"

#include "client/exit_codes.h"
#include "server/common/strings.h"

namespace graspd::client {
namespace {

// Splits on commas outside brackets and quotes, so list values keep their commas.
std::vector<std::string> SplitFields(const std::string& text) {
  std::vector<std::string> fields;
  std::string current;
  int depth = 0;
  char quote = 0;
  for (char c : text) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '\'' || c == '"') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == ',' && depth == 0) {
      fields.push_back(current);
      current.clear();
      continue;
    }
    current += c;
  }
  fields.push_back(current);
  return fields;
}

YamlValue RootOf(YAML::Node node, const std::string& flag) {
  return YamlValue::Root(std::move(node), flag, /*with_positions=*/false);
}

}  // namespace

Shorthand ParseShorthand(const std::string& text, const std::string& flag) {
  Shorthand shorthand;
  shorthand.fields = YAML::Node(YAML::NodeType::Map);
  auto colon = text.find(':');
  shorthand.head = text.substr(0, colon);
  if (shorthand.head.empty()) throw UsageError(Cat(flag, " '", text, "': the name is empty"));
  if (colon == std::string::npos) return shorthand;
  for (const std::string& field : SplitFields(text.substr(colon + 1))) {
    if (field.empty()) continue;
    auto equals = field.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == field.size()) {
      throw UsageError(Cat(flag, " '", text, "': expected key=value, got '", field, "'"));
    }
    std::string key = field.substr(0, equals);
    const YAML::Node& fields = shorthand.fields;  // const: a lookup must not insert the key
    if (fields[key]) {  // assigning again would silently drop the first value
      throw UsageError(Cat(flag, " '", text, "': the key ", key, " is given twice"));
    }
    try {
      shorthand.fields[key] = YAML::Load(field.substr(equals + 1));
    } catch (const YAML::Exception& e) {
      throw UsageError(Cat(flag, " '", text, "': the value of ", key, " is not valid: ", e.msg));
    }
  }
  return shorthand;
}

ObjectEntry ObjectFromFlags(const ObjectFlags& flags, bool allow_object_id) {
  int given = !flags.mesh_file.empty() + !flags.primitive.empty() + !flags.surface.empty() +
              !flags.object_yaml.empty() + !flags.object_id.empty();
  const char* choices = allow_object_id
                            ? "a mesh FILE, --primitive, --surface, --object or --object-id"
                            : "a mesh FILE, --primitive, --surface or --object";
  if (given != 1) throw UsageError(Cat("give exactly one object: ", choices));
  if (!allow_object_id && !flags.object_id.empty()) {
    throw UsageError("--object-id cannot be uploaded; give the object itself");
  }
  YAML::Node node(YAML::NodeType::Map);
  std::string flag;
  if (!flags.mesh_file.empty()) {
    flag = "FILE";
    node["mesh"]["file"] = flags.mesh_file;
    if (flags.scale_to_m > 0.0) node["mesh"]["scale_to_m"] = flags.scale_to_m;
    if (!flags.format.empty()) node["mesh"]["format"] = flags.format;
  } else if (!flags.primitive.empty()) {
    flag = "--primitive";
    Shorthand shorthand = ParseShorthand(flags.primitive, flag);
    node[shorthand.head] = shorthand.fields;
  } else if (!flags.surface.empty()) {
    flag = "--surface";
    Shorthand shorthand = ParseShorthand(flags.surface, flag);
    node["surface"]["name"] = shorthand.head;
    if (shorthand.fields.size() > 0) node["surface"]["parameters"] = shorthand.fields;
  } else if (!flags.object_yaml.empty()) {
    flag = "--object";
    try {
      node = YAML::Load(flags.object_yaml);
    } catch (const YAML::Exception& e) {
      throw UsageError(Cat("--object: not valid YAML: ", e.msg));
    }
    if (!node.IsMap())
      throw UsageError("--object: expected a YAML mapping, e.g. '{sphere: {radius_m: 0.04}}'");
  } else {
    flag = "--object-id";
    node["object_id"] = flags.object_id;
  }
  if (flags.mesh_file.empty() && (flags.scale_to_m > 0.0 || !flags.format.empty())) {
    throw UsageError("--scale-to-m and --format are for mesh files");
  }
  if (flags.mass_kg > 0.0) node["mass_kg"] = flags.mass_kg;
  if (flags.density_kg_m3 > 0.0) node["density_kg_m3"] = flags.density_kg_m3;
  if (!flags.name.empty()) node["name"] = flags.name;
  return ParseObject(RootOf(node, flag), "");
}

StyleEntry StyleFromFlag(const std::string& text) {
  Shorthand shorthand = ParseShorthand(text, "--style");
  YAML::Node node(YAML::NodeType::Map);
  node["plugin"] = shorthand.head;
  YAML::Node options(YAML::NodeType::Map);
  for (const auto& field : shorthand.fields) {
    const std::string key = field.first.Scalar();
    if (key == "max_candidates") {
      node["max_candidates"] = field.second;
    } else {
      options[key] = field.second;
    }
  }
  if (options.size() > 0) node["options"] = options;
  return ParseStyle(RootOf(node, "--style " + text));
}

ProtocolEntry ProtocolFromFlags(const std::string& protocol, const std::string& thresholds,
                                double time_step_s) {
  YAML::Node node(YAML::NodeType::Map);
  if (!protocol.empty()) {
    Shorthand shorthand = ParseShorthand(protocol, "--protocol");
    node[shorthand.head] = shorthand.fields.size() > 0 ? shorthand.fields : YAML::Node();
  }
  if (!thresholds.empty()) {
    // No head: the whole text is key=value pairs.
    node["thresholds"] = ParseShorthand("thresholds:" + thresholds, "--thresholds").fields;
  }
  if (time_step_s > 0.0) node["time_step_s"] = time_step_s;
  return ParseProtocol(RootOf(node, "--protocol"));
}

}  // namespace graspd::client
