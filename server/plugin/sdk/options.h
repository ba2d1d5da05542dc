// graspd/server/plugin/sdk/options.h: typed plugin options with defaults, units and ranges.
//
// A plugin declares its options as a static array of OptionSpec. A client sends values by
// name; graspd validates them against the spec before the plugin sees them (unknown name,
// wrong type, out of range, not finite -> an error naming option, value and rule) and fills
// in the defaults, so a plugin reads every declared option without checking.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <variant>

#include "absl/status/statusor.h"

namespace graspd::plugin {

enum class OptionType : std::uint32_t { kDouble = 1, kInteger = 2, kBool = 3, kString = 4 };

struct OptionSpec {
  const char* name;  // snake_case, with a unit suffix where it has one: "spacing_m"
  OptionType type;
  const char* unit;          // "m", "rad", "1" (dimensionless), "" for booleans and strings
  const char* description;   // one line
  double default_number;     // default for kDouble, kInteger (integral value), kBool (0 or 1)
  const char* default_text;  // default for kString
  double min;                // inclusive bounds for kDouble and kInteger
  double max;
};

// For plugins that take no options: GRASPD_GRASP_STYLE_PLUGIN(..., graspd::plugin::kNoOptions).
inline constexpr std::array<OptionSpec, 0> kNoOptions{};

using OptionValue = std::variant<double, std::int64_t, bool, std::string>;

// Validated values: every declared option present with the type its spec says.
class OptionValues {
 public:
  OptionValues() = default;
  explicit OptionValues(std::map<std::string, OptionValue> values) : values_(std::move(values)) {}

  // The accessors throw std::out_of_range / std::bad_variant_access only on a plugin bug
  // (reading an option it did not declare or with the wrong type).
  double Double(const std::string& name) const { return std::get<double>(values_.at(name)); }
  std::int64_t Integer(const std::string& name) const {
    return std::get<std::int64_t>(values_.at(name));
  }
  bool Bool(const std::string& name) const { return std::get<bool>(values_.at(name)); }
  const std::string& String(const std::string& name) const {
    return std::get<std::string>(values_.at(name));
  }
  const std::map<std::string, OptionValue>& values() const { return values_; }

 private:
  std::map<std::string, OptionValue> values_;
};

// Checks `given` against `specs` and fills defaults. Integers given as doubles with an integral
// value are accepted (JSON and proto clients often cannot tell them apart).
// Returns InvalidArgument naming the plugin, option, value and rule.
absl::StatusOr<OptionValues> ValidateOptions(std::string_view plugin_name,
                                             std::span<const OptionSpec> specs,
                                             const std::map<std::string, OptionValue>& given);

// Checks a plugin's own declarations (unique snake_case names, defaults inside their bounds).
absl::Status CheckOptionSpecs(std::span<const OptionSpec> specs);

std::string DescribeValue(const OptionValue& value);

// "number", "integer", "boolean", "string": the names messages and ListPlugins use.
const char* OptionTypeName(OptionType type);

}  // namespace graspd::plugin
