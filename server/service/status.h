// absl::Status to grpc::Status: the codes share their numbering.
#pragma once

#include <grpcpp/grpcpp.h>

#include <string>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "server/store/sqlite/status.h"
#include "worker/process/log.h"

namespace pumatune::server {

// A store error's statement (sqlite::SqliteContext) stays out of the reply and goes to the log.
inline grpc::Status ToGrpc(const absl::Status& status) {
  if (const std::string context = store::sqlite::SqliteContext(status); !context.empty()) {
    process::Log(absl::StrCat(status.message(), " (in: ", context, ")"));
  }
  return grpc::Status(static_cast<grpc::StatusCode>(status.code()), std::string(status.message()));
}

}  // namespace pumatune::server
