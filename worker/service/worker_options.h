// The worker's command line: each flag with its environment equivalent; a flag beats the
// environment.
#pragma once

#include <optional>
#include <string>

namespace pumatune::worker {

struct WorkerOptions {
  std::string coordinator = "127.0.0.1:50052";  // --coordinator, PUMATUNE_COORDINATOR
  int threads = 1;                              // --threads, PUMATUNE_THREADS; default one per core
  std::string token;           // --token, PUMATUNE_TOKEN, or the first line of --token-file,
                               // PUMATUNE_TOKEN_FILE (not both); empty: none
  std::string health_listen;   // --health-listen, PUMATUNE_HEALTH_LISTEN; empty: no health server
  std::string metrics_listen;  // --metrics-listen, PUMATUNE_METRICS_LISTEN; empty: no metrics
  std::string name;            // --name, PUMATUNE_WORKER_NAME; default hostname:pid
  std::string tls_ca_pem;      // contents of --tls-ca, PUMATUNE_TLS_CA; empty: insecure channel
};

inline constexpr int kMaxThreads = 1024;

// Parses argv and the environment into `options`. Returns the exit code when the process should
// exit now: 0 after --help or --version, 2 for a bad flag or value, with a message naming the flag
// (and the variable, when the value came from it) on stderr.
std::optional<int> ParseWorkerOptions(int argc, char** argv, WorkerOptions& options);

}  // namespace pumatune::worker
