// Submitting a job and printing it, for `pumatune submit` and `pumatune plan`.
#pragma once

#include "absl/status/statusor.h"
#include "client/rpc/coordinator_client.h"
#include "pumatune/v1/job.pb.h"

namespace pumatune::cli {

// The job as the coordinator stored it, or the call's error as Connection::Error gives it. A call
// whose reply did not arrive (UNAVAILABLE, DEADLINE_EXCEEDED) is sent again, with the same
// request id.
absl::StatusOr<v1::Job> SubmitJob(const CoordinatorClient& client, const v1::JobSpec& spec);

// Prints the job's id, or with `json` the Job: indented, or on one line when `watch` will follow
// it with JSON lines.
void PrintSubmitted(const v1::Job& job, bool json, bool watch);

}  // namespace pumatune::cli
