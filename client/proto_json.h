// graspd/client/proto_json.h: protobuf messages as JSON for graspctl's --json output and the
// results database (proto field names kept in snake_case, as in the .proto files).
#pragma once

#include <google/protobuf/message.h>

#include <nlohmann/json.hpp>
#include <string>

namespace graspd::client {

std::string ProtoToJsonText(const google::protobuf::Message& message, bool pretty = false);
nlohmann::json ProtoToJson(const google::protobuf::Message& message);

}  // namespace graspd::client
