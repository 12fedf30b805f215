// What running one job needs from the JobManager, for both kinds of run: a tuning run
// (tuning_run.h) and a path run (path_job.h).
#pragma once

#include <functional>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "server/jobs/event_hub.h"
#include "server/metrics/coordinator_metrics.h"
#include "server/pool/worker_pool.h"
#include "server/store/job_store.h"

namespace pumatune::server {

struct RunContext {
  store::JobStore* store;
  WorkerPool* pool;
  EventHub* hub;
  std::function<bool()> stop;  // cancelled or shutting down: checked between and inside GAs
  CoordinatorMetrics* metrics = nullptr;  // null: none
};

// `status` with `context` before its message ("recording failed: ..."), its code and payloads
// kept, so that JobManager still tells a storage fault (sqlite::IsStorageFault).
absl::Status WithContext(absl::string_view context, const absl::Status& status);

}  // namespace pumatune::server
