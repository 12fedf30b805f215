// Prometheus metrics of a real coordinator and worker (issue 17): scraped over HTTP while and after
// a job runs, checked against the store, and by promtool, the Prometheus project's own linter.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/time/clock.h"
#include "tests/http/http_client.h"
#include "tests/integration/cluster.h"
#include "tests/integration/database.h"
#include "tests/integration/free_port.h"
#include "tests/integration/job_specs.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

// The value of the sample line "series value", or nullopt.
std::optional<double> Sample(const std::string& text, const std::string& series) {
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    double value = 0;
    if (absl::StartsWith(line, absl::StrCat(series, " ")) &&
        absl::SimpleAtod(line.substr(series.size() + 1), &value)) {
      return value;
    }
  }
  return std::nullopt;
}

class MetricsTest : public ClusterTest {
 protected:
  static CoordinatorConfig WithMetrics() {
    CoordinatorConfig config;
    config.extra_args = {"--metrics-listen=127.0.0.1:0"};
    return config;
  }

  // The port of "metrics=HOST:PORT" on the coordinator's listening line.
  int CoordinatorMetricsPort() {
    const std::string out = coordinator().Stdout();
    const size_t at = out.find("metrics=");
    if (at == std::string::npos) return 0;
    const std::string address = out.substr(at + 8, out.find_first_of(" \n", at) - at - 8);
    int port = 0;
    return absl::SimpleAtoi(address.substr(address.rfind(':') + 1), &port) ? port : 0;
  }

  absl::StatusOr<std::string> Scrape(int port) {
    absl::StatusOr<testing_http::HttpResponse> r = testing_http::Get(port, "/metrics");
    if (!r.ok()) return r.status();
    if (r->status != 200) return absl::InternalError(absl::StrCat("HTTP ", r->status));
    return r->body;
  }

  // Scrapes until `series` reads `value` (a state, not a duration: the poll is only its pace).
  absl::StatusOr<std::string> ScrapeUntil(int port, const std::string& series, double value) {
    const absl::Time deadline = absl::Now() + absl::Seconds(30);
    while (true) {
      absl::StatusOr<std::string> text = Scrape(port);
      if (text.ok() && Sample(*text, series) == value) return text;
      if (absl::Now() > deadline) {
        return absl::DeadlineExceededError(absl::StrCat(series, " never read ", value));
      }
      absl::SleepFor(absl::Milliseconds(50));
    }
  }

  // promtool check metrics on `text`: its exit code and what it printed.
  std::pair<int, std::string> Promtool(const std::string& text, const std::string& name) {
    const std::string in = absl::StrCat(dir(), "/", name, ".prom");
    const std::string out = absl::StrCat(dir(), "/", name, ".promtool");
    std::ofstream(in) << text;
    const int status =
        std::system(absl::StrCat("promtool check metrics < ", in, " > ", out, " 2>&1").c_str());
    std::ifstream printed(out);
    std::string lines((std::istreambuf_iterator<char>(printed)), std::istreambuf_iterator<char>());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, lines};
  }
};

