// graspd/server/service/plugin_conversion.h: plugin descriptions and options, proto <-> domain.
#pragma once

#include <map>
#include <string>

#include "absl/status/statusor.h"
#include "graspd/v1/types.pb.h"
#include "server/plugin/registry.h"

namespace graspd::service {

v1::PluginDescription ToProto(const plugin::PluginInfo& info);

// A proto option map as the registry's untyped values. InvalidArgument for an unset value.
absl::StatusOr<std::map<std::string, plugin::OptionValue>> FromProto(
    const google::protobuf::Map<std::string, v1::OptionValue>& options, const std::string& field);

}  // namespace graspd::service
