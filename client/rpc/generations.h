// Every committed generation of a job, following GetGenerations' pages (next_generation).
#pragma once

#include <cstdint>

#include "absl/status/statusor.h"
#include "client/rpc/connection.h"
#include "pumatune/v1/coordinator.pb.h"

namespace pumatune::cli {

// The gRPC error as Connection::Error gives it; NOT_FOUND for an unknown job.
absl::StatusOr<v1::GetGenerationsResponse> FetchGenerations(const Connection& connection,
                                                            int64_t job_id);

}  // namespace pumatune::cli
