// One WorkerPool.Connect stream (proto/pumatune/v1/worker.proto), from Hello to its end: the
// reader takes Welcome, ProblemSpecs and Batches, the task pool evaluates, and a writer thread
// sends the Results (all those queued while the previous write was under way go in one message)
// and a Heartbeat whenever nothing has been sent for Welcome.heartbeat_interval_s.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "absl/time/time.h"
#include "grpcpp/support/status.h"
#include "pumatune/v1/worker.grpc.pb.h"
#include "worker/metrics/worker_metrics.h"
#include "worker/service/task_pool.h"
#include "worker/service/worker_options.h"

namespace pumatune::worker {

struct SessionEnd {
  bool welcomed = false;  // the coordinator answered Hello
  grpc::Status status;    // of the call
};

class Session {
 public:
  // `metrics` counts the tasks evaluated and must outlive the tasks the pool runs.
  Session(v1::WorkerPool::Stub& stub, const WorkerOptions& options, TaskPool& pool,
          metrics::WorkerMetrics& metrics);
  ~Session();

  // Runs the stream to its end; `on_welcome` is called when the coordinator answers Hello. A
  // broken stream drops its queued tasks (the coordinator re-dispatches them) and discards the
  // results of those running.
  SessionEnd Run(const std::function<void(const v1::Welcome&)>& on_welcome);

  // Thread-safe. Takes no new tasks, finishes those received, sends their results, then closes
  // the stream (cancelling it if the coordinator has not ended the call within a grace period).
  void Drain();
  // Thread-safe. Ends the stream now; results not yet sent are lost.
  void Cancel();

 private:
  struct State;
  static void RunTask(State& state, const v1::Task& task, absl::Time received);
  void WriteLoop();

  v1::WorkerPool::Stub& stub_;
  const WorkerOptions& options_;
  TaskPool& pool_;
  std::shared_ptr<State> state_;
};

}  // namespace pumatune::worker
