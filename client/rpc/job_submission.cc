#include "client/rpc/job_submission.h"

#include <iostream>
#include <string>

#include "absl/random/random.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "client/output/proto_json.h"

namespace pumatune::cli {
namespace {

// A submission whose reply did not arrive (UNAVAILABLE, DEADLINE_EXCEEDED) is sent again.
constexpr int kSubmitAttempts = 3;

}  // namespace

absl::StatusOr<v1::Job> SubmitJob(const CoordinatorClient& client, const v1::JobSpec& spec) {
  // One id for this submission and its retries, so that a retry of one whose reply was lost
  // gets the job it created rather than a second one.
  absl::BitGen random;
  const std::string request_id = absl::StrFormat("cli-%016x%016x", absl::Uniform<uint64_t>(random),
                                                 absl::Uniform<uint64_t>(random));
  absl::Status status;
  for (int attempt = 1; attempt <= kSubmitAttempts; ++attempt) {
    absl::StatusOr<v1::Job> job = client.Submit(spec, request_id);
    if (job.ok()) return job;
    status = job.status();
    if (!absl::IsUnavailable(status) && !absl::IsDeadlineExceeded(status)) break;
    absl::SleepFor(absl::Milliseconds(500) * attempt);
  }
  return client.connection().Error(status);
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
