#include "server/service/coordinator.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>

#include <fstream>
#include <optional>
#include <sstream>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "worker/process/log.h"

namespace pumatune::server {
namespace {

constexpr int kMaxMessageBytes = 16 << 20;
constexpr absl::Duration kDeadlineCheck = absl::Milliseconds(200);
constexpr absl::Duration kHeartbeat = absl::Seconds(5);
constexpr absl::Duration kServerDrain = absl::Seconds(3);

absl::StatusOr<std::string> ReadFile(const std::string& path, const char* flag) {
  std::ifstream in(path);
  if (!in) return absl::InvalidArgumentError(absl::StrCat(flag, ": cannot read '", path, "'"));
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// Builds and starts a server for `service` on `address`; `port` receives the bound port.
std::unique_ptr<grpc::Server> StartServer(const std::string& address,
                                          std::shared_ptr<grpc::ServerCredentials> credentials,
                                          grpc::Service* service, int* port) {
  grpc::ServerBuilder builder;
  builder.AddListeningPort(address, std::move(credentials), port);
  if (service != nullptr) builder.RegisterService(service);
  builder.SetMaxReceiveMessageSize(kMaxMessageBytes);
  builder.SetMaxSendMessageSize(kMaxMessageBytes);
  return builder.BuildAndStart();
}

// INVALID_ARGUMENT unless `pem` holds a PEM block whose BEGIN line ends with `label` (any of its
// blocks: an EC key file starts with EC PARAMETERS).
absl::Status CheckPem(const std::string& pem, absl::string_view label, const char* flag,
                      const std::string& path) {
  const std::string kBegin = "-----BEGIN ";
  for (size_t begin = pem.find(kBegin); begin != std::string::npos;
       begin = pem.find(kBegin, begin + kBegin.size())) {
    const size_t end = pem.find("-----", begin + kBegin.size());
    if (end == std::string::npos) break;
    if (absl::EndsWith(absl::string_view(pem).substr(begin, end - begin), label)) {
      return absl::OkStatus();
    }
  }
  return absl::InvalidArgumentError(
      absl::StrCat(flag, ": '", path, "' holds no PEM ", absl::AsciiStrToLower(label)));
}

absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> Credentials(const CoordinatorOptions& o) {
  if (o.tls_cert.empty()) return grpc::InsecureServerCredentials();
  absl::StatusOr<std::string> cert = ReadFile(o.tls_cert, "--tls-cert");
  if (!cert.ok()) return cert.status();
  absl::StatusOr<std::string> key = ReadFile(o.tls_key, "--tls-key");
  if (!key.ok()) return key.status();
  if (absl::Status s = CheckPem(*cert, "CERTIFICATE", "--tls-cert", o.tls_cert); !s.ok()) return s;
  if (absl::Status s = CheckPem(*key, "PRIVATE KEY", "--tls-key", o.tls_key); !s.ok()) return s;
  grpc::SslServerCredentialsOptions ssl;
  ssl.pem_key_cert_pairs.push_back({*key, *cert});
  std::shared_ptr<grpc::ServerCredentials> credentials = grpc::SslServerCredentials(ssl);
  // gRPC checks the pair only when a server starts: one on a loopback port tells a bad pair
  // from an address that cannot be bound.
  int port = 0;
  std::unique_ptr<grpc::Server> trial = StartServer("127.0.0.1:0", credentials, nullptr, &port);
  if (!trial || port == 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--tls-key: gRPC refuses the pair of '", o.tls_key, "' and --tls-cert '", o.tls_cert,
        "': the key is not a valid PEM private key, or not the certificate's"));
  }
  trial->Shutdown();
  return credentials;
}

std::string HostOf(const std::string& address) { return address.substr(0, address.rfind(':')); }

void SetServing(grpc::Server* server, bool serving) {
  if (grpc::HealthCheckServiceInterface* health = server->GetHealthCheckService()) {
    health->SetServingStatus(serving);
  }
}

}  // namespace

absl::StatusOr<std::unique_ptr<Coordinator>> Coordinator::Start(const CoordinatorOptions& options) {
  absl::StatusOr<store::DbLock> db_lock = store::DbLock::Acquire(options.db);
  if (!db_lock.ok()) {
    return absl::Status(db_lock.status().code(),
                        absl::StrCat("--db '", options.db, "': ", db_lock.status().message()));
  }
  absl::StatusOr<std::unique_ptr<store::JobStore>> store = store::JobStore::Open(options.db);
  if (!store.ok()) {
    return absl::Status(store.status().code(),
                        absl::StrCat("--db '", options.db, "': ", store.status().message()));
  }
  absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> credentials = Credentials(options);
  if (!credentials.ok()) return credentials.status();
  std::unique_ptr<Coordinator> coordinator(
      new Coordinator(options, *std::move(db_lock), *std::move(store)));
  if (absl::Status s = coordinator->Serve(*std::move(credentials)); !s.ok()) return s;
  return coordinator;
}

