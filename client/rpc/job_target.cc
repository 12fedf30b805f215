#include "client/rpc/job_target.h"

#include <utility>

#include "client/args/job_id.h"
#include "pumatune/v1/coordinator.grpc.pb.h"

namespace pumatune::cli {

absl::StatusOr<JobTarget> OpenJobTarget(const std::string& job, const ConnectionOptions& options) {
  const absl::StatusOr<int64_t> id = ParseJobId(job);
  if (!id.ok()) return id.status();
  absl::StatusOr<Connection> connection = Connection::Open(options);
  if (!connection.ok()) return connection.status();
  return JobTarget{*id, *std::move(connection)};
}

absl::StatusOr<v1::Job> FetchJob(const Connection& connection, int64_t id) {
  v1::GetJobRequest request;
  request.set_job_id(id);
  v1::Job job;
  const grpc::Status status = v1::Coordinator::NewStub(connection.channel())
                                  ->GetJob(connection.UnaryContext().get(), request, &job);
  if (!status.ok()) return connection.Error(status, std::to_string(id));
  return job;
}

}  // namespace pumatune::cli
