// JobRows: what the JobStore's sub-stores (GenerationStore, ResultStore, WorkerStore, PathStore)
// use of the JobStore that owns them.
#pragma once

#include <cstdint>
#include <optional>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "pumatune/v1/job.pb.h"
#include "server/store/attempt_row.h"

namespace pumatune::store {

// The job rows that every commit shares (the job's state, its events, its updated_at, the
// evaluation attempts that served it) and the store's write-fault tracking, and nothing more: a
// sub-store writes its own tables and reaches the jobs and job_events tables only through this.
// JobStore implements it on its one connection; each method is called with the JobStore's mutex
// held, inside the caller's transaction when it has one.
class JobRows {
 public:
  // NOT_FOUND for an unknown job.
  virtual absl::Status CheckExists(int64_t job_id) = 0;
  // NOT_FOUND for an unknown job; FAILED_PRECONDITION unless it is RUNNING.
  virtual absl::Status CheckRunning(int64_t job_id) = 0;
  // The job's last committed generation as its jobs row reads it (Job.generation); nullopt before
  // generation 0 is committed. NOT_FOUND for an unknown job.
  virtual absl::StatusOr<std::optional<int64_t>> LastGeneration(int64_t job_id) = 0;
  // What every commit ends with, in its transaction: the evaluation attempts that served it
  // (WorkerStore's table), `events` (their kind, message and state) numbered (seq) and stamped
  // now, and the job's updated_at, now too.
  virtual absl::Status EndCommit(int64_t job_id, absl::Span<v1::JobEvent> events,
                                 absl::Span<const AttemptRow> attempts) = 0;
  // Returns `status`; a storage fault makes the store unwritable and is logged once.
  virtual absl::Status Noted(absl::Status status) = 0;

 protected:
  ~JobRows() = default;
};

}  // namespace pumatune::store
