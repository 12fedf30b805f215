#include "client/rpc/job_target.h"

#include <utility>

#include "client/args/job_id.h"

namespace pumatune::cli {

absl::StatusOr<JobTarget> OpenJobTarget(const std::string& job, const ConnectionOptions& options) {
  const absl::StatusOr<int64_t> id = ParseJobId(job);
  if (!id.ok()) return id.status();
  absl::StatusOr<CoordinatorClient> client = CoordinatorClient::Open(options);
  if (!client.ok()) return client.status();
  return JobTarget{*id, *std::move(client)};
}

absl::StatusOr<v1::Job> FetchJob(const CoordinatorClient& client, int64_t id) {
  absl::StatusOr<v1::Job> job = client.GetJob(id);
  if (!job.ok()) return client.connection().Error(job.status(), std::to_string(id));
  return job;
}

}  // namespace pumatune::cli
