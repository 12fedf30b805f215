// One dispatch of one task to one worker, as the evaluation_attempts table records it (SPEC 7).
#pragma once

#include <cstdint>
#include <string>

#include "absl/time/time.h"

namespace pumatune::server {

enum class AttemptOutcome {
  kOk,            // its result was used
  kDeadline,      // not answered in time; the task went to another worker
  kDisconnected,  // the worker's stream broke first; the task went back in the queue
  kLate,          // answered after the task had been given to another attempt; ignored
  kError,         // the worker could not evaluate the genome; the task went to another worker
  kRejected,      // its result failed the problem's check (worker_pool.h ResultCheck); the task
                  // went to another worker and the worker was quarantined
};

// As the evaluation_attempts table spells it: OK, DEADLINE, DISCONNECTED, LATE, ERROR, REJECTED.
const char* AttemptOutcomeName(AttemptOutcome outcome);

struct Attempt {
  int64_t job_id = 0;
  uint64_t task_id = 0;
  uint32_t attempt = 0;
  std::string worker_id;
  absl::Time started;
  absl::Time finished;
  AttemptOutcome outcome = AttemptOutcome::kOk;
  std::string note;  // For ERROR and REJECTED: what was wrong, for the job's events.
};

}  // namespace pumatune::server
