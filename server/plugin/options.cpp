// graspd/server/plugin/options.cpp: validation of typed plugin options.
#include "server/plugin/sdk/options.h"

#include <cmath>
#include <set>

#include "server/common/strings.h"

namespace graspd::plugin {
namespace {

using graspd::Cat;

bool IsSnakeCase(std::string_view name) {
  if (name.empty() || name[0] < 'a' || name[0] > 'z') return false;
  for (char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

std::string RangeText(const OptionSpec& spec) {
  return Cat("[", spec.min, ", ", spec.max, "]", *spec.unit ? " " : "", spec.unit);
}

absl::StatusOr<OptionValue> Coerce(std::string_view plugin, const OptionSpec& spec,
                                   const OptionValue& value) {
  auto bad = [&](std::string_view rule) {
    return absl::InvalidArgumentError(
        Cat("plugin '", plugin, "' option '", spec.name, "' = ", DescribeValue(value), ": ", rule));
  };
  switch (spec.type) {
    case OptionType::kDouble: {
      double v;
      if (const double* d = std::get_if<double>(&value)) {
        v = *d;
      } else if (const std::int64_t* i = std::get_if<std::int64_t>(&value)) {
        v = static_cast<double>(*i);
      } else {
        return bad(Cat("must be a ", OptionTypeName(spec.type)));
      }
      if (!std::isfinite(v)) return bad("must be finite");
      if (v < spec.min || v > spec.max) return bad(Cat("must lie in ", RangeText(spec)));
      return OptionValue(v);
    }
    case OptionType::kInteger: {
      std::int64_t v;
      if (const std::int64_t* i = std::get_if<std::int64_t>(&value)) {
        v = *i;
      } else if (const double* d = std::get_if<double>(&value)) {
        if (!std::isfinite(*d) || std::trunc(*d) != *d || std::fabs(*d) > 9.0e15) {
          return bad("must be an integer");
        }
        v = static_cast<std::int64_t>(*d);
      } else {
        return bad("must be an integer");
      }
      if (static_cast<double>(v) < spec.min || static_cast<double>(v) > spec.max) {
        return bad(Cat("must lie in ", RangeText(spec)));
      }
      return OptionValue(v);
    }
    case OptionType::kBool:
      if (!std::holds_alternative<bool>(value))
        return bad(Cat("must be a ", OptionTypeName(spec.type), " (true or false)"));
      return value;
    case OptionType::kString:
      if (!std::holds_alternative<std::string>(value)) {
        return bad(Cat("must be a ", OptionTypeName(spec.type)));
      }
      if (std::get<std::string>(value).size() > 4096) return bad("longer than 4096 bytes");
      return value;
  }
  return bad("has an unknown type");
}

OptionValue DefaultOf(const OptionSpec& spec) {
  switch (spec.type) {
    case OptionType::kDouble:
      return spec.default_number;
    case OptionType::kInteger:
      return static_cast<std::int64_t>(spec.default_number);
    case OptionType::kBool:
      return spec.default_number != 0.0;
    case OptionType::kString:
      return std::string(spec.default_text ? spec.default_text : "");
  }
  return 0.0;
}

}  // namespace

const char* OptionTypeName(OptionType type) {
  switch (type) {
    case OptionType::kDouble:
      return "number";
    case OptionType::kInteger:
      return "integer";
    case OptionType::kBool:
      return "boolean";
    case OptionType::kString:
      return "string";
  }
  return "unknown";
}

std::string DescribeValue(const OptionValue& value) {
  struct Visitor {
    std::string operator()(double v) const { return Cat(v); }
    std::string operator()(std::int64_t v) const { return Cat(v); }
    std::string operator()(bool v) const { return v ? "true" : "false"; }
    std::string operator()(const std::string& v) const {
      return Cat("\"", v.substr(0, 64), v.size() > 64 ? "..." : "", "\"");
    }
  };
  return std::visit(Visitor{}, value);
}

absl::StatusOr<OptionValues> ValidateOptions(std::string_view plugin_name,
                                             std::span<const OptionSpec> specs,
                                             const std::map<std::string, OptionValue>& given) {
  std::map<std::string, OptionValue> values;
  for (const OptionSpec& spec : specs)
    values.emplace(spec.name, DefaultOf(spec));
  for (const auto& [name, value] : given) {
    const OptionSpec* spec = nullptr;
    for (const OptionSpec& s : specs)
      if (name == s.name) spec = &s;
    if (spec == nullptr) {
      std::string known;
      for (const OptionSpec& s : specs)
        known += (known.empty() ? "" : ", ") + std::string(s.name);
      return absl::InvalidArgumentError(
          Cat("plugin '", plugin_name, "' has no option '", name.substr(0, 64),
              "' (its options: ", known.empty() ? "none" : known, ")"));
    }
    absl::StatusOr<OptionValue> coerced = Coerce(plugin_name, *spec, value);
    if (!coerced.ok()) return coerced.status();
    values[name] = *std::move(coerced);
  }
  return OptionValues(std::move(values));
}

absl::Status CheckOptionSpecs(std::span<const OptionSpec> specs) {
  std::set<std::string_view> names;
  for (const OptionSpec& spec : specs) {
    if (spec.name == nullptr || !IsSnakeCase(spec.name)) {
      return absl::InvalidArgumentError(
          Cat("option name '", spec.name ? spec.name : "(null)", "' is not snake_case"));
    }
    if (!names.insert(spec.name).second) {
      return absl::InvalidArgumentError(Cat("option '", spec.name, "' declared twice"));
    }
    if (spec.unit == nullptr || spec.description == nullptr) {
      return absl::InvalidArgumentError(Cat("option '", spec.name, "' has no unit or description"));
    }
    if (spec.type == OptionType::kDouble || spec.type == OptionType::kInteger) {
      if (!(spec.min <= spec.default_number && spec.default_number <= spec.max)) {
        return absl::InvalidArgumentError(Cat("option '", spec.name, "' default ",
                                              spec.default_number, " outside ", RangeText(spec)));
      }
    }
    if (spec.type != OptionType::kDouble && spec.type != OptionType::kInteger &&
        spec.type != OptionType::kBool && spec.type != OptionType::kString) {
      return absl::InvalidArgumentError(Cat("option '", spec.name, "' has no known type"));
    }
  }
  return absl::OkStatus();
}

}  // namespace graspd::plugin
