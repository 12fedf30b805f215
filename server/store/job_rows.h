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
  // Stores `events` (their kind, message and state), numbered (seq) and stamped `time_ms`.
  virtual absl::Status AppendEvents(int64_t job_id, int64_t time_ms,
                                    absl::Span<v1::JobEvent> events) = 0;
  // Stores the evaluation attempts that served a commit (WorkerStore's table).
  virtual absl::Status InsertAttempts(absl::Span<const AttemptRow> attempts) = 0;
  // Sets the job's updated_at.
  virtual absl::Status TouchJob(int64_t job_id, int64_t time_ms) = 0;
  // Returns `status`; a storage fault makes the store unwritable and is logged once.
  virtual absl::Status Noted(absl::Status status) = 0;

 protected:
  ~JobRows() = default;
};

}  // namespace pumatune::store
