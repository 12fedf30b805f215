// The worker-facing gRPC service (proto/pumatune/v1/worker.proto): a thin adapter between each
// worker's Connect stream and the WorkerPool. The handler thread reads (Hello, Results,
// Heartbeat); a writer thread per stream drains what the pool sends, so the pool never blocks on
// a slow worker.
//
// Streams are bounded: at most `max_streams` at once, one per worker name, and a stream that has
// not sent Hello within `hello_timeout` is closed (CloseSilentStreams, from the coordinator's
// timer), so that streams which never speak cannot hold the server's threads.
#pragma once

#include <atomic>
#include <map>
#include <set>
#include <string>

#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "pumatune/v1/worker.grpc.pb.h"
#include "server/pool/worker_pool.h"
#include "server/service/auth.h"
#include "server/store/job_store.h"

namespace pumatune::server {

struct WorkerStreamLimits {
  int max_streams = 1024;
  absl::Duration hello_timeout = absl::Seconds(5);
};

class WorkerPoolService final : public v1::WorkerPool::Service {
 public:
  // `store`, when not null, records every worker that connects. With `worker_tokens`, a stream
  // must carry one of them instead of `token`, and the worker's name is the one its token was
  // issued to (a different pumatune-worker-name is PERMISSION_DENIED).
  WorkerPoolService(WorkerPool* pool, store::JobStore* store, TokenCheck token,
                    absl::Duration heartbeat_interval, WorkerStreamLimits limits = {},
                    WorkerTokens worker_tokens = {})
      : pool_(pool),
        store_(store),
        token_(std::move(token)),
        worker_tokens_(std::move(worker_tokens)),
        heartbeat_interval_(heartbeat_interval),
        limits_(limits) {}

  // Cancels the streams that opened before now - hello_timeout and have sent no Hello yet.
  void CloseSilentStreams(absl::Time now);

  grpc::Status Connect(
      grpc::ServerContext* context,
      grpc::ServerReaderWriter<v1::CoordinatorMessage, v1::WorkerMessage>* stream) override;

 private:
  WorkerPool* pool_;
  store::JobStore* store_;
  TokenCheck token_;
  const WorkerTokens worker_tokens_;
  absl::Duration heartbeat_interval_;
  const WorkerStreamLimits limits_;
  std::atomic<uint64_t> next_worker_{1};
  absl::Mutex mu_;
  int open_streams_ ABSL_GUARDED_BY(mu_) = 0;
  std::map<grpc::ServerContext*, absl::Time> awaiting_hello_ ABSL_GUARDED_BY(mu_);  // → opened
  std::set<std::string> connected_names_ ABSL_GUARDED_BY(mu_);
};

}  // namespace pumatune::server
