// The best genome of a job as a gains file (client/files/gains_file.h) that `pumatune simulate
// --gains` reads, annotated with the job, its fitness and where it was found:
//   {"comment": "...", "job": 7, "fitness": 0.123, "generation": 20, "island": 1,
//    "adaptation": {...}, "parameterization": "diagonal", "genes": {"Kp1": ..., "mu": ...}}
// with the job's adaptation law when it has one (job.proto Adaptation, in its JSON mapping).
#pragma once

#include <cstdint>

#include "absl/status/statusor.h"
#include "nlohmann/json.hpp"
#include "pumatune/v1/coordinator.pb.h"
#include "worker/control/gains.h"

namespace pumatune::cli {

// The gains and the annotations of their file, for GainsToJson and WriteGainsFile.
struct BestGains {
  control::MracGains gains;
  nlohmann::ordered_json annotations;
};

// FAILED_PRECONDITION if the best genome is not one of MRAC gains (a benchmark job, or a size or
// gene names other than control::DefaultGenes give for the parameterization).
absl::StatusOr<BestGains> BestGainsOf(int64_t job_id, const v1::GetBestResponse& best);

}  // namespace pumatune::cli
