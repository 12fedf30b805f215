#include "worker/service/worker_client.h"

#include <cstdint>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"
#include "grpcpp/support/channel_arguments.h"
#include "worker/process/log.h"
#include "worker/service/backoff.h"

namespace pumatune::worker {

using process::Log;
namespace {

// The channel's own reconnection follows the same schedule as ours, so that a coordinator that
// comes back is found within about 5 s.
constexpr int kMinReconnectMs = 100, kMaxReconnectMs = 5000;
// Room for a ProblemSpec with a long custom trajectory (SPEC 7 Limits bound it upstream).
constexpr int kMaxReceiveBytes = 16 << 20;

// FNV-1a: the backoff's jitter seed from the worker's name.
uint64_t Fnv1a(const std::string& text) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

std::shared_ptr<grpc::Channel> Dial(const WorkerOptions& options) {
  std::shared_ptr<grpc::ChannelCredentials> credentials;
  if (options.tls_ca_pem.empty()) {
    credentials = grpc::InsecureChannelCredentials();
  } else {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = options.tls_ca_pem;
    credentials = grpc::SslCredentials(ssl);
  }
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, kMinReconnectMs);
  args.SetInt(GRPC_ARG_MIN_RECONNECT_BACKOFF_MS, kMinReconnectMs);
  args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, kMaxReconnectMs);
  args.SetMaxReceiveMessageSize(kMaxReceiveBytes);
  return grpc::CreateCustomChannel(options.coordinator, credentials, args);
}

}  // namespace

WorkerClient::WorkerClient(const WorkerOptions& options, std::function<void(bool)> on_connected,
                           metrics::WorkerMetrics& metrics)
    : options_(options),
      on_connected_(std::move(on_connected)),
      metrics_(metrics),
      stub_(v1::WorkerPool::NewStub(Dial(options))),
      pool_(options.threads) {}

WorkerClient::~WorkerClient() = default;

void WorkerClient::Run() {
  Backoff backoff(Fnv1a(options_.name));
  grpc::StatusCode last_failure = grpc::StatusCode::OK;
  bool welcomed_before = false;
  while (true) {
    Session session(*stub_, options_, pool_, metrics_);
    {
      absl::MutexLock lock(&mutex_);
      if (stop_requests_ > 0) return;
      session_ = &session;
    }
    const SessionEnd end = session.Run([&](const v1::Welcome& welcome) {
      Log(absl::StrFormat("connected to %s as '%s' with %d threads", options_.coordinator,
                          welcome.worker_id(), pool_.threads()));
      if (welcomed_before) metrics_.Reconnected();
      welcomed_before = true;
      metrics_.Connected(true);
      on_connected_(true);
    });
    {
      absl::MutexLock lock(&mutex_);
      session_ = nullptr;
    }
    if (end.welcomed) {
      metrics_.Connected(false);
      on_connected_(false);
      backoff.Reset();
      Log(absl::StrCat("stream ended: ", end.status.error_code(), " ", end.status.error_message()));
    } else if (end.status.error_code() != last_failure) {
      // One line per kind of failure, not one per attempt.
      Log(absl::StrCat("cannot connect to ", options_.coordinator, ": ", end.status.error_code(),
                       " ", end.status.error_message(), "; retrying"));
    }
    last_failure = end.welcomed ? grpc::StatusCode::OK : end.status.error_code();
    const absl::Time until = absl::Now() + absl::Seconds(backoff.Next());
    absl::MutexLock lock(&mutex_);
    while (stop_requests_ == 0) {
      if (stopped_.WaitWithDeadline(&mutex_, until)) break;  // timed out: reconnect
    }
    if (stop_requests_ > 0) return;
  }
}

void WorkerClient::Stop() {
  absl::MutexLock lock(&mutex_);
  ++stop_requests_;
  if (session_ != nullptr) {
    if (stop_requests_ == 1) {
      session_->Drain();
    } else {
      session_->Cancel();
    }
  }
  stopped_.SignalAll();
}

}  // namespace pumatune::worker
