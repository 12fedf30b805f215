// A row of the evaluation_attempts table (SCHEMA.md; WorkerStore's), which GenerationStore's
// generation commits and PathStore's waypoint commits write with the work the attempts served.
#pragma once

#include <cstdint>
#include <string>

#include "absl/time/time.h"

namespace pumatune::store {

// One dispatch of one task, for the evaluation_attempts table. outcome is one of OK, ERROR,
// DEADLINE, DISCONNECTED, LATE; a LATE row replaces the row of the attempt it answers.
struct AttemptRow {
  int64_t job_id = 0;
  uint64_t task_id = 0;
  uint32_t attempt = 0;
  std::string worker_id;  // of a worker recorded with WorkerStore::RecordWorker
  absl::Time started_at;
  absl::Time finished_at;
  std::string outcome;
};

}  // namespace pumatune::store