TEST_F(MetricsTest, CountersMatchTheStoreAndPromtoolFindsNothingToFix) {
  ASSERT_OK(StartCoordinator(WithMetrics()));
  const int coordinator_port = CoordinatorMetricsPort();
  ASSERT_GT(coordinator_port, 0) << coordinator().Stdout();
  ASSERT_OK_AND_ASSIGN(const int worker_port, FreePort());
  ASSERT_OK(
      StartWorker("", 1, {absl::StrCat("--metrics-listen=127.0.0.1:", worker_port)}).status());
  ASSERT_OK(ScrapeUntil(coordinator_port, "pumatune_workers_connected", 1).status());

  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(BenchmarkJob(/*seed=*/3, /*generations=*/4,
                                                                     /*islands=*/2,
                                                                     /*population=*/10)));
  ASSERT_OK_AND_ASSIGN(const v1::Job end, client.WaitForEnd(job.id(), kJobTimeout));
  ASSERT_EQ(end.state(), v1::JOB_STATE_SUCCEEDED) << end.reason();

  ASSERT_OK_AND_ASSIGN(const std::string coordinator_text,
                       ScrapeUntil(coordinator_port, "pumatune_candidates_pending", 0));
  ASSERT_OK_AND_ASSIGN(const Database db, Database::OpenReadOnly(db_path()));
  ASSERT_OK_AND_ASSIGN(
      const int64_t ok_attempts,
      db.QueryInt("SELECT COUNT(*) FROM evaluation_attempts WHERE outcome = 'OK'"));
  ASSERT_OK_AND_ASSIGN(const int64_t generations,
                       db.QueryInt("SELECT COUNT(DISTINCT generation) FROM generations"));
  ASSERT_GT(ok_attempts, 0);
  EXPECT_EQ(generations, 5);
  EXPECT_EQ(Sample(coordinator_text, "pumatune_evaluations_total{outcome=\"ok\"}"), ok_attempts);
  EXPECT_EQ(Sample(coordinator_text, "pumatune_evaluation_seconds_count"), ok_attempts);
  EXPECT_EQ(Sample(coordinator_text, "pumatune_evaluations_total{outcome=\"rejected\"}"), 0);
  EXPECT_EQ(Sample(coordinator_text, "pumatune_generations_total"), generations);
  EXPECT_EQ(Sample(coordinator_text, "pumatune_generation_commit_seconds_count"), generations);
  EXPECT_EQ(Sample(coordinator_text, "pumatune_jobs_submitted_total"), 1);
  EXPECT_EQ(Sample(coordinator_text, "pumatune_jobs{state=\"succeeded\"}"), 1);
  EXPECT_EQ(Sample(coordinator_text, "pumatune_jobs{state=\"running\"}"), 0);
  EXPECT_EQ(Sample(coordinator_text, "pumatune_workers_connected"), 1);
  EXPECT_EQ(Sample(coordinator_text, "pumatune_store_writable"), 1);
  EXPECT_EQ(Sample(coordinator_text, "pumatune_store_read_errors_total"), 0);
  // No job id or worker name is a label.
  EXPECT_FALSE(absl::StrContains(coordinator_text, "job_id")) << coordinator_text;
  EXPECT_FALSE(absl::StrContains(coordinator_text, "worker-1")) << coordinator_text;

  // The one worker evaluated every result the coordinator used.
  ASSERT_OK_AND_ASSIGN(const std::string worker_text, Scrape(worker_port));
  EXPECT_EQ(Sample(worker_text, "pumatune_worker_evaluations_total{outcome=\"ok\"}"), ok_attempts);
  EXPECT_EQ(Sample(worker_text, "pumatune_worker_evaluations_total{outcome=\"error\"}"), 0);
  EXPECT_EQ(Sample(worker_text, "pumatune_worker_busy_threads"), 0);
  EXPECT_EQ(Sample(worker_text, "pumatune_worker_threads"), 1);
  EXPECT_EQ(Sample(worker_text, "pumatune_worker_connected"), 1);
  EXPECT_EQ(Sample(worker_text, "pumatune_worker_reconnects_total"), 0);

  for (const auto& [name, text] :
       {std::pair{"coordinator", coordinator_text}, std::pair{"worker", worker_text}}) {
    const auto [code, printed] = Promtool(text, name);
    EXPECT_EQ(code, 0) << name << ": " << printed;
    EXPECT_EQ(printed, "") << name << ": promtool's lint: " << printed;
  }
}

TEST_F(MetricsTest, AReconnectedWorkerCountsItsReconnection) {
  ASSERT_OK_AND_ASSIGN(const int client_port, FreePort());
  ASSERT_OK_AND_ASSIGN(const int worker_listen_port, FreePort());
  CoordinatorConfig config;
  config.client_port = client_port;
  config.worker_port = worker_listen_port;
  ASSERT_OK(StartCoordinator(config));
  ASSERT_OK_AND_ASSIGN(const int worker_port, FreePort());
  ASSERT_OK(
      StartWorker("", 1, {absl::StrCat("--metrics-listen=127.0.0.1:", worker_port)}).status());
  ASSERT_OK(ScrapeUntil(worker_port, "pumatune_worker_connected", 1).status());
  KillCoordinator();
  ASSERT_OK(ScrapeUntil(worker_port, "pumatune_worker_connected", 0).status());
  ASSERT_OK(StartCoordinator(config));
  ASSERT_OK_AND_ASSIGN(const std::string text,
                       ScrapeUntil(worker_port, "pumatune_worker_reconnects_total", 1));
  EXPECT_EQ(Sample(text, "pumatune_worker_connected"), 1);
}

TEST_F(MetricsTest, ABadOrTakenMetricsAddressStopsTheStartWithAClearMessage) {
  ASSERT_OK(StartCoordinator(WithMetrics()));
  const int taken = CoordinatorMetricsPort();
  ASSERT_GT(taken, 0);
  struct Case {
    std::string value;
    int exit_code;
    std::string message;
  };
  for (const Case& c :
       {Case{"nonsense", 2, "--metrics-listen: "},
        Case{absl::StrCat("127.0.0.1:", taken), 1,
             absl::StrCat("--metrics-listen: cannot listen on 127.0.0.1:", taken)}}) {
    ASSERT_OK_AND_ASSIGN(
        std::unique_ptr<Process> p,
        StartCoordinatorOn(absl::StrCat(dir(), "/other.db"), {"--metrics-listen=" + c.value}));
    const std::optional<int> status = p->WaitExit(absl::Seconds(30));
    ASSERT_TRUE(status.has_value()) << c.value;
    EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == c.exit_code)
        << c.value << ": " << DescribeWaitStatus(*status);
    EXPECT_TRUE(absl::StrContains(p->Stderr(), c.message)) << p->Stderr();
  }
  // The first coordinator still serves its metrics.
  EXPECT_TRUE(Scrape(taken).ok());
}

}  // namespace
}  // namespace pumatune::integration
