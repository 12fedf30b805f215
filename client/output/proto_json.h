// Protobuf messages in the --json output of the job commands: the protobuf JSON mapping with the
// proto's field names (snake_case), every scalar field printed even at its default so that keys
// are stable, enums by name, 64-bit integers as strings (as the mapping requires).
#pragma once

#include <google/protobuf/message.h>

#include "nlohmann/json.hpp"

namespace pumatune::cli {

nlohmann::ordered_json ProtoToJson(const google::protobuf::Message& message);

}  // namespace pumatune::cli
