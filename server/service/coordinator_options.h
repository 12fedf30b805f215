// The coordinator's settings, from flags with environment equivalents (a flag beats the
// environment).
#pragma once

#include <string>

#include "absl/status/statusor.h"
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
  std::string worker_tokens;  // per-worker tokens file (PUMATUNE_WORKER_TOKENS_FILE); empty: none
};

// Parses argv (Abseil flags); INVALID_ARGUMENT naming the flag for a bad value.
absl::StatusOr<CoordinatorOptions> ParseCoordinatorOptions(int argc, char** argv);

}  // namespace pumatune::server