Coordinator::Coordinator(const CoordinatorOptions& options, store::DbLock db_lock,
                         std::unique_ptr<store::JobStore> store)
    : options_(options),
      db_lock_(std::move(db_lock)),
      store_(std::move(store)),
      metrics_(std::make_shared<CoordinatorMetrics>()) {
  pool_ = std::make_unique<WorkerPool>(WorkerPoolOptions{
      .task_deadline = options_.task_deadline,
      .tasks_per_thread = 2,
      .on_attempt = [metrics = metrics_.get()](const Attempt& a) { metrics->AttemptRecorded(a); }});
  jobs_ = std::make_unique<JobManager>(
      store_.get(), pool_.get(),
      JobManagerOptions{.max_running_jobs = options_.max_running_jobs, .metrics = metrics_.get()});
  metrics_->set_gauges([this] {
    CoordinatorGauges gauges;
    // A store that cannot be read leaves the job gauges at their last values, and counts.
    absl::StatusOr<std::array<int64_t, 6>> jobs_by_state = store_->CountJobsByState();
    gauges.jobs_by_state = jobs_by_state.ok() ? std::optional(*jobs_by_state) : std::nullopt;
    const PoolStats stats = pool_->Stats();
    gauges.workers_connected = stats.workers_connected;
    gauges.candidates_pending = stats.candidates_pending;
    gauges.store_writable = store_->writable();
    return gauges;
  });
  dashboard_routes_ = std::make_unique<DashboardRoutes>(store_.get(), options_.token);
}

absl::Status Coordinator::Serve(std::shared_ptr<grpc::ServerCredentials> credentials) {
  if (!options_.http_listen.empty()) {
    absl::StatusOr<std::unique_ptr<DashboardServer>> started =
        DashboardServer::Start(options_.http_listen, dashboard_routes_.get());
    if (!started.ok()) return started.status();
    dashboard_ = *std::move(started);
  }
  if (!options_.metrics_listen.empty()) {
    absl::StatusOr<std::unique_ptr<metrics::Endpoint>> started =
        metrics::Endpoint::Start(options_.metrics_listen, metrics_);
    if (!started.ok()) return started.status();
    metrics_endpoint_ = *std::move(started);
  }
  coordinator_service_ =
      std::make_unique<CoordinatorService>(jobs_.get(), TokenCheck(options_.token), options_.db);
  WorkerTokens worker_tokens;
  if (!options_.worker_tokens.empty()) {
    absl::StatusOr<WorkerTokens> loaded = WorkerTokens::Load(options_.worker_tokens);
    if (!loaded.ok()) return loaded.status();
    worker_tokens = *std::move(loaded);
  }
  worker_service_ = std::make_unique<WorkerPoolService>(
      pool_.get(), store_.get(), TokenCheck(options_.token), kHeartbeat,
      WorkerStreamLimits{.max_streams = options_.max_worker_streams}, std::move(worker_tokens));

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  clients_ = StartServer(options_.listen, credentials, coordinator_service_.get(), &client_port_);
  if (!clients_ || client_port_ == 0) {
    return absl::UnavailableError(absl::StrCat("--listen: cannot listen on ", options_.listen));
  }
  workers_ = StartServer(options_.worker_listen, credentials, worker_service_.get(), &worker_port_);
  if (!workers_ || worker_port_ == 0) {
    return absl::UnavailableError(
        absl::StrCat("--worker-listen: cannot listen on ", options_.worker_listen));
  }
  if (absl::Status s = jobs_->Start(); !s.ok()) return s;

  deadlines_ = std::thread([this] { CheckDeadlines(); });
  // Health is NOT_SERVING while the store cannot write (a full disk, a read-only file), and the
  // store is probed until it can. Its own thread: a probe may wait busy_timeout.
  store_->ProbeWrite().IgnoreError();
  const bool writable = store_->writable();
  SetServing(clients_.get(), writable);
  SetServing(workers_.get(), true);
  store_health_ = std::thread([this, writable] { WatchStore(writable); });
  return absl::OkStatus();
}

void Coordinator::CheckDeadlines() {
  while (!stopping_.load()) {
    absl::SleepFor(kDeadlineCheck);
    pool_->CheckDeadlines(absl::Now());
    worker_service_->CloseSilentStreams(absl::Now());
  }
}

void Coordinator::WatchStore(bool writable) {
  while (!stopping_.load()) {
    absl::SleepFor(kDeadlineCheck);
    if (!store_->writable()) store_->ProbeWrite().IgnoreError();
    absl::MutexLock lock(&health_mu_);
    if (store_->writable() != writable && serving_) {
      writable = !writable;
      SetServing(clients_.get(), writable);
      process::Log(writable ? "the database can be written again: SERVING, jobs resume"
                            : "the database cannot be written: NOT_SERVING, jobs wait");
    }
  }
}

std::string Coordinator::ListeningLine() const {
  std::string line = absl::StrCat("listening clients=", HostOf(options_.listen), ":", client_port_,
                                  " workers=", HostOf(options_.worker_listen), ":", worker_port_,
                                  " db=", options_.db);
  if (dashboard_)
    absl::StrAppend(&line, " http=", HostOf(options_.http_listen), ":", dashboard_->port());
  if (metrics_endpoint_) {
    absl::StrAppend(&line, " metrics=", HostOf(options_.metrics_listen), ":",
                    metrics_endpoint_->port());
  }
  return line;
}

void Coordinator::Stop(absl::string_view why) {
  if (stopped_) return;
  stopped_ = true;
  {
    absl::MutexLock lock(&health_mu_);
    serving_ = false;
    if (clients_) SetServing(clients_.get(), false);
  }
  if (workers_) SetServing(workers_.get(), false);
  if (!why.empty()) process::Log(absl::StrCat(why, ", shutting down"));
  jobs_->Shutdown();
  // One deadline for both servers: their open streams are cancelled together.
  const auto drained = std::chrono::system_clock::now() + absl::ToChronoSeconds(kServerDrain);
  std::thread drain_workers([this, drained] {
    if (workers_) workers_->Shutdown(drained);
  });
  if (clients_) clients_->Shutdown(drained);
  drain_workers.join();
  stopping_ = true;
  if (deadlines_.joinable()) deadlines_.join();
  if (store_health_.joinable()) store_health_.join();
}

}  // namespace pumatune::server
