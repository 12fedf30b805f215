// What every job command starts with: its JOB argument parsed (args/job_id.h) and a client of
// the coordinator opened; and the job itself, by GetJob.
#pragma once

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "client/rpc/connection.h"
#include "client/rpc/coordinator_client.h"
#include "pumatune/v1/job.pb.h"

namespace pumatune::cli {

struct JobTarget {
  int64_t id;
  CoordinatorClient client;
};

// INVALID_ARGUMENT for a JOB that is not a job id, or a --tls-ca file that cannot be read.
absl::StatusOr<JobTarget> OpenJobTarget(const std::string& job, const ConnectionOptions& options);

// The job; a failed call as Connection::Error names it ("no job '7'").
absl::StatusOr<v1::Job> FetchJob(const CoordinatorClient& client, int64_t id);

}  // namespace pumatune::cli
