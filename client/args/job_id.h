// The JOB argument of the job commands: a job id as the coordinator assigns them.
#pragma once

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"

namespace pumatune::cli {

// A positive integer; INVALID_ARGUMENT "JOB: ..." otherwise.
absl::StatusOr<int64_t> ParseJobId(const std::string& text);

}  // namespace pumatune::cli
