#include "worker/service/run_worker.h"

#include <signal.h>
#include <string.h>

#include <memory>

#include "absl/strings/str_cat.h"
#include "worker/metrics/endpoint.h"
#include "worker/metrics/worker_metrics.h"
#include "worker/process/log.h"
#include "worker/process/stop_signals.h"
#include "worker/service/health_server.h"
#include "worker/service/worker_client.h"

namespace pumatune::worker {

using process::Log;
using process::StopSignalThread;

int RunWorker(const WorkerOptions& options) {
  std::unique_ptr<HealthServer> health;
  if (!options.health_listen.empty()) {
    absl::StatusOr<std::unique_ptr<HealthServer>> started =
        HealthServer::Start(options.health_listen);
    if (!started.ok()) {
      Log(started.status().message());
      return 1;
    }
    health = *std::move(started);
    Log(absl::StrCat("health checking on port ", health->port()));
  }
  const auto metrics = std::make_shared<metrics::WorkerMetrics>(options.threads);
  std::unique_ptr<metrics::Endpoint> metrics_endpoint;
  if (!options.metrics_listen.empty()) {
    absl::StatusOr<std::unique_ptr<metrics::Endpoint>> started =
        metrics::Endpoint::Start(options.metrics_listen, metrics);
    if (!started.ok()) {
      Log(started.status().message());
      return 1;
    }
    metrics_endpoint = *std::move(started);
    Log(absl::StrCat("metrics on port ", metrics_endpoint->port()));
  }
  WorkerClient client(
      options,
      [&](bool connected) {
        if (health) health->SetServing(connected);
      },
      *metrics);
  StopSignalThread signals([&](int signo) {
    if (signo == SIGHUP) {
      Log("SIGHUP ignored, still working (SIGTERM stops)");
      return;
    }
    Log(absl::StrCat(sigdescr_np(signo), ": finishing the work in flight (again to drop it)"));
    client.Stop();
  });
  Log(absl::StrCat("'", options.name, "' dialing ", options.coordinator, " with ", options.threads,
                   " threads"));
  client.Run();
  Log("stopped");
  return 0;
}

}  // namespace pumatune::worker
