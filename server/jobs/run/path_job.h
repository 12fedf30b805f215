// Runs a path job (SPEC 6): for each desired point in turn, a small GA over θ whose fitness the
// workers evaluate, each waypoint committed with its GA history in one transaction; then the
// MRAC closed loop along the joint waypoints, whose flange path is stored with its deviation.
// A point's GA depends only on the job's seed, the point and the two waypoints before it, so a
// job resumed after its last committed waypoint ends bit for bit as an uninterrupted one.
#pragma once

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "server/jobs/run/run_context.h"
#include "server/jobs/spec/job_spec.h"

namespace pumatune::server {

// The reason of the job's success ("planned 148 points, ..."); CANCELLED once `stop` turns true;
// otherwise the error of the store ("recording failed: ...") or of an evaluation.
absl::StatusOr<std::string> RunPathJob(int64_t job_id, const CompiledJob& compiled,
                                       const RunContext& context);

}  // namespace pumatune::server
