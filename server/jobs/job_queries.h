// The read-only queries of the coordinator's client API that compute something from the store:
// a job's best genome decoded to problem units (GetBest), and a genome re-simulated on one of
// its job's scenarios (TraceGenome). No gRPC here: CoordinatorService adapts these to its RPCs.
// Thread-safe (the store is).
#pragma once

#include <cstddef>

#include "absl/status/statusor.h"
#include "pumatune/v1/coordinator.pb.h"
#include "server/store/job_store.h"

namespace pumatune::server {

// What one reply may hold: below gRPC's default 4 MiB receive limit.
inline constexpr size_t kMaxReplyBytes = 3 << 20;

class JobQueries {
 public:
  explicit JobQueries(store::JobStore* store) : store_(store) {}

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
};

}  // namespace pumatune::server
