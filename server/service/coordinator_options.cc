#include "server/service/coordinator_options.h"

#include <fstream>

#include "CLI/CLI.hpp"
#include "absl/status/status.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "worker/flags/flag_or_env.h"
#include "worker/flags/token.h"

namespace pumatune::server {
namespace {

using flags::BadValue;
using flags::Lookup;
using flags::Raw;
using flags::SourceNote;

// The command line's values, as text, each resolved with its variable below.
struct Given {
  std::string listen, worker_listen, db, token, token_file, worker_tokens, tls_cert, tls_key,
      task_deadline, max_running_jobs, max_worker_streams, metrics_listen, http_listen;
};

// A string that must not be empty, from `flag` or `variable`, into `out`.
absl::Status NonEmpty(const CLI::App& app, const std::string& flag, const std::string& value,
                      const char* variable, std::string& out) {
  const std::optional<Raw> raw = Lookup(app, flag, value, variable);
  if (!raw.has_value()) return absl::OkStatus();
  if (raw->value.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(flag, ": must not be empty", SourceNote(*raw)));
  }
  out = raw->value;
  return absl::OkStatus();
}

// An integer in [lo, hi] from `flag` or `variable`, into `out`.
absl::Status IntegerIn(const CLI::App& app, const std::string& flag, const std::string& value,
                       const char* variable, int lo, int hi, int& out) {
  const std::optional<Raw> raw = Lookup(app, flag, value, variable);
  if (!raw.has_value()) return absl::OkStatus();
  int n = 0;
  if (!absl::SimpleAtoi(raw->value, &n) || n < lo || n > hi) {
    return BadValue(flag, *raw, absl::StrCat("must be an integer in [", lo, ", ", hi, "]"));
  }
  out = n;
  return absl::OkStatus();
}

absl::Status Resolve(const CLI::App& app, const Given& given, CoordinatorOptions& o) {
  for (absl::Status s : {
           NonEmpty(app, "--listen", given.listen, "PUMATUNE_LISTEN", o.listen),
           NonEmpty(app, "--worker-listen", given.worker_listen, "PUMATUNE_WORKER_LISTEN",
                    o.worker_listen),
           NonEmpty(app, "--db", given.db, "PUMATUNE_DB", o.db),
       }) {
    if (!s.ok()) return s;
  }

  absl::StatusOr<std::string> token = flags::ResolveToken(app, given.token, given.token_file);
  if (!token.ok()) return token.status();
  o.token = *std::move(token);
  if (std::optional<Raw> raw =
          Lookup(app, "--worker-tokens", given.worker_tokens, "PUMATUNE_WORKER_TOKENS_FILE")) {
    o.worker_tokens = raw->value;  // read and checked when the coordinator starts (auth.h)
  }
  for (absl::Status s : {
           flags::ListenAddress(app, "--metrics-listen", given.metrics_listen,
                                "PUMATUNE_METRICS_LISTEN", o.metrics_listen),
           flags::ListenAddress(app, "--http-listen", given.http_listen, "PUMATUNE_HTTP_LISTEN",
                                o.http_listen),
       }) {
    if (!s.ok()) return s;
  }

  const std::optional<Raw> cert = Lookup(app, "--tls-cert", given.tls_cert, "PUMATUNE_TLS_CERT");
  const std::optional<Raw> key = Lookup(app, "--tls-key", given.tls_key, "PUMATUNE_TLS_KEY");
  if (cert.has_value()) o.tls_cert = cert->value;
  if (key.has_value()) o.tls_key = key->value;
  if (o.tls_cert.empty() != o.tls_key.empty()) {
    const std::optional<Raw>& one = o.tls_cert.empty() ? key : cert;
    return absl::InvalidArgumentError(absl::StrCat(
        o.tls_cert.empty() ? "--tls-key" : "--tls-cert", one.has_value() ? SourceNote(*one) : "",
        " and ", o.tls_cert.empty() ? "--tls-cert" : "--tls-key", ": give both or neither"));
  }

  if (std::optional<Raw> raw =
          Lookup(app, "--task-deadline", given.task_deadline, "PUMATUNE_TASK_DEADLINE")) {
    absl::Duration deadline;
    if (!absl::ParseDuration(raw->value, &deadline)) {
      return BadValue("--task-deadline", *raw, "expected a duration such as 30s, 500ms or 2m");
    }
    if (deadline <= absl::ZeroDuration() || deadline > absl::Hours(24)) {
      return BadValue("--task-deadline", *raw, "must be in (0, 24h]");
    }
    o.task_deadline = deadline;
  }
  for (absl::Status s : {
           IntegerIn(app, "--max-running-jobs", given.max_running_jobs, "PUMATUNE_MAX_RUNNING_JOBS",
                     1, 256, o.max_running_jobs),
           IntegerIn(app, "--max-worker-streams", given.max_worker_streams,
                     "PUMATUNE_MAX_WORKER_STREAMS", 1, 65536, o.max_worker_streams),
       }) {
    if (!s.ok()) return s;
  }
  return absl::OkStatus();
}

}  // namespace

