// The coordinator process: the store, the worker pool, the job manager and the two gRPC servers
// (clients on --listen, workers on --worker-listen), each with health checking and reflection.
#pragma once

#include "absl/status/status.h"
#include "server/service/coordinator_options.h"

namespace pumatune::server {

// Serves until SIGTERM or SIGINT (which the caller has blocked in every thread), then goes
// NOT_SERVING, stops dispatching, lets the generation being committed finish, and shuts down
// within 10 s. Prints "listening clients=HOST:PORT workers=HOST:PORT" once ready.
absl::Status RunCoordinator(const CoordinatorOptions& options);

}  // namespace pumatune::server
