// The worker-facing gRPC service (proto/pumatune/v1/worker.proto): a thin adapter between each
// worker's Connect stream and the WorkerPool. The handler thread reads (Hello, Results,
// Heartbeat); a writer thread per stream drains what the pool sends, so the pool never blocks on
// a slow worker.
#pragma once

#include <atomic>

#include "pumatune/v1/worker.grpc.pb.h"
#include "server/pool/worker_pool.h"
#include "server/service/auth.h"
#include "server/store/job_store.h"

namespace pumatune::server {

class WorkerPoolService final : public v1::WorkerPool::Service {
 public:
  // `store`, when not null, records every worker that connects.
  WorkerPoolService(WorkerPool* pool, store::JobStore* store, TokenCheck token,
                    absl::Duration heartbeat_interval)
      : pool_(pool),
        store_(store),
        token_(std::move(token)),
        heartbeat_interval_(heartbeat_interval) {}

  grpc::Status Connect(
      grpc::ServerContext* context,
      grpc::ServerReaderWriter<v1::CoordinatorMessage, v1::WorkerMessage>* stream) override;

 private:
  WorkerPool* pool_;
  store::JobStore* store_;
  TokenCheck token_;
  absl::Duration heartbeat_interval_;
  std::atomic<uint64_t> next_worker_{1};
};

}  // namespace pumatune::server
