#include "worker/service/worker_options.h"

#include <unistd.h>

#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "CLI/CLI.hpp"
#include "absl/status/status.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "worker/flags/flag_or_env.h"
#include "worker/flags/token.h"

namespace pumatune::worker {
namespace {

using flags::BadValue;
using flags::IsHostPort;
using flags::IsPrintableToken;
using flags::ListenAddress;
using flags::Lookup;
using flags::Raw;
using flags::SourceNote;

std::string DefaultName() {
  char host[256] = {};
  if (gethostname(host, sizeof(host) - 1) != 0) host[0] = '\0';
  return absl::StrCat(host[0] ? host : "worker", ":", getpid());
}

absl::Status Resolve(const CLI::App& app, const WorkerOptions& flags, const std::string& threads,
                     const std::string& token_file, const std::string& tls_ca,
                     WorkerOptions& options) {
  if (auto raw = Lookup(app, "--coordinator", flags.coordinator, "PUMATUNE_COORDINATOR")) {
    // A gRPC target URI ("dns:///host:port", "unix:/path") is passed through as it is.
    const bool uri = raw->value.find('/') != std::string::npos;
    if (!uri && !IsHostPort(raw->value, 1)) {
      return BadValue("--coordinator", *raw, "expected HOST:PORT with a port in [1, 65535]");
    }
    options.coordinator = raw->value;
  }
  const unsigned cores = std::thread::hardware_concurrency();
  options.threads = cores == 0 ? 1 : static_cast<int>(std::min<unsigned>(cores, kMaxThreads));
  if (auto raw = Lookup(app, "--threads", threads, "PUMATUNE_THREADS")) {
    int n = 0;
    if (!absl::SimpleAtoi(raw->value, &n) || n < 1 || n > kMaxThreads) {
      return BadValue("--threads", *raw,
                      absl::StrCat("expected an integer in [1, ", kMaxThreads, "]"));
    }
    options.threads = n;
  }
  absl::StatusOr<std::string> token = flags::ResolveToken(app, flags.token, token_file);
  if (!token.ok()) return token.status();
  options.token = *std::move(token);
  for (absl::Status s : {
           ListenAddress(app, "--health-listen", flags.health_listen, "PUMATUNE_HEALTH_LISTEN",
                         options.health_listen),
           ListenAddress(app, "--metrics-listen", flags.metrics_listen, "PUMATUNE_METRICS_LISTEN",
                         options.metrics_listen),
       }) {
    if (!s.ok()) return s;
  }
  options.name = DefaultName();
  if (auto raw = Lookup(app, "--name", flags.name, "PUMATUNE_WORKER_NAME")) {
    if (raw->value.empty() || !IsPrintableToken(raw->value)) {
      return BadValue("--name", *raw, "expected non-empty printable ASCII without spaces");
    }
    options.name = raw->value;
  }
  if (auto raw = Lookup(app, "--tls-ca", tls_ca, "PUMATUNE_TLS_CA"); raw && !raw->value.empty()) {
    std::ifstream in(raw->value);
    std::stringstream pem;
    pem << in.rdbuf();
    if (!in || pem.str().empty()) {
      return BadValue("--tls-ca", *raw, "expected a readable PEM file of root certificates");
    }
    options.tls_ca_pem = pem.str();
  }
  return absl::OkStatus();
}

}  // namespace

std::optional<int> ParseWorkerOptions(int argc, char** argv, WorkerOptions& options) {
  CLI::App app(
      "Evaluates candidates for a pumatune coordinator: dials its WorkerPool, announces "
      "its threads, evaluates the batches it receives and returns their results.",
      "pumatune-worker");
  app.set_version_flag("--version", PUMATUNE_VERSION);
  WorkerOptions flags;
  std::string threads, token_file, tls_ca;
  app.add_option("--coordinator", flags.coordinator,
                 "HOST:PORT of the coordinator's worker service [env PUMATUNE_COORDINATOR, "
                 "default 127.0.0.1:50052]");
  app.add_option("--threads", threads,
                 "Evaluations at once [env PUMATUNE_THREADS, default one per core]");
  app.add_option("--token", flags.token,
                 "Shared token, sent as 'authorization: Bearer TOKEN' [env PUMATUNE_TOKEN]");
  app.add_option("--token-file", token_file,
                 "File whose first line is the shared token (a Docker secret), kept out of ps; "
                 "not with --token [env PUMATUNE_TOKEN_FILE]");
  app.add_option("--health-listen", flags.health_listen,
                 "HOST:PORT for gRPC health checking, SERVING while connected; empty: off "
                 "[env PUMATUNE_HEALTH_LISTEN]");
  app.add_option("--metrics-listen", flags.metrics_listen,
                 "HOST:PORT serving Prometheus metrics at /metrics; empty: off "
                 "[env PUMATUNE_METRICS_LISTEN]");
  app.add_option("--name", flags.name,
                 "This worker's name in logs and in the coordinator's [env PUMATUNE_WORKER_NAME, "
                 "default hostname:pid]");
  app.add_option("--tls-ca", tls_ca,
                 "PEM root certificates: dial with TLS [env PUMATUNE_TLS_CA; default insecure]");
  if (std::optional<int> exit_code = pumatune::flags::Parse(app, argc, argv)) {
    return exit_code;
  }
  if (absl::Status status = Resolve(app, flags, threads, token_file, tls_ca, options);
      !status.ok()) {
    std::cerr << "pumatune-worker: " << status.message() << "\n";
    return pumatune::flags::kExitUsage;
  }
  return std::nullopt;
}

}  // namespace pumatune::worker
