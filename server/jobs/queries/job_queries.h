// Every read of the coordinator's client API: a job and the jobs listed (GetJob, ListJobs, and
// WatchJob's snapshot), a job's generations and individuals, paged so that each reply stays
// within kMaxReplyBytes, a path job's waypoints and track (GetPath), and what is computed from the
// store: a job's best genome decoded to problem units (GetBest), a genome re-simulated on one of
// its job's scenarios (TraceGenome), the validation and the Pareto front. Requests are validated
// here, INVALID_ARGUMENT naming the field. No gRPC here: CoordinatorService adapts these to its
// RPCs. Thread-safe (the store is).
#pragma once

#include <cstddef>

#include "absl/status/statusor.h"
#include "pumatune/v1/coordinator.pb.h"
#include "server/jobs/spec/compiled_jobs.h"
#include "server/store/job_store.h"

namespace pumatune::server {

// What one reply may hold: below gRPC's default 4 MiB receive limit.
inline constexpr size_t kMaxReplyBytes = 3 << 20;

class JobQueries {
 public:
  explicit JobQueries(store::JobStore* store) : store_(store), compiled_(store) {}

  // The job (GetJob). One too large for a reply (stored before specs were limited to
  // kMaxSpecBytes) comes without its spec, Job.damage saying so. NOT_FOUND for an unknown job,
  // DATA_LOSS for one whose row does not decode.
  absl::StatusOr<v1::Job> Job(int64_t job_id);
  // The job whole, as stored (WatchJob's snapshot, and its check for a final state).
  absl::StatusOr<v1::Job> StoredJob(int64_t job_id);

  // A page of jobs, newest first, filtered by state and name. A page also ends before the reply
  // outgrows kMaxReplyBytes; next_page_token continues after its last job. A job too large for a
  // reply is listed as Job returns it. INVALID_ARGUMENT naming page_size, state or page_token.
  absl::StatusOr<v1::ListJobsResponse> ListJobs(const v1::ListJobsRequest& request);

  // The committed generations from `from_generation`, in order, as many as fit one reply (at
  // least one); next_generation is set when more follow. NOT_FOUND for an unknown job.
  absl::StatusOr<v1::GetGenerationsResponse> Generations(const v1::GetGenerationsRequest& request);

  // The individuals of a generation (unset: the last committed; none before the first), of one
  // island or all, from `from_index`, as many as fit one reply (at least one); next_index is set
  // when more follow. NOT_FOUND for an unknown job or generation.
  absl::StatusOr<v1::GetIndividualsResponse> Individuals(const v1::GetIndividualsRequest& request);

  // A path job's summary, start configuration, waypoints, tracked path, and the GA history of
  // `history_points`. NOT_FOUND for an unknown job; INVALID_ARGUMENT naming job_id for a job that
  // is not a path job, history_points for more than 1000 of them, and history_points[i] for a
  // point outside 1..N.
  absl::StatusOr<v1::GetPathResponse> Path(const v1::GetPathRequest& request);

  // The best individual of every committed generation, its genome in problem units with the
  // gene names, and the job's verification. NOT_FOUND for an unknown job, INVALID_ARGUMENT
  // naming job_id for a path job, FAILED_PRECONDITION before the first generation.
  absl::StatusOr<v1::GetBestResponse> Best(int64_t job_id);

  // `request.genome` (problem units; empty: the job's best) simulated on the job's scenario of
  // that name (empty: the first), every stride-th sample and, with solver_steps, the solver's
  // steps, within one reply of kMaxReplyBytes (the stride is raised so that the rows fit).
  // INVALID_ARGUMENT naming the field for a job that is not MRAC tuning, a genome of the wrong
  // size and an unknown scenario.
  absl::StatusOr<v1::TraceGenomeResponse> Trace(const v1::TraceGenomeRequest& request);

  // The job's best on the validation set. NOT_FOUND for an unknown job, FAILED_PRECONDITION
  // before the job has succeeded (or for a job that is not MRAC tuning).
  absl::StatusOr<v1::Validation> Validation(int64_t job_id);

  // The Pareto front of a multi-objective job's generation (pareto_query.cc). NOT_FOUND for an
  // unknown job or generation, INVALID_ARGUMENT naming job_id for a job without NSGA-II islands
  // and pick_weights for weights that do not fit, FAILED_PRECONDITION before the first
  // generation, RESOURCE_EXHAUSTED for a front larger than one reply, DATA_LOSS for a generation
  // stored without individuals.
  absl::StatusOr<v1::GetParetoFrontResponse> ParetoFront(const v1::GetParetoFrontRequest& request);

 private:
  store::JobStore* store_;
  CompiledJobs compiled_;
};

}  // namespace pumatune::server
