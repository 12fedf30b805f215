// The tests' client of the coordinator: the CLI's typed client (client/rpc/coordinator_client.h)
// on an address and token, whose failures are the calls' own statuses (the gRPC code and the
// server's message), and waits on WatchJob for a committed generation or the job's end.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "client/rpc/coordinator_client.h"
#include "pumatune/v1/coordinator.pb.h"
#include "pumatune/v1/job_states.h"

namespace pumatune::integration {

// What WatchJob has told about a job so far.
struct JobProgress {
  v1::JobState state = v1::JOB_STATE_UNSPECIFIED;
  std::optional<uint32_t> generation;  // The last committed one.
};

class CoordinatorClient : public cli::CoordinatorClient {
 public:
  // An insecure channel; an empty token sends no authorization metadata.
  explicit CoordinatorClient(const std::string& address, std::string token = "");

  // Follows WatchJob until generation `generation` is committed; an error if the job ends first.
  absl::StatusOr<JobProgress> WaitForGeneration(int64_t job_id, uint32_t generation,
                                                absl::Duration timeout) const;
  // Follows WatchJob, across coordinator restarts, until the job is in a final state; then the
  // job as GetJob returns it.
  absl::StatusOr<v1::Job> WaitForEnd(int64_t job_id, absl::Duration timeout) const;

 private:
  // Watches until `done` holds; reconnects while the coordinator is away (UNAVAILABLE).
  absl::StatusOr<JobProgress> Watch(int64_t job_id, absl::Duration timeout,
                                    const std::function<bool(const JobProgress&)>& done) const;
};

}  // namespace pumatune::integration
