#include "client/rpc/job_submission.h"

#include <iostream>
#include <memory>

#include "absl/random/random.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "client/output/proto_json.h"
#include "pumatune/v1/coordinator.grpc.pb.h"

namespace pumatune::cli {
namespace {

// A submission whose reply did not arrive (UNAVAILABLE, DEADLINE_EXCEEDED) is sent again.
constexpr int kSubmitAttempts = 3;

}  // namespace

absl::StatusOr<v1::Job> SubmitJob(const Connection& connection, const v1::JobSpec& spec) {
  v1::SubmitJobRequest request;
  *request.mutable_spec() = spec;
  // One id for this submission and its retries, so that a retry of one whose reply was lost
  // gets the job it created rather than a second one.
  absl::BitGen random;
  request.set_request_id(absl::StrFormat("cli-%016x%016x", absl::Uniform<uint64_t>(random),
                                         absl::Uniform<uint64_t>(random)));
  const std::unique_ptr<v1::Coordinator::Stub> stub =
      v1::Coordinator::NewStub(connection.channel());
  grpc::Status status;
  for (int attempt = 1; attempt <= kSubmitAttempts; ++attempt) {
    v1::Job job;
    status = stub->SubmitJob(connection.UnaryContext().get(), request, &job);
    if (status.ok()) return job;
    if (status.error_code() != grpc::StatusCode::UNAVAILABLE &&
        status.error_code() != grpc::StatusCode::DEADLINE_EXCEEDED) {
      break;
    }
    absl::SleepFor(absl::Milliseconds(500) * attempt);
  }
  return connection.Error(status);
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
