// absl::Status to grpc::Status: the codes share their numbering.
#pragma once

#include <grpcpp/grpcpp.h>

#include <cstdio>
#include <string>

#include "absl/status/status.h"
#include "server/store/sqlite/status.h"

namespace pumatune::server {

// A store error's statement (sqlite::SqliteContext) stays out of the reply and goes to the log.
inline grpc::Status ToGrpc(const absl::Status& status) {
  if (const std::string context = store::sqlite::SqliteContext(status); !context.empty()) {
    std::fprintf(stderr, "pumatune-coordinator: %s (in: %s)\n",
                 std::string(status.message()).c_str(), context.c_str());
  }
  return grpc::Status(static_cast<grpc::StatusCode>(status.code()), std::string(status.message()));
}

}  // namespace pumatune::server
