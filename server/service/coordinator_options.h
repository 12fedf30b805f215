// The coordinator's settings, from flags with environment equivalents (a flag beats the
// environment).
#pragma once

#include <iostream>
#include <optional>
#include <string>

#include "absl/time/time.h"

namespace pumatune::server {

struct CoordinatorOptions {
  std::string listen = "0.0.0.0:50051";         // clients (PUMATUNE_LISTEN)
  std::string worker_listen = "0.0.0.0:50052";  // workers (PUMATUNE_WORKER_LISTEN)
  std::string db = "pumatune.db";               // SQLite file (PUMATUNE_DB)
  std::string token;  // shared token (PUMATUNE_TOKEN), or the first line of --token-file
  std::string tls_cert, tls_key;  // PEM files (PUMATUNE_TLS_CERT, PUMATUNE_TLS_KEY)
  absl::Duration task_deadline = absl::Seconds(30);  // PUMATUNE_TASK_DEADLINE
  int max_running_jobs = 4;                          // PUMATUNE_MAX_RUNNING_JOBS
  int max_worker_streams = 1024;                     // PUMATUNE_MAX_WORKER_STREAMS
  std::string worker_tokens;   // per-worker tokens file (PUMATUNE_WORKER_TOKENS_FILE); empty: none
  std::string metrics_listen;  // HOST:PORT of /metrics (PUMATUNE_METRICS_LISTEN); empty: off
  std::string http_listen;     // HOST:PORT of the dashboard (PUMATUNE_HTTP_LISTEN); empty: off
};

// Parses argv (CLI11) and the environment into `options`, whose fields keep their values where
// neither sets them. Returns the exit code when the process should exit now: 0 after --help or
// --version (printed on `out`), 2 for a bad flag or value, with a message naming the flag (and
// the variable, when the value came from it) on `err`.
std::optional<int> ParseCoordinatorOptions(int argc, const char* const* argv,
                                           CoordinatorOptions& options,
                                           std::ostream& out = std::cout,
                                           std::ostream& err = std::cerr);

}  // namespace pumatune::server
