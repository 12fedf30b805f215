// The coordinator process's parts, started and stopped as one: the store (behind its file lock),
// the worker pool, the job manager, the dashboard and metrics endpoints, and the two gRPC servers
// (clients on --listen, workers on --worker-listen), each with health checking and reflection;
// two threads check task deadlines and the store's health. main() takes the signals.
#pragma once

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"
#include "server/dashboard/dashboard_server.h"
#include "server/dashboard/routes.h"
#include "server/jobs/job_manager.h"
#include "server/metrics/coordinator_metrics.h"
#include "server/pool/worker_pool.h"
#include "server/service/coordinator_options.h"
#include "server/service/coordinator_service.h"
#include "server/service/worker_pool_service.h"
#include "server/store/db_lock.h"
#include "server/store/job_store.h"
#include "worker/metrics/endpoint.h"

namespace pumatune::server {

class Coordinator {
 public:
  // Serving once it returns. The flag's name and the reason for what cannot start: the --db file
  // locked by another coordinator or unreadable, a TLS pair gRPC refuses (INVALID_ARGUMENT), an
  // address that cannot be bound (UNAVAILABLE).
  static absl::StatusOr<std::unique_ptr<Coordinator>> Start(const CoordinatorOptions& options);
  ~Coordinator() { Stop(); }
  Coordinator(const Coordinator&) = delete;
  Coordinator& operator=(const Coordinator&) = delete;

  // "listening clients=HOST:PORT workers=HOST:PORT db=PATH", then " http=HOST:PORT" and
  // " metrics=HOST:PORT" when they serve: the ports bound.
  std::string ListeningLine() const;

  // Goes NOT_SERVING, then logs "WHY, shutting down" when `why` is given, stops dispatching
  // (running jobs stay RUNNING, to resume), lets the generation being committed finish, and shuts
  // the servers down within 3 s. Idempotent.
  void Stop(absl::string_view why = "");

 private:
  Coordinator(const CoordinatorOptions& options, store::DbLock db_lock,
              std::unique_ptr<store::JobStore> store);
  absl::Status Serve(std::shared_ptr<grpc::ServerCredentials> credentials);
  // Thread bodies, until Stop: the pool's task deadlines and silent streams; the store's health,
  // probed while it cannot write and told by the client server's health.
  void CheckDeadlines();
  void WatchStore(bool writable);

  const CoordinatorOptions options_;
  store::DbLock db_lock_;  // taken before the store opens (and migrates) the file
  std::unique_ptr<store::JobStore> store_;
  std::shared_ptr<CoordinatorMetrics> metrics_;
  std::unique_ptr<WorkerPool> pool_;
  std::unique_ptr<JobManager> jobs_;
  std::unique_ptr<DashboardRoutes> dashboard_routes_;
  std::unique_ptr<DashboardServer> dashboard_;
  std::unique_ptr<metrics::Endpoint> metrics_endpoint_;
  std::unique_ptr<CoordinatorService> coordinator_service_;
  std::unique_ptr<WorkerPoolService> worker_service_;
  std::unique_ptr<grpc::Server> clients_, workers_;
  int client_port_ = 0, worker_port_ = 0;

  std::atomic<bool> stopping_{false};
  absl::Mutex health_mu_;
  bool serving_ ABSL_GUARDED_BY(health_mu_) = true;  // cleared by Stop: the store's health sets
                                                     // nothing after
  std::thread deadlines_, store_health_;
  bool stopped_ = false;
};

}  // namespace pumatune::server
