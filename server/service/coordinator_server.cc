#include "server/service/coordinator_server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "server/dashboard/dashboard_server.h"
#include "server/dashboard/routes.h"
#include "server/jobs/job_manager.h"
#include "server/metrics/coordinator_metrics.h"
#include "server/pool/worker_pool.h"
#include "server/service/coordinator_service.h"
#include "server/service/worker_pool_service.h"
#include "server/store/db_lock.h"
#include "server/store/job_store.h"
#include "worker/metrics/endpoint.h"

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

absl::Status RunCoordinator(const CoordinatorOptions& options) {
  // Taken before the store opens (and migrates) the file, released after it closes.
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

  const auto metrics = std::make_shared<CoordinatorMetrics>();
  WorkerPool pool({.task_deadline = options.task_deadline,
                   .tasks_per_thread = 2,
                   .on_attempt = [&metrics](const Attempt& a) { metrics->AttemptRecorded(a); }});
  JobManager jobs(store->get(), &pool,
                  {.max_running_jobs = options.max_running_jobs, .metrics = metrics.get()});
  metrics->set_gauges([&pool, &store] {
    CoordinatorGauges gauges;
    // A store that cannot be read leaves the job gauges at their last values, and counts.
    absl::StatusOr<std::array<int64_t, 6>> jobs_by_state = store->get()->CountJobsByState();
    gauges.jobs_by_state = jobs_by_state.ok() ? std::optional(*jobs_by_state) : std::nullopt;
    const PoolStats stats = pool.Stats();
    gauges.workers_connected = stats.workers_connected;
    gauges.candidates_pending = stats.candidates_pending;
    gauges.store_writable = store->get()->writable();
    return gauges;
  });
  DashboardRoutes dashboard_routes(store->get(), options.token);
  std::unique_ptr<DashboardServer> dashboard;
  if (!options.http_listen.empty()) {
    absl::StatusOr<std::unique_ptr<DashboardServer>> started =
        DashboardServer::Start(options.http_listen, &dashboard_routes);
    if (!started.ok()) return started.status();
    dashboard = *std::move(started);
  }
  std::unique_ptr<metrics::Endpoint> metrics_endpoint;
  if (!options.metrics_listen.empty()) {
    absl::StatusOr<std::unique_ptr<metrics::Endpoint>> started =
        metrics::Endpoint::Start(options.metrics_listen, metrics);
    if (!started.ok()) return started.status();
    metrics_endpoint = *std::move(started);
  }
  CoordinatorService coordinator_service(&jobs, TokenCheck(options.token), options.db);
  WorkerTokens worker_tokens;
  if (!options.worker_tokens.empty()) {
    absl::StatusOr<WorkerTokens> loaded = WorkerTokens::Load(options.worker_tokens);
    if (!loaded.ok()) return loaded.status();
    worker_tokens = *std::move(loaded);
  }
  WorkerPoolService worker_service(&pool, store->get(), TokenCheck(options.token), kHeartbeat,
                                   {.max_streams = options.max_worker_streams},
                                   std::move(worker_tokens));

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  int client_port = 0, worker_port = 0;
  std::unique_ptr<grpc::Server> clients =
      StartServer(options.listen, *credentials, &coordinator_service, &client_port);
  if (!clients || client_port == 0) {
    return absl::UnavailableError(absl::StrCat("--listen: cannot listen on ", options.listen));
  }
  std::unique_ptr<grpc::Server> workers =
      StartServer(options.worker_listen, *credentials, &worker_service, &worker_port);
  if (!workers || worker_port == 0) {
    clients->Shutdown();
    return absl::UnavailableError(
        absl::StrCat("--worker-listen: cannot listen on ", options.worker_listen));
  }
  if (absl::Status s = jobs.Start(); !s.ok()) {
    clients->Shutdown();
    workers->Shutdown();
    return s;
  }

  std::atomic<bool> stopping{false};
  std::thread deadlines([&] {
    while (!stopping.load()) {
      absl::SleepFor(kDeadlineCheck);
      pool.CheckDeadlines(absl::Now());
      worker_service.CloseSilentStreams(absl::Now());
    }
  });
  // Health is NOT_SERVING while the store cannot write (a full disk, a read-only file), and the
  // store is probed until it can. Its own thread: a probe may wait busy_timeout.
  absl::Mutex health_mu;
  bool serving = true;  // Cleared at SIGTERM, after which the store's health sets nothing.
  store->get()->ProbeWrite().IgnoreError();
  const bool initially_writable = store->get()->writable();
  SetServing(clients.get(), initially_writable);
  SetServing(workers.get(), true);
  std::thread store_health([&] {
    bool writable = initially_writable;  // what health says
    while (!stopping.load()) {
      absl::SleepFor(kDeadlineCheck);
      if (!store->get()->writable()) store->get()->ProbeWrite().IgnoreError();
      absl::MutexLock lock(&health_mu);
      if (store->get()->writable() != writable && serving) {
        writable = !writable;
        SetServing(clients.get(), writable);
        std::fprintf(stderr, "pumatune-coordinator: %s\n",
                     writable ? "the database can be written again: SERVING, jobs resume"
                              : "the database cannot be written: NOT_SERVING, jobs wait");
      }
    }
  });
  std::printf("listening clients=%s:%d workers=%s:%d db=%s", HostOf(options.listen).c_str(),
              client_port, HostOf(options.worker_listen).c_str(), worker_port, options.db.c_str());
  if (dashboard) std::printf(" http=%s:%d", HostOf(options.http_listen).c_str(), dashboard->port());
  if (metrics_endpoint) {
    std::printf(" metrics=%s:%d", HostOf(options.metrics_listen).c_str(), metrics_endpoint->port());
  }
  std::printf("\n");
  std::fflush(stdout);

  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGHUP);
  int signal = 0;
  // SIGHUP (a closed terminal, a reload by habit) does not stop the jobs: it is logged.
  while (sigwait(&signals, &signal) == 0 && signal == SIGHUP) {
    std::fprintf(stderr, "pumatune-coordinator: SIGHUP ignored, still serving (SIGTERM stops)\n");
  }
  std::fprintf(stderr, "pumatune-coordinator: signal %d, shutting down\n", signal);
  {
    absl::MutexLock lock(&health_mu);
    serving = false;
    SetServing(clients.get(), false);
  }
  SetServing(workers.get(), false);
  jobs.Shutdown();
  // One deadline for both servers: their open streams are cancelled together.
  const auto drained = std::chrono::system_clock::now() + absl::ToChronoSeconds(kServerDrain);
  std::thread drain_workers([&] { workers->Shutdown(drained); });
  clients->Shutdown(drained);
  drain_workers.join();
  stopping = true;
  deadlines.join();
  store_health.join();
  return absl::OkStatus();
}

}  // namespace pumatune::server
