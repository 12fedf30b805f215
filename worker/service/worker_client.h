// The worker's life: dial the coordinator, hold a Session until the stream ends, then dial again
// after an exponential backoff (0.1 s doubling to 5 s, jittered by the worker's name), until
// asked to stop. Works when started before the coordinator and across coordinator restarts.
#pragma once

#include <functional>
#include <memory>

#include "absl/synchronization/mutex.h"
#include "pumatune/v1/worker.grpc.pb.h"
#include "worker/metrics/worker_metrics.h"
#include "worker/service/session.h"
#include "worker/service/task_pool.h"
#include "worker/service/worker_options.h"

namespace pumatune::worker {

class WorkerClient {
 public:
  // `on_connected(true)` when a coordinator has welcomed the worker, `(false)` when that stream
  // ends; e.g. for the health status. `metrics` (outliving the client) counts tasks and
  // reconnections.
  WorkerClient(const WorkerOptions& options, std::function<void(bool)> on_connected,
               metrics::WorkerMetrics& metrics);
  ~WorkerClient();

  // Blocks until Stop: connects, evaluates, reconnects.
  void Run();

  // Thread-safe. Takes no new tasks, finishes and answers those received, closes the stream, and
  // makes Run return. A second call cancels the stream at once, dropping the work in flight.
  void Stop();

 private:
  const WorkerOptions& options_;
  const std::function<void(bool)> on_connected_;
  metrics::WorkerMetrics& metrics_;
  std::unique_ptr<v1::WorkerPool::Stub> stub_;
  TaskPool pool_;

  absl::Mutex mutex_;
  absl::CondVar stopped_;
  int stop_requests_ ABSL_GUARDED_BY(mutex_) = 0;
  Session* session_ ABSL_GUARDED_BY(mutex_) = nullptr;  // the current one, while Run holds it
};

}  // namespace pumatune::worker
