#include "client/rpc/job_submission.h"

#include <iostream>

#include "client/output/proto_json.h"
#include "pumatune/v1/coordinator.grpc.pb.h"

namespace pumatune::cli {

absl::StatusOr<v1::Job> SubmitJob(const Connection& connection, const v1::JobSpec& spec) {
  v1::SubmitJobRequest request;
  *request.mutable_spec() = spec;
  v1::Job job;
  const grpc::Status status = v1::Coordinator::NewStub(connection.channel())
                                  ->SubmitJob(connection.UnaryContext().get(), request, &job);
  if (!status.ok()) return connection.Error(status);
  return job;
}

void PrintSubmitted(const v1::Job& job, bool json, bool watch) {
  if (!json) {
    std::cout << job.id() << std::endl;
  } else if (watch) {
    std::cout << ProtoToJson(job).dump() << std::endl;  // the first of the JSON lines
  } else {
    std::cout << ProtoToJson(job).dump(2) << "\n";
  }
}

}  // namespace pumatune::cli
