// Job states and their names for the CLI: "RUNNING" for JOB_STATE_RUNNING, and so on.
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "pumatune/v1/job.pb.h"
#include "pumatune/v1/job_states.h"

namespace pumatune::cli {

// The state's name without the JOB_STATE_ prefix.
std::string StateName(v1::JobState state);

// "queued", "RUNNING", "job_state_succeeded", ...: any case, with or without the prefix;
// INVALID_ARGUMENT "--state: ..." otherwise.
absl::StatusOr<v1::JobState> ParseState(const std::string& text);

// Generations the job runs to, per point for a path job: Stopping.generations as the spec says
// it (filled in by the coordinator, problems::FillDefaults).
uint32_t TotalGenerations(const v1::JobSpec& spec);

}  // namespace pumatune::cli
