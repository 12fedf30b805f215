// A job's evaluation attempts (server/pool/attempt.h) as the store records them: one row each in
// evaluation_attempts, and for failed ones (errors, rejected results) one MESSAGE event per worker
// and outcome, so that a liar or a broken worker is visible in the job's events.
#pragma once

#include <string>
#include <vector>

#include "pumatune/v1/job.pb.h"
#include "server/pool/attempt.h"
#include "server/store/job_store.h"

namespace pumatune::server {

std::vector<store::AttemptRow> AttemptRows(const std::vector<Attempt>& attempts);

// "worker w3-rogue: 1 result rejected: worker w3-rogue quarantined for 10m: task 17: fitness nan
// is not finite", or "...: 4 errors, the first: ..."; in the order the workers first failed.
std::vector<v1::JobEvent> AttemptEvents(const std::vector<Attempt>& attempts);

// One MESSAGE event per note (RemoteEvaluator::TakeNotes).
std::vector<v1::JobEvent> MessageEvents(const std::vector<std::string>& notes);

}  // namespace pumatune::server
