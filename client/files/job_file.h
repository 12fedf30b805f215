// Job files: a JobSpec in the protobuf JSON mapping (SPEC 8), e.g.
//   {"name": "step", "mrac": {"model": "puma560-akb", "scenarios": [{"name": "step"}]},
//    "ga": {"islands": 2, "populationSize": 40}, "seed": "7", "stopping": {"generations": 10}}
// Field names may be the proto's (population_size) or lowerCamelCase (populationSize).
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "pumatune/v1/job.pb.h"

namespace pumatune::cli {

// INVALID_ARGUMENT for malformed JSON (with its line and column) or a field the mapping rejects
// (unknown, wrong type, out of range), named by its path, e.g. "mrac.scenarios[0] wieght".
absl::StatusOr<v1::JobSpec> JobSpecFromJson(const std::string& text);

// JobSpecFromJson of the file's text; errors are prefixed "job file 'PATH': ".
absl::StatusOr<v1::JobSpec> ReadJobFile(const std::string& path);

}  // namespace pumatune::cli
