// Runs a tuning job (SPEC 7): the island model on the workers, every generation committed with
// its events and evaluation attempts in one transaction and published; a job with a committed
// generation resumes from it, ending bit for bit as an uninterrupted run. An MRAC job's best is
// then verified at tolerances 100 times tighter and validated on the validation set.
#pragma once

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "server/jobs/run/run_context.h"
#include "server/jobs/spec/job_spec.h"

namespace pumatune::server {

// The reason of the job's success ("stopped by generations; ..."); CANCELLED once `stop` turns
// true; otherwise the error of the store ("recording failed: ..."), of the engine, or of the
// verification or validation of the best ("verifying the best failed: ...").
absl::StatusOr<std::string> RunTuningJob(int64_t job_id, const CompiledJob& compiled,
                                         const RunContext& context);

}  // namespace pumatune::server
