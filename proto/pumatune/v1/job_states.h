// What the job states of job.proto mean (SPEC 7 Job): QUEUED → RUNNING → SUCCEEDED | FAILED |
// CANCELLED. The one home of that rule for the coordinator, the CLI and the tests.
#pragma once

#include "pumatune/v1/job.pb.h"

namespace pumatune::v1 {

// SUCCEEDED, FAILED or CANCELLED: the job will not change again.
inline bool IsFinal(JobState state) {
  return state == JOB_STATE_SUCCEEDED || state == JOB_STATE_FAILED || state == JOB_STATE_CANCELLED;
}

}  // namespace pumatune::v1
