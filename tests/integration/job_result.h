// Everything a finished job produced, fetched over gRPC, and a bit-for-bit comparison of two runs.
#pragma once

#include <cstdint>

#include "absl/status/statusor.h"
#include "pumatune/v1/coordinator.pb.h"
#include "tests/integration/coordinator_client.h"

namespace pumatune::integration {

struct JobResult {
  v1::Job job;
  v1::GetGenerationsResponse generations;
  v1::GetIndividualsResponse last_individuals;  // Of the last committed generation.
  v1::GetBestResponse best;
};

absl::StatusOr<JobResult> FetchResult(CoordinatorClient& client, int64_t job_id);

// Adds a GoogleTest failure for the first difference between two runs of the same spec in: every
// generation's island stats, evaluations and migrations, the last generation's individuals
// (genome, fitness, diagnostics), the best and the final state, compared bit for bit. Wall times
// and job ids may differ.
void ExpectSameResult(const JobResult& expected, const JobResult& actual);

}  // namespace pumatune::integration
