#include "client/request_parts.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "server/common/sha256.h"
#include "server/common/strings.h"

namespace graspd::client {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr std::array<std::string_view, 8> kShapeKeys = {
    "sphere", "box", "cylinder", "capsule", "surface", "expression", "mesh", "object_id"};

// A required positive size; the server checks the exact ranges, the client only catches the
// common slip of leaving a size out (which the wire would turn into 0).
double RequiredSize(const YamlValue& parent, std::string_view key, json* canonical) {
  YamlValue value = parent[key];
  if (!value.defined()) parent.Fail(Cat("missing key '", key, "'"));
  double size = value.AsDouble();
  if (size <= 0.0) value.Fail(Cat("must be positive, got ", size));
  (*canonical)[std::string(key)] = size;
  return size;
}

// {name: number} for surface and expression parameters.
void ReadParameters(const YamlValue& value, google::protobuf::Map<std::string, double>* out,
                    json* canonical) {
  if (!value.defined()) return;
  json parameters = json::object();
  for (const std::string& key : value.Keys()) {
    double number = value[key].AsDouble();
    (*out)[key] = number;
    parameters[key] = number;
  }
  (*canonical)["parameters"] = parameters;
}

std::string ReadFileBytes(const YamlValue& where, const fs::path& path) {
  std::error_code error;
  auto size = fs::file_size(path, error);
  if (error) where.Fail(Cat("cannot read mesh file '", path.string(), "': ", error.message()));
  if (size > kMaxMeshBytes) {
    where.Fail(
        Cat("mesh file '", path.string(), "' has ", size, " bytes; the limit is ", kMaxMeshBytes));
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in) where.Fail(Cat("cannot read mesh file '", path.string(), "'"));
  return bytes.str();
}

v1::MeshFormat FormatFromName(const YamlValue& where, std::string name) {
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (name == "stl") return v1::MESH_FORMAT_STL;
  if (name == "obj") return v1::MESH_FORMAT_OBJ;
  if (name == "ply") return v1::MESH_FORMAT_PLY;
  if (name == "auto" || name.empty()) return v1::MESH_FORMAT_UNSPECIFIED;
  where.Fail(Cat("unknown mesh format '", name, "'; expected auto, stl, obj or ply"));
}

std::string FormatName(v1::MeshFormat format) {
  switch (format) {
    case v1::MESH_FORMAT_STL:
      return "stl";
    case v1::MESH_FORMAT_OBJ:
      return "obj";
    case v1::MESH_FORMAT_PLY:
      return "ply";
    default:
      return "auto";
  }
}

// Fills entry->spec's shape from the one shape key; returns a default name for the object.
std::string ReadShape(const YamlValue& value, std::string_view key, const std::string& base_dir,
                      ObjectEntry* entry) {
  YamlValue shape = value[key];
  json canonical = json::object();
  std::string default_name(key);
  if (key == "sphere") {
    shape.RequireKeys({"radius_m"});
    entry->spec.mutable_primitive()->mutable_sphere()->set_radius_m(
        RequiredSize(shape, "radius_m", &canonical));
  } else if (key == "box") {
    shape.RequireKeys({"size_m"});
    YamlValue size = shape["size_m"];
    if (!size.defined()) shape.Fail("missing key 'size_m'");
    std::vector<double> edges = size.AsDoubleList();
    if (edges.size() != 3) size.Fail(Cat("expected [x, y, z], got ", edges.size(), " numbers"));
    for (double edge : edges) {
      if (edge <= 0.0) size.Fail(Cat("edges must be positive, got ", edge));
    }
    auto* box = entry->spec.mutable_primitive()->mutable_box()->mutable_size_m();
    box->set_x(edges[0]);
    box->set_y(edges[1]);
    box->set_z(edges[2]);
    canonical["size_m"] = edges;
  } else if (key == "cylinder") {
    shape.RequireKeys({"radius_m", "height_m"});
    auto* cylinder = entry->spec.mutable_primitive()->mutable_cylinder();
    cylinder->set_radius_m(RequiredSize(shape, "radius_m", &canonical));
    cylinder->set_height_m(RequiredSize(shape, "height_m", &canonical));
  } else if (key == "capsule") {
    shape.RequireKeys({"radius_m", "length_m"});
    auto* capsule = entry->spec.mutable_primitive()->mutable_capsule();
    capsule->set_radius_m(RequiredSize(shape, "radius_m", &canonical));
    YamlValue length = shape["length_m"];
    double length_m = length.defined() ? length.AsDouble() : 0.0;  // 0: a sphere-like pill
    if (length_m < 0.0) length.Fail(Cat("must not be negative, got ", length_m));
    capsule->set_length_m(length_m);
    canonical["length_m"] = length_m;
  } else if (key == "surface") {
    auto* named = entry->spec.mutable_parametric()->mutable_named();
    if (shape.is_scalar()) {
      named->set_name(shape.AsString());
    } else {
      shape.RequireKeys({"name", "parameters"});
      if (!shape["name"].defined()) shape.Fail("missing key 'name'");
      named->set_name(shape["name"].AsString());
      ReadParameters(shape["parameters"], named->mutable_parameters(), &canonical);
    }
    if (named->name().empty()) shape.Fail("the surface name is empty");
    canonical["name"] = named->name();
    default_name = named->name();
  } else if (key == "expression") {
    shape.RequireKeys({"x", "y", "z", "parameters"});
    auto* expression = entry->spec.mutable_parametric()->mutable_expression();
    for (std::string_view axis : {"x", "y", "z"}) {
      if (!shape[axis].defined()) shape.Fail(Cat("missing key '", axis, "'"));
      canonical[std::string(axis)] = shape[axis].AsString();
    }
    expression->set_x(canonical["x"].get<std::string>());
    expression->set_y(canonical["y"].get<std::string>());
    expression->set_z(canonical["z"].get<std::string>());
    ReadParameters(shape["parameters"], expression->mutable_parameters(), &canonical);
  } else if (key == "mesh") {
    YamlValue file = shape;
    auto* mesh = entry->spec.mutable_mesh();
    double scale_to_m = 1.0;
    std::string format_name = "auto";
    if (shape.is_map()) {
      shape.RequireKeys({"file", "scale_to_m", "format"});
      file = shape["file"];
      if (!file.defined()) shape.Fail("missing key 'file'");
      if (shape["scale_to_m"].defined()) scale_to_m = shape["scale_to_m"].AsDouble();
      if (scale_to_m <= 0.0) shape["scale_to_m"].Fail(Cat("must be positive, got ", scale_to_m));
      if (shape["format"].defined()) format_name = shape["format"].AsString();
    }
    fs::path path(file.AsString());
    if (path.is_relative() && !base_dir.empty()) path = fs::path(base_dir) / path;
    if (format_name == "auto") {
      // From the extension when it is a known one; otherwise graspd guesses from the bytes.
      std::string extension = path.extension().string();
      std::transform(extension.begin(), extension.end(), extension.begin(),
                     [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (extension == ".stl" || extension == ".obj" || extension == ".ply") {
        format_name = extension.substr(1);
      }
    }
    mesh->set_format(
        FormatFromName(shape["format"].defined() ? shape["format"] : file, format_name));
    mesh->set_scale_to_m(scale_to_m);
    mesh->set_data(ReadFileBytes(file, path));
    canonical["sha256"] = Sha256Hex(mesh->data());
    canonical["bytes"] = mesh->data().size();
    canonical["format"] = FormatName(mesh->format());
    canonical["scale_to_m"] = scale_to_m;
    default_name = path.stem().string();
  } else {  // object_id
    entry->spec.set_object_id(shape.AsString());
    if (entry->spec.object_id().empty()) shape.Fail("the object id is empty");
    canonical = entry->spec.object_id();
    default_name = entry->spec.object_id();
  }
  entry->canonical[std::string(key)] = canonical;
  return default_name;
}

}  // namespace

ObjectEntry ParseObject(const YamlValue& value, const std::string& base_dir) {
  value.RequireKeys({"name", "sphere", "box", "cylinder", "capsule", "surface", "expression",
                     "mesh", "object_id", "mass_kg", "density_kg_m3"});
  ObjectEntry entry;
  entry.canonical = json::object();
  std::string shape_key;
  for (std::string_view key : kShapeKeys) {
    if (!value.has(key)) continue;
    if (!shape_key.empty()) {
      value.Fail(Cat("give one shape, not both '", shape_key, "' and '", key, "'"));
    }
    shape_key = key;
  }
  if (shape_key.empty()) {
    value.Fail(
        "missing the shape: one of sphere, box, cylinder, capsule, surface, expression, mesh, "
        "object_id");
  }
  std::string default_name = ReadShape(value, shape_key, base_dir, &entry);

  if (value["mass_kg"].defined() && value["density_kg_m3"].defined()) {
    value.Fail("give mass_kg or density_kg_m3, not both");
  }
  if (value["mass_kg"].defined()) {
    double mass_kg = value["mass_kg"].AsDouble();
    if (mass_kg <= 0.0) value["mass_kg"].Fail(Cat("must be positive, got ", mass_kg));
    entry.spec.set_mass_kg(mass_kg);
    entry.canonical["mass_kg"] = mass_kg;
  }
  if (value["density_kg_m3"].defined()) {
    double density = value["density_kg_m3"].AsDouble();
    if (density <= 0.0) value["density_kg_m3"].Fail(Cat("must be positive, got ", density));
    entry.spec.set_density_kg_m3(density);
    entry.canonical["density_kg_m3"] = density;
  }
  entry.name = value["name"].defined() ? value["name"].AsString() : default_name;
  if (entry.name.empty()) value["name"].Fail("the name is empty");
  if (entry.name.size() > 128) value["name"].Fail("at most 128 characters");
  entry.spec.set_name(entry.name);
  entry.canonical["name"] = entry.name;
  return entry;
}

v1::OptionValue ParseOptionValue(const YamlValue& value) {
  v1::OptionValue option;
  if (value.is_map()) {
    value.RequireKeys({"number", "integer", "flag", "text"});
    std::vector<std::string> keys = value.Keys();
    if (keys.size() != 1) value.Fail("give exactly one of number, integer, flag, text");
    const std::string& type = keys[0];
    if (type == "number") option.set_number(value[type].AsDouble());
    if (type == "integer") option.set_integer(value[type].AsInt());
    if (type == "flag") option.set_flag(value[type].AsBool());
    if (type == "text") option.set_text(value[type].AsString());
    return option;
  }
  if (!value.is_scalar()) value.Fail("expected an option value (a scalar)");
  const std::string text = value.AsString();
  if (value.is_quoted()) {
    option.set_text(text);
    return option;
  }
  if (text == "true" || text == "false") {
    option.set_flag(text == "true");
    return option;
  }
  int64_t integer = 0;
  const char* end = text.data() + text.size();
  const char* begin = text.data() + ((!text.empty() && text[0] == '+') ? 1 : 0);
  if (auto [ptr, error] = std::from_chars(begin, end, integer);
      error == std::errc() && ptr == end && begin != end) {
    option.set_integer(integer);
    return option;
  }
  double number = 0.0;
  if (auto [ptr, error] = std::from_chars(text.data(), end, number);
      error == std::errc() && ptr == end && !text.empty()) {
    option.set_number(value.AsDouble());  // rejects inf and nan with a message
    return option;
  }
  option.set_text(text);
  return option;
}

nlohmann::json OptionValueToJson(const v1::OptionValue& value) {
  switch (value.value_case()) {
    case v1::OptionValue::kNumber:
      return {{"number", value.number()}};
    case v1::OptionValue::kInteger:
      return {{"integer", value.integer()}};
    case v1::OptionValue::kFlag:
      return {{"flag", value.flag()}};
    case v1::OptionValue::kText:
      return {{"text", value.text()}};
    default:
      return json::object();
  }
}

StyleEntry ParseStyle(const YamlValue& value) {
  StyleEntry entry;
  entry.canonical = json::object();
  entry.location = value.Where();
  if (value.is_scalar()) {
    entry.selection.set_plugin(value.AsString());
  } else {
    value.RequireKeys({"plugin", "max_candidates", "options", "label"});
    if (value["label"].defined()) {
      entry.label = value["label"].AsString();
      if (entry.label.empty()) value["label"].Fail("the label is empty");
      if (entry.label.size() > 128) value["label"].Fail("at most 128 characters");
    }
    if (!value["plugin"].defined()) value.Fail("missing key 'plugin'");
    entry.selection.set_plugin(value["plugin"].AsString());
    if (value["max_candidates"].defined()) {
      int64_t count = value["max_candidates"].AsInt();
      if (count < 1 || count > 64) {
        value["max_candidates"].Fail(Cat("must be in [1, 64], got ", count));
      }
      entry.selection.set_max_candidates(static_cast<int32_t>(count));
      entry.canonical["max_candidates"] = count;
    }
    YamlValue options = value["options"];
    if (options.defined()) {
      json canonical_options = json::object();
      for (const std::string& key : options.Keys()) {
        v1::OptionValue option = ParseOptionValue(options[key]);
        canonical_options[key] = OptionValueToJson(option);
        (*entry.selection.mutable_options())[key] = option;
        entry.option_locations[key] = options[key].Where();
      }
      entry.canonical["options"] = canonical_options;
    }
  }
  if (entry.selection.plugin().empty()) value.Fail("the plugin name is empty");
  entry.canonical["plugin"] = entry.selection.plugin();
  return entry;
}

namespace {

// The optional numeric fields `keys` of a protocol part, into `set(name, value)` and
// `canonical`. A mapping or a list where a number is expected is an error, never skipped.
template <typename Setter>
void ReadNumberFields(const YamlValue& value, std::initializer_list<std::string_view> keys,
                      json* canonical, Setter set) {
  for (std::string_view key : keys) {
    if (!value[key].defined()) continue;
    double number = value[key].AsDouble();
    if (number < 0.0) value[key].Fail(Cat("must not be negative, got ", number));
    set(key, number);
    (*canonical)[std::string(key)] = number;
  }
}

// A protocol part whose keys are all numeric fields.
template <typename Setter>
void ReadNumbers(const YamlValue& value, std::initializer_list<std::string_view> keys,
                 json* canonical, Setter set) {
  *canonical = json::object();
  if (!value.defined()) return;
  value.RequireKeys(keys);
  ReadNumberFields(value, keys, canonical, set);
}

void ReadLift(const YamlValue& value, v1::LiftProtocol* lift, json* canonical) {
  ReadNumbers(value, {"lift_height_m", "hold_s"}, canonical,
              [lift](std::string_view key, double number) {
                if (key == "lift_height_m") lift->set_lift_height_m(number);
                if (key == "hold_s") lift->set_hold_s(number);
              });
}

}  // namespace

ProtocolEntry ParseProtocol(const YamlValue& value) {
  ProtocolEntry entry;
  entry.canonical = json::object();
  std::string kind = "lift";
  YamlValue parameters = value[kind];
  if (value.is_scalar()) {
    kind = value.AsString();
    parameters = value["none"];  // absent: every parameter takes the server's default
  } else if (value.defined()) {
    value.RequireKeys({"lift", "shake", "gravity6", "tug", "thresholds", "time_step_s"});
    std::string found;
    for (std::string_view key : {"lift", "shake", "gravity6", "tug"}) {
      if (value.has(key)) {
        if (!found.empty())
          value.Fail(Cat("give one protocol, not both '", found, "' and '", key, "'"));
        found = key;
      }
    }
    if (!found.empty()) kind = found;
    parameters = value[kind];
  }
  json canonical_parameters;
  v1::TrialProtocol& protocol = entry.protocol;
  if (kind == "lift") {
    ReadLift(parameters, protocol.mutable_lift(), &canonical_parameters);
  } else if (kind == "shake") {
    v1::ShakeProtocol* shake = protocol.mutable_shake();
    canonical_parameters = json::object();
    if (parameters.defined()) {
      // `lift` is a mapping of its own (read below); the other keys are numbers.
      parameters.RequireKeys({"lift", "amplitude_m", "frequency_hz", "duration_s"});
      ReadNumberFields(parameters, {"amplitude_m", "frequency_hz", "duration_s"},
                       &canonical_parameters, [shake](std::string_view key, double number) {
                         if (key == "amplitude_m") shake->set_amplitude_m(number);
                         if (key == "frequency_hz") shake->set_frequency_hz(number);
                         if (key == "duration_s") shake->set_duration_s(number);
                       });
    }
    if (parameters["lift"].defined()) {
      json lift;
      ReadLift(parameters["lift"], shake->mutable_lift(), &lift);
      canonical_parameters["lift"] = lift;
    }
  } else if (kind == "gravity6") {
    v1::Gravity6Protocol* gravity = protocol.mutable_gravity6();
    ReadNumbers(
        parameters, {"per_direction_s"}, &canonical_parameters,
        [gravity](std::string_view, double number) { gravity->set_per_direction_s(number); });
  } else if (kind == "tug") {
    v1::TugProtocol* tug = protocol.mutable_tug();
    ReadNumbers(parameters, {"force_factor", "per_direction_s"}, &canonical_parameters,
                [tug](std::string_view key, double number) {
                  if (key == "force_factor") tug->set_force_factor(number);
                  if (key == "per_direction_s") tug->set_per_direction_s(number);
                });
  } else {
    value.Fail(Cat("unknown protocol '", kind, "'; expected lift, shake, gravity6 or tug"));
  }
  entry.canonical[kind] = canonical_parameters;

  if (value.is_map()) {
    json thresholds;
    v1::TrialThresholds* out = protocol.mutable_thresholds();
    ReadNumbers(value["thresholds"], {"slip_distance_m", "slip_rotation_rad", "drop_distance_m"},
                &thresholds, [out](std::string_view key, double number) {
                  if (key == "slip_distance_m") out->set_slip_distance_m(number);
                  if (key == "slip_rotation_rad") out->set_slip_rotation_rad(number);
                  if (key == "drop_distance_m") out->set_drop_distance_m(number);
                });
    if (!thresholds.empty()) entry.canonical["thresholds"] = thresholds;
    if (value["time_step_s"].defined()) {
      double step = value["time_step_s"].AsDouble();
      if (step <= 0.0) value["time_step_s"].Fail(Cat("must be positive, got ", step));
      protocol.set_time_step_s(step);
      entry.canonical["time_step_s"] = step;
    }
  }
  return entry;
}

v1::EvaluationMode ParseMode(const YamlValue& value) {
  const std::string mode = value.AsString();
  if (mode == "physics") return v1::EVALUATION_MODE_PHYSICS;
  if (mode == "kinematic") return v1::EVALUATION_MODE_KINEMATIC;
  value.Fail(Cat("unknown mode '", mode, "'; expected physics or kinematic"));
}

std::string ModeName(v1::EvaluationMode mode) {
  return mode == v1::EVALUATION_MODE_KINEMATIC ? "kinematic" : "physics";
}

}  // namespace graspd::client
