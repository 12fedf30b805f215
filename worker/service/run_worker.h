// The pumatune-worker process after its flags: health server, stop signals, the client loop.
#pragma once

#include "worker/service/worker_options.h"

namespace pumatune::worker {

// Runs until SIGTERM or SIGINT, then drains (WorkerClient::Stop) and returns the exit code: 0, or
// 1 if the health server cannot listen. Call process::BlockStopSignals first.
int RunWorker(const WorkerOptions& options);

}  // namespace pumatune::worker
