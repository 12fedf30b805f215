#include "server/service/coordinator_options.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_cat.h"

ABSL_FLAG(std::string, listen, "0.0.0.0:50051",
          "HOST:PORT for clients (Coordinator service); env PUMATUNE_LISTEN");
ABSL_FLAG(std::string, worker_listen, "0.0.0.0:50052",
          "HOST:PORT for workers (WorkerPool service); env PUMATUNE_WORKER_LISTEN");
ABSL_FLAG(std::string, db, "pumatune.db", "SQLite file of the run history; env PUMATUNE_DB");
ABSL_FLAG(std::string, token, "",
          "shared token that every call must carry as 'authorization: Bearer TOKEN'; empty: "
          "none; env PUMATUNE_TOKEN");
ABSL_FLAG(std::string, tls_cert, "", "PEM certificate chain for TLS; env PUMATUNE_TLS_CERT");
ABSL_FLAG(std::string, tls_key, "", "PEM private key for TLS; env PUMATUNE_TLS_KEY");
ABSL_FLAG(absl::Duration, task_deadline, absl::Seconds(30),
          "time a worker has for a task before it goes to another; env PUMATUNE_TASK_DEADLINE");
ABSL_FLAG(int, max_running_jobs, 4, "jobs run at once; env PUMATUNE_MAX_RUNNING_JOBS");
ABSL_FLAG(int, max_worker_streams, 1024,
          "worker streams served at once; env PUMATUNE_MAX_WORKER_STREAMS");
ABSL_FLAG(std::string, token_file, "",
          "file whose first line is the shared token, kept out of ps; env PUMATUNE_TOKEN_FILE");
ABSL_FLAG(std::string, worker_tokens, "",
          "file of per-worker tokens, lines 'NAME TOKEN': a worker stream must carry one, and "
          "the worker is named as its token says (instead of the shared token); env "
          "PUMATUNE_WORKER_TOKENS_FILE");

namespace pumatune::server {
namespace {

// Sets `flag` from the environment variable `name` when it is there: the command line, parsed
// afterwards, overrides it.
template <typename T>
absl::Status FromEnvironment(absl::Flag<T>& flag, const char* name, const char* flag_name) {
  const char* value = std::getenv(name);
  if (value == nullptr) return absl::OkStatus();
  T parsed;
  std::string error;
  if (!absl::ParseFlag(absl::string_view(value), &parsed, &error)) {
    return absl::InvalidArgumentError(absl::StrCat(name, " (--", flag_name, "): ", error));
  }
  absl::SetFlag(&flag, parsed);
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<CoordinatorOptions> ParseCoordinatorOptions(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "pumatune-coordinator: runs MRAC tuning jobs on connected workers and records them in "
      "SQLite.\nUsage: pumatune-coordinator [--listen HOST:PORT] [--worker-listen HOST:PORT] "
      "[--db PATH] [--token TOKEN | --token-file FILE] [--worker-tokens FILE] "
      "[--tls-cert FILE --tls-key FILE]");
  for (absl::Status s :
       {FromEnvironment(FLAGS_listen, "PUMATUNE_LISTEN", "listen"),
        FromEnvironment(FLAGS_worker_listen, "PUMATUNE_WORKER_LISTEN", "worker-listen"),
        FromEnvironment(FLAGS_db, "PUMATUNE_DB", "db"),
        FromEnvironment(FLAGS_token, "PUMATUNE_TOKEN", "token"),
        FromEnvironment(FLAGS_tls_cert, "PUMATUNE_TLS_CERT", "tls-cert"),
        FromEnvironment(FLAGS_tls_key, "PUMATUNE_TLS_KEY", "tls-key"),
        FromEnvironment(FLAGS_task_deadline, "PUMATUNE_TASK_DEADLINE", "task-deadline"),
        FromEnvironment(FLAGS_max_running_jobs, "PUMATUNE_MAX_RUNNING_JOBS", "max-running-jobs"),
        FromEnvironment(FLAGS_max_worker_streams, "PUMATUNE_MAX_WORKER_STREAMS",
                        "max-worker-streams"),
        FromEnvironment(FLAGS_token_file, "PUMATUNE_TOKEN_FILE", "token-file"),
        FromEnvironment(FLAGS_worker_tokens, "PUMATUNE_WORKER_TOKENS_FILE", "worker-tokens")}) {
    if (!s.ok()) return s;
  }
  // Abseil flag names are identifiers; the documented spellings use dashes (--worker-listen).
  std::vector<std::string> args(argv, argv + argc);
  std::vector<char*> rewritten;
  for (std::string& arg : args) {
    if (arg.rfind("--", 0) == 0) {
      const size_t end = std::min(arg.find('='), arg.size());
      std::replace(arg.begin() + 2, arg.begin() + end, '-', '_');
    }
    rewritten.push_back(arg.data());
  }
  absl::ParseCommandLine(static_cast<int>(rewritten.size()), rewritten.data());
  CoordinatorOptions o;
  o.listen = absl::GetFlag(FLAGS_listen);
  o.worker_listen = absl::GetFlag(FLAGS_worker_listen);
  o.db = absl::GetFlag(FLAGS_db);
  o.token = absl::GetFlag(FLAGS_token);
  o.tls_cert = absl::GetFlag(FLAGS_tls_cert);
  o.tls_key = absl::GetFlag(FLAGS_tls_key);
  o.task_deadline = absl::GetFlag(FLAGS_task_deadline);
  o.max_running_jobs = absl::GetFlag(FLAGS_max_running_jobs);
  o.max_worker_streams = absl::GetFlag(FLAGS_max_worker_streams);
  o.worker_tokens = absl::GetFlag(FLAGS_worker_tokens);
  if (const std::string file = absl::GetFlag(FLAGS_token_file); !file.empty()) {
    if (!o.token.empty()) {
      return absl::InvalidArgumentError("--token and --token-file: give one or neither");
    }
    std::ifstream in(file);
    if (!in || !std::getline(in, o.token) || o.token.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("--token-file: cannot read a token from the first line of '", file, "'"));
    }
  }
  if (o.listen.empty()) return absl::InvalidArgumentError("--listen: must not be empty");
  if (o.worker_listen.empty()) {
    return absl::InvalidArgumentError("--worker-listen: must not be empty");
  }
  if (o.db.empty()) return absl::InvalidArgumentError("--db: must not be empty");
  if (o.tls_cert.empty() != o.tls_key.empty()) {
    return absl::InvalidArgumentError("--tls-cert and --tls-key: give both or neither");
  }
  if (o.task_deadline <= absl::ZeroDuration() || o.task_deadline > absl::Hours(24)) {
    return absl::InvalidArgumentError("--task-deadline: must be in (0, 24h]");
  }
  if (o.max_worker_streams < 1 || o.max_worker_streams > 65536) {
    return absl::InvalidArgumentError(
        absl::StrCat("--max-worker-streams: must be in [1, 65536], got ", o.max_worker_streams));
  }
  if (o.max_running_jobs < 1 || o.max_running_jobs > 256) {
    return absl::InvalidArgumentError(
        absl::StrCat("--max-running-jobs: must be in [1, 256], got ", o.max_running_jobs));
  }
  return o;
}

}  // namespace pumatune::server
