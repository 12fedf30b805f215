#include "server/service/worker_pool_service.h"

#include <algorithm>
#include <deque>
#include <thread>

#include "absl/cleanup/cleanup.h"
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/clock.h"
#include "server/service/status.h"

namespace pumatune::server {
namespace {

// WorkerLink over one stream: Send queues, a writer thread writes.
class StreamLink final : public WorkerLink {
 public:
  StreamLink(grpc::ServerContext* context,
             grpc::ServerReaderWriter<v1::CoordinatorMessage, v1::WorkerMessage>* stream)
      : context_(context), stream_(stream), writer_([this] { WriteLoop(); }) {}

  ~StreamLink() override {
    {
      absl::MutexLock lock(&mu_);
      closed_ = true;
    }
    writer_.join();
  }

  bool Send(const v1::CoordinatorMessage& message) override {
    absl::MutexLock lock(&mu_);
    if (closed_ || broken_) return false;
    queue_.push_back(message);
    return true;
  }

  // Cancelling the call ends the reader loop of Connect, which then disconnects the worker.
  void Close() override { context_->TryCancel(); }

 private:
  void WriteLoop() {
    while (true) {
      v1::CoordinatorMessage message;
      {
        absl::MutexLock lock(&mu_);
        mu_.Await(absl::Condition(
            +[](StreamLink* l) { return l->closed_ || !l->queue_.empty(); }, this));
        if (queue_.empty()) return;  // closed and drained
        message = std::move(queue_.front());
        queue_.pop_front();
      }
      if (!stream_->Write(message)) {
        absl::MutexLock lock(&mu_);
        broken_ = true;
        queue_.clear();
      }
    }
  }

  grpc::ServerContext* context_;
  grpc::ServerReaderWriter<v1::CoordinatorMessage, v1::WorkerMessage>* stream_;
  absl::Mutex mu_;
  std::deque<v1::CoordinatorMessage> queue_ ABSL_GUARDED_BY(mu_);
  bool closed_ ABSL_GUARDED_BY(mu_) = false;
  bool broken_ ABSL_GUARDED_BY(mu_) = false;
  std::thread writer_;
};

}  // namespace

void WorkerPoolService::CloseSilentStreams(absl::Time now) {
  absl::MutexLock lock(&mu_);
  for (const auto& [context, opened] : awaiting_hello_) {
    if (opened + limits_.hello_timeout <= now) context->TryCancel();
  }
}

grpc::Status WorkerPoolService::Connect(
    grpc::ServerContext* context,
    grpc::ServerReaderWriter<v1::CoordinatorMessage, v1::WorkerMessage>* stream) {
  std::string issued_to;  // with worker tokens, the name the stream's token belongs to
  if (worker_tokens_.empty()) {
    if (grpc::Status s = token_.Check(*context); !s.ok()) return s;
  } else {
    absl::StatusOr<std::string> name = worker_tokens_.NameOf(*context);
    if (!name.ok()) return ToGrpc(name.status());
    issued_to = *std::move(name);
  }
  {
    absl::MutexLock lock(&mu_);
    if (open_streams_ >= limits_.max_streams) {
      return grpc::Status(
          grpc::StatusCode::RESOURCE_EXHAUSTED,
          absl::StrCat("the coordinator serves at most ", limits_.max_streams, " worker streams"));
    }
    ++open_streams_;
    awaiting_hello_[context] = absl::Now();
  }
  absl::Cleanup closed = [this, context] {
    absl::MutexLock lock(&mu_);
    --open_streams_;
    awaiting_hello_.erase(context);
  };
  v1::WorkerMessage message;
  if (!stream->Read(&message)) return grpc::Status::OK;  // closed, or silent for hello_timeout
  {
    absl::MutexLock lock(&mu_);
    awaiting_hello_.erase(context);
  }
  if (!message.has_hello()) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        "hello: the first message on a stream must be Hello");
  }
  const int threads =
      message.hello().threads() == 0 ? 1 : static_cast<int>(message.hello().threads());
  if (threads > 4096) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "hello.threads: must be at most 4096");
  }
  // The worker's own name (metadata pumatune-worker-name) when it gives one, else its address.
  std::string name = context->peer();
  const auto& metadata = context->client_metadata();
  if (auto it = metadata.find("pumatune-worker-name");
      it != metadata.end() && !it->second.empty()) {
    name = std::string(it->second.data(), std::min<size_t>(it->second.size(), 200));
    if (!issued_to.empty() && name != issued_to) {
      return grpc::Status(grpc::StatusCode::PERMISSION_DENIED,
                          absl::StrCat("pumatune-worker-name '", name,
                                       "': this token is issued to worker '", issued_to, "'"));
    }
  }
  if (!issued_to.empty()) name = issued_to;
  if (absl::Status admitted = pool_->Admit(name, absl::Now()); !admitted.ok()) {
    return grpc::Status(grpc::StatusCode::PERMISSION_DENIED, std::string(admitted.message()));
  }
  {
    absl::MutexLock lock(&mu_);
    if (!connected_names_.insert(name).second) {
      return grpc::Status(grpc::StatusCode::ALREADY_EXISTS,
                          absl::StrCat("a worker named '", name, "' is connected already"));
    }
  }
  absl::Cleanup unnamed = [this, &name] {
    absl::MutexLock lock(&mu_);
    connected_names_.erase(name);
  };
  StreamLink link(context, stream);
  const std::string worker_id = absl::StrCat("w", next_worker_.fetch_add(1), "-", name);
  if (store_ != nullptr) {
    if (absl::Status s =
            store_->workers().RecordWorker(worker_id, context->peer(), threads, absl::Now());
        !s.ok()) {
      return grpc::Status(grpc::StatusCode::UNAVAILABLE, std::string(s.message()));
    }
  }
  v1::CoordinatorMessage welcome;
  welcome.mutable_welcome()->set_worker_id(worker_id);
  welcome.mutable_welcome()->set_heartbeat_interval_s(absl::ToDoubleSeconds(heartbeat_interval_));
  link.Send(welcome);
  pool_->Connect(worker_id, threads, &link, name);
  while (stream->Read(&message)) {
    if (message.has_results()) pool_->OnResults(worker_id, message.results());
  }
  pool_->Disconnect(worker_id);
  return grpc::Status::OK;
}

}  // namespace pumatune::server
