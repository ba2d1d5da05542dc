#include "client/proto_json.h"

#include <google/protobuf/util/json_util.h>

namespace graspd::client {

std::string ProtoToJsonText(const google::protobuf::Message& message, bool pretty) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  options.add_whitespace = pretty;
  std::string text;
  if (!google::protobuf::util::MessageToJsonString(message, &text, options).ok()) return "{}";
  return text;
}

nlohmann::json ProtoToJson(const google::protobuf::Message& message) {
  return nlohmann::json::parse(ProtoToJsonText(message), nullptr, /*allow_exceptions=*/false);
}

}  // namespace graspd::client
