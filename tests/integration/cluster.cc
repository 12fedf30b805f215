#include "tests/integration/cluster.h"

#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <filesystem>
#include <iostream>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace pumatune::integration {
namespace {

constexpr absl::Duration kStartTimeout = absl::Seconds(30);
// SPEC 7: on SIGTERM the coordinator shuts down within 10 s.
constexpr absl::Duration kStopTimeout = absl::Seconds(10);
constexpr absl::Duration kCliTimeout = absl::Seconds(60);

// The value of `key=` in "listening clients=127.0.0.1:PORT workers=127.0.0.1:PORT db=PATH".
std::string Field(const std::string& line, absl::string_view key) {
  for (absl::string_view word : absl::StrSplit(line, ' ')) {
    if (absl::ConsumePrefix(&word, absl::StrCat(key, "="))) return std::string(word);
  }
  return "";
}

std::string Tail(const std::string& text, size_t lines) {
  size_t start = text.size();
  for (size_t n = 0; start > 0 && n <= lines; --start) {
    if (text[start - 1] == '\n') ++n;
  }
  return text.substr(start);
}

}  // namespace

void ClusterTest::SetUp() {
  const char* base = std::getenv("TMPDIR");
  std::string pattern = absl::StrCat(base ? base : "/tmp", "/pumatune-it-XXXXXX");
  ASSERT_NE(mkdtemp(pattern.data()), nullptr) << pattern;
  dir_ = pattern;
}

void ClusterTest::TearDown() {
  KillAll();
  if (HasFailure()) {
    std::cerr << "logs in " << dir_ << "\n";
    for (const std::unique_ptr<Process>& p : processes_) {
      std::cerr << "--- " << p->name() << ".err (end)\n" << Tail(p->Stderr(), 15);
    }
  } else {
    std::filesystem::remove_all(dir_);
  }
}

std::string ClusterTest::NextLogPath(const std::string& what) {
  return absl::StrCat(dir_, "/", ++children_, "-", what);
}

absl::Status ClusterTest::StartCoordinator(const CoordinatorConfig& config) {
  std::vector<std::string> args = {absl::StrCat("--listen=127.0.0.1:", config.client_port),
                                   absl::StrCat("--worker-listen=127.0.0.1:", config.worker_port),
                                   absl::StrCat("--db=", dir_, "/", config.db)};
  if (!config.token.empty()) args.push_back("--token=" + config.token);
  if (!config.task_deadline.empty()) args.push_back("--task-deadline=" + config.task_deadline);
  if (!config.tls_cert.empty()) {
    args.push_back("--tls-cert=" + config.tls_cert);
    args.push_back("--tls-key=" + config.tls_key);
  }
  if (config.max_running_jobs > 0) {
    args.push_back(absl::StrCat("--max-running-jobs=", config.max_running_jobs));
  }
  args.insert(args.end(), config.extra_args.begin(), config.extra_args.end());
  absl::StatusOr<std::unique_ptr<Process>> process =
      Process::Start(PUMATUNE_COORDINATOR_BINARY, args, NextLogPath("coordinator"));
  if (!process.ok()) return process.status();
  coordinator_ = process->get();
  processes_.push_back(*std::move(process));
  absl::StatusOr<std::string> line = coordinator_->WaitForLine("listening ", kStartTimeout);
  if (!line.ok()) return line.status();
  db_path_ = absl::StrCat(dir_, "/", config.db);
  client_address_ = Field(*line, "clients");
  worker_address_ = Field(*line, "workers");
  if (client_address_.empty() || worker_address_.empty()) {
    return absl::InternalError(absl::StrCat("unexpected listening line: ", *line));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<Process>> ClusterTest::StartCoordinatorOn(
    const std::string& db, const std::vector<std::string>& extra_args) {
  std::vector<std::string> args = {"--listen=127.0.0.1:0", "--worker-listen=127.0.0.1:0",
                                   "--db=" + db};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  return Process::Start(PUMATUNE_COORDINATOR_BINARY, args, NextLogPath("coordinator"));
}

void ClusterTest::KillCoordinator() { coordinator_->Kill(); }

absl::Status ClusterTest::StopCoordinator() {
  coordinator_->Signal(SIGTERM);
  const std::optional<int> status = coordinator_->WaitExit(kStopTimeout);
  if (!status)
    return absl::DeadlineExceededError("the coordinator was still running 10 s after SIGTERM");
  if (*status != 0) {
    return absl::InternalError(
        absl::StrCat("the coordinator ended with ", DescribeWaitStatus(*status)));
  }
  return absl::OkStatus();
}

absl::StatusOr<Process*> ClusterTest::StartWorker(const std::string& token, int threads,
                                                  const std::vector<std::string>& extra_args) {
  std::vector<std::string> args = {"--coordinator=" + worker_address_,
                                   absl::StrCat("--threads=", threads),
                                   absl::StrCat("--name=worker-", children_ + 1)};
  if (!token.empty()) args.push_back("--token=" + token);
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  absl::StatusOr<std::unique_ptr<Process>> process =
      Process::Start(PUMATUNE_WORKER_BINARY, args, NextLogPath("worker"));
  if (!process.ok()) return process.status();
  processes_.push_back(*std::move(process));
  return processes_.back().get();
}

void ClusterTest::KillAll() {
  for (std::unique_ptr<Process>& p : processes_) p->Kill();
}

absl::StatusOr<int64_t> ClusterTest::RunAlone(const v1::JobSpec& spec, int workers,
                                              const std::string& db) {
  CoordinatorConfig config;
  config.db = db;
  if (absl::Status s = StartCoordinator(config); !s.ok()) return s;
  for (int w = 0; w < workers; ++w) {
    if (absl::StatusOr<Process*> worker = StartWorker(); !worker.ok()) return worker.status();
  }
  CoordinatorClient client = Client();
  absl::StatusOr<v1::Job> job = client.Submit(spec);
  if (!job.ok()) return job.status();
  absl::StatusOr<v1::Job> end = client.WaitForEnd(job->id(), kJobTimeout);
  if (!end.ok()) return end.status();
  return job->id();
}

absl::StatusOr<JobResult> ClusterTest::RunUndisturbed(const v1::JobSpec& spec, int workers,
                                                      const std::string& db) {
  absl::StatusOr<int64_t> id = RunAlone(spec, workers, db);
  if (!id.ok()) return id.status();
  CoordinatorClient client = Client();
  absl::StatusOr<JobResult> result = FetchResult(client, *id);
  KillAll();
  return result;
}

CoordinatorClient ClusterTest::Client(const std::string& token) const {
  return CoordinatorClient(client_address_, token);
}

absl::StatusOr<CliRun> ClusterTest::RunCli(std::vector<std::string> args) {
  args.push_back("--addr=" + client_address_);
  absl::StatusOr<std::unique_ptr<Process>> process =
      Process::Start(PUMATUNE_CLI_BINARY, args, NextLogPath("cli"));
  if (!process.ok()) return process.status();
  const std::optional<int> status = (*process)->WaitExit(kCliTimeout);
  if (!status) return absl::DeadlineExceededError(absl::StrCat("pumatune ", args[0], " hung"));
  CliRun run;
  run.exit_code = WIFEXITED(*status) ? WEXITSTATUS(*status) : -1;
  run.out = (*process)->Stdout();
  run.err = (*process)->Stderr();
  return run;
}

}  // namespace pumatune::integration
