// The tests' gRPC client of the Coordinator service: the token as metadata, a deadline on every
// call, and waits on WatchJob for a committed generation or the job's end.
#pragma once

#include <grpcpp/grpcpp.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "pumatune/v1/coordinator.grpc.pb.h"
#include "pumatune/v1/job_states.h"

namespace pumatune::integration {

// What WatchJob has told about a job so far.
struct JobProgress {
  v1::JobState state = v1::JOB_STATE_UNSPECIFIED;
  std::optional<uint32_t> generation;  // The last committed one.
};

class CoordinatorClient {
 public:
  // An empty token sends no authorization metadata.
  explicit CoordinatorClient(const std::string& address, std::string token = "");

  // A context with the token and a deadline `timeout` from now. With `wait_for_ready`, the call
  // waits (until the deadline) for a server that is not up yet.
  std::unique_ptr<grpc::ClientContext> Context(absl::Duration timeout = absl::Seconds(10),
                                               bool wait_for_ready = false) const;
  v1::Coordinator::Stub& stub() { return *stub_; }

  absl::StatusOr<v1::Job> Submit(const v1::JobSpec& spec, const std::string& request_id = "");
  absl::StatusOr<v1::Job> GetJob(int64_t job_id);
  absl::StatusOr<v1::Job> Cancel(int64_t job_id, const std::string& reason = "");
  // Every page of GetGenerations and GetIndividuals, joined.
  absl::StatusOr<v1::GetGenerationsResponse> GetGenerations(int64_t job_id);
  // The last committed generation's individuals when `generation` is unset.
  absl::StatusOr<v1::GetIndividualsResponse> GetIndividuals(
      int64_t job_id, std::optional<uint32_t> generation = std::nullopt);
  absl::StatusOr<v1::GetBestResponse> GetBest(int64_t job_id);
  absl::StatusOr<v1::GetParetoFrontResponse> GetParetoFront(
      const v1::GetParetoFrontRequest& request);
  // Every job, following the pages.
  absl::StatusOr<std::vector<v1::Job>> ListAllJobs();

  // Follows WatchJob until generation `generation` is committed; an error if the job ends first.
  absl::StatusOr<JobProgress> WaitForGeneration(int64_t job_id, uint32_t generation,
                                                absl::Duration timeout);
  // Follows WatchJob, across coordinator restarts, until the job is in a final state; then the
  // job as GetJob returns it.
  absl::StatusOr<v1::Job> WaitForEnd(int64_t job_id, absl::Duration timeout);

 private:
  // Watches until `done` holds; reconnects while the coordinator is away (UNAVAILABLE).
  absl::StatusOr<JobProgress> Watch(int64_t job_id, absl::Duration timeout,
                                    const std::function<bool(const JobProgress&)>& done);

  std::string token_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::Coordinator::Stub> stub_;
};

// The gRPC status as an absl::Status with the same code and message.
absl::Status ToAbsl(const grpc::Status& status);

}  // namespace pumatune::integration
