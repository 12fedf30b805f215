#include "client/output/proto_json.h"

#include <google/protobuf/util/json_util.h>

#include <string>

namespace pumatune::cli {

nlohmann::ordered_json ProtoToJson(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  std::string text;
  // Printing fails only for messages that cannot exist here (e.g. an Any of an unknown type).
  (void)google::protobuf::util::MessageToJsonString(message, &text, options);
  return nlohmann::ordered_json::parse(text);
}

}  // namespace pumatune::cli
