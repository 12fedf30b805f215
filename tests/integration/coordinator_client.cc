#include "tests/integration/coordinator_client.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"

namespace pumatune::integration {
namespace {

cli::Connection InsecureConnection(const std::string& address, std::string token) {
  cli::ConnectionOptions options;
  options.address = address;
  options.token = std::move(token);
  // Open fails only on a --tls-ca or --token-file that cannot be read; these options have none.
  return cli::Connection::Open(options).value();
}

}  // namespace

CoordinatorClient::CoordinatorClient(const std::string& address, std::string token)
    : cli::CoordinatorClient(InsecureConnection(address, std::move(token))) {}

absl::StatusOr<JobProgress> CoordinatorClient::Watch(
    int64_t job_id, absl::Duration timeout,
    const std::function<bool(const JobProgress&)>& done) const {
  const absl::Time end = absl::Now() + timeout;
  JobProgress progress;
  while (true) {
    cli::ServerStream<v1::WatchJobResponse> stream = WatchJob(job_id, end);
    v1::WatchJobResponse response;
    while (stream.Read(response)) {
      if (response.has_snapshot()) {
        progress.state = response.snapshot().state();
        progress.generation.reset();
        if (response.snapshot().has_generation()) {
          progress.generation = response.snapshot().generation();
        }
      } else if (response.event().kind() == v1::JOB_EVENT_KIND_STATE) {
        progress.state = response.event().state();
      } else if (response.event().kind() == v1::JOB_EVENT_KIND_GENERATION) {
        progress.generation = response.event().generation().generation();
      }
      if (done(progress)) {
        stream.Cancel();
        stream.Finish().IgnoreError();
        return progress;
      }
    }
    const absl::Status status = stream.Finish();
    if (status.ok() && IsFinal(progress.state)) {
      return absl::FailedPreconditionError(
          absl::StrCat("job ", job_id, " ended in ", v1::JobState_Name(progress.state),
                       " at generation ", progress.generation ? *progress.generation : -1));
    }
    // A stream that ended early (a shutdown) or broke (a killed coordinator): watch again.
    const bool again = status.ok() || absl::IsUnavailable(status);
    if (!again || absl::Now() >= end) {
      return absl::Status(status.ok() ? absl::StatusCode::kDeadlineExceeded : status.code(),
                          absl::StrCat("WatchJob ", job_id, ": ", status.message()));
    }
    absl::SleepFor(absl::Milliseconds(50));
  }
}

absl::StatusOr<JobProgress> CoordinatorClient::WaitForGeneration(int64_t job_id,
                                                                 uint32_t generation,
                                                                 absl::Duration timeout) const {
  return Watch(job_id, timeout, [generation](const JobProgress& p) {
    return p.generation && *p.generation >= generation;
  });
}

absl::StatusOr<v1::Job> CoordinatorClient::WaitForEnd(int64_t job_id,
                                                      absl::Duration timeout) const {
  absl::StatusOr<JobProgress> progress =
      Watch(job_id, timeout, [](const JobProgress& p) { return IsFinal(p.state); });
  if (!progress.ok()) return progress.status();
  return GetJob(job_id);
}

}  // namespace pumatune::integration
