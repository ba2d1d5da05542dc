// graspd/server/service/plugin_conversion.cpp
#include "server/service/plugin_conversion.h"

#include "server/common/strings.h"

namespace graspd::service {

v1::PluginDescription ToProto(const plugin::PluginInfo& info) {
  v1::PluginDescription out;
  out.set_name(info.name);
  out.set_version(info.version);
  out.set_summary(info.summary);
  out.set_kind(info.kind == GraspdPluginKind::kGraspStyle ? v1::PLUGIN_KIND_GRASP_STYLE
                                                          : v1::PLUGIN_KIND_CONTROLLER);
  for (const plugin::OptionSpec& spec : info.options) {
    v1::OptionDescription* o = out.add_options();
    o->set_name(spec.name);
    o->set_type(plugin::OptionTypeName(spec.type));
    o->set_unit(spec.unit);
    o->set_description(spec.description);
    switch (spec.type) {
      case plugin::OptionType::kDouble:
        o->mutable_default_value()->set_number(spec.default_number);
        break;
      case plugin::OptionType::kInteger:
        o->mutable_default_value()->set_integer(static_cast<std::int64_t>(spec.default_number));
        break;
      case plugin::OptionType::kBool:
        o->mutable_default_value()->set_flag(spec.default_number != 0.0);
        break;
      case plugin::OptionType::kString:
        o->mutable_default_value()->set_text(spec.default_text ? spec.default_text : "");
        break;
    }
    o->set_min(spec.min);
    o->set_max(spec.max);
  }
  return out;
}

absl::StatusOr<std::map<std::string, plugin::OptionValue>> FromProto(
    const google::protobuf::Map<std::string, v1::OptionValue>& options, const std::string& field) {
  std::map<std::string, plugin::OptionValue> out;
  for (const auto& [name, value] : options) {
    switch (value.value_case()) {
      case v1::OptionValue::kNumber:
        out.emplace(name, value.number());
        break;
      case v1::OptionValue::kInteger:
        out.emplace(name, value.integer());
        break;
      case v1::OptionValue::kFlag:
        out.emplace(name, value.flag());
        break;
      case v1::OptionValue::kText:
        out.emplace(name, value.text());
        break;
      case v1::OptionValue::VALUE_NOT_SET:
        return absl::InvalidArgumentError(
            Cat(field, "[\"", name.substr(0, 64), "\"]: option value is not set"));
    }
  }
  return out;
}

}  // namespace graspd::service