std::optional<int> ParseCoordinatorOptions(int argc, const char* const* argv,
                                           CoordinatorOptions& options, std::ostream& out,
                                           std::ostream& err) {
  CLI::App app(
      "Runs MRAC tuning jobs on connected workers and records them in SQLite. Every flag has an "
      "environment variable; the flag beats it.",
      "pumatune-coordinator");
  app.set_version_flag("--version", PUMATUNE_VERSION);
  // A flag given twice takes its last value, as it did under Abseil's flags.
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  const CoordinatorOptions defaults;
  Given given;
  app.add_option("--listen", given.listen,
                 absl::StrCat("HOST:PORT for clients (Coordinator service) [env PUMATUNE_LISTEN, ",
                              "default ", defaults.listen, "]"))
      ->type_name("HOST:PORT");
  app.add_option("--worker-listen", given.worker_listen,
                 absl::StrCat("HOST:PORT for workers (WorkerPool service) ",
                              "[env PUMATUNE_WORKER_LISTEN, default ", defaults.worker_listen, "]"))
      ->type_name("HOST:PORT");
  app.add_option("--db", given.db,
                 absl::StrCat("SQLite file of the run history [env PUMATUNE_DB, default ",
                              defaults.db, "]"))
      ->type_name("PATH");
  app.add_option("--token", given.token,
                 "Shared token that every call must carry as 'authorization: Bearer TOKEN'; "
                 "empty: none [env PUMATUNE_TOKEN]")
      ->type_name("TOKEN");
  app.add_option("--token-file", given.token_file,
                 "File whose first line is the shared token, kept out of ps "
                 "[env PUMATUNE_TOKEN_FILE]")
      ->type_name("FILE");
  app.add_option("--worker-tokens", given.worker_tokens,
                 "File of per-worker tokens, lines 'NAME TOKEN': a worker stream must carry one, "
                 "and the worker is named as its token says (instead of the shared token) "
                 "[env PUMATUNE_WORKER_TOKENS_FILE]")
      ->type_name("FILE");
  app.add_option("--http-listen", given.http_listen,
                 "HOST:PORT serving the read-only web dashboard (with the --token as the API's); "
                 "empty: off [env PUMATUNE_HTTP_LISTEN]")
      ->type_name("HOST:PORT");
  app.add_option("--metrics-listen", given.metrics_listen,
                 "HOST:PORT serving Prometheus metrics at /metrics; empty: off "
                 "[env PUMATUNE_METRICS_LISTEN]")
      ->type_name("HOST:PORT");
  app.add_option("--tls-cert", given.tls_cert,
                 "PEM certificate chain for TLS, with --tls-key [env PUMATUNE_TLS_CERT]")
      ->type_name("FILE");
  app.add_option("--tls-key", given.tls_key, "PEM private key for TLS [env PUMATUNE_TLS_KEY]")
      ->type_name("FILE");
  app.add_option("--task-deadline", given.task_deadline,
                 absl::StrCat("Time a worker has for a task before it goes to another, e.g. 30s, ",
                              "500ms, 2m; in (0, 24h] [env PUMATUNE_TASK_DEADLINE, default ",
                              absl::FormatDuration(defaults.task_deadline), "]"))
      ->type_name("DURATION");
  app.add_option("--max-running-jobs", given.max_running_jobs,
                 absl::StrCat("Jobs run at once, in [1, 256] [env PUMATUNE_MAX_RUNNING_JOBS, ",
                              "default ", defaults.max_running_jobs, "]"))
      ->type_name("N");
  app.add_option("--max-worker-streams", given.max_worker_streams,
                 absl::StrCat("Worker streams served at once, in [1, 65536] ",
                              "[env PUMATUNE_MAX_WORKER_STREAMS, default ",
                              defaults.max_worker_streams, "]"))
      ->type_name("N");
  if (std::optional<int> exit_code = flags::Parse(app, argc, argv, out, err)) return exit_code;
  if (absl::Status status = Resolve(app, given, options); !status.ok()) {
    err << "pumatune-coordinator: " << status.message() << "\n";
    return flags::kExitUsage;
  }
  return std::nullopt;
}

}  // namespace pumatune::server
