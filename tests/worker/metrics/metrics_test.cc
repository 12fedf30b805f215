// The worker's metrics and the endpoint both binaries serve them on, scraped over a real socket.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "tests/http/http_client.h"
#include "worker/metrics/endpoint.h"
#include "worker/metrics/worker_metrics.h"

namespace pumatune::metrics {
namespace {

// The value of the sample line that starts with `series` ("name{labels}"), or "" if none.
std::string Sample(const std::string& text, const std::string& series) {
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    if (absl::StartsWith(line, absl::StrCat(series, " "))) {
      return std::string(line.substr(series.size() + 1));
    }
  }
  return "";
}

TEST(WorkerMetrics, CountTasksByOutcomeAndTheBusyThreads) {
  auto metrics = std::make_shared<WorkerMetrics>(3);
  absl::StatusOr<std::unique_ptr<Endpoint>> endpoint = Endpoint::Start("127.0.0.1:0", metrics);
  ASSERT_TRUE(endpoint.ok()) << endpoint.status();
  metrics->Started();
  metrics->Started();
  metrics->Finished(true, absl::Milliseconds(30));
  metrics->Started();
  metrics->Finished(false, absl::Milliseconds(3));
  metrics->DroppedLate();
  metrics->Connected(true);
  metrics->Reconnected();

  absl::StatusOr<testing_http::HttpResponse> scrape =
      testing_http::Get((*endpoint)->port(), "/metrics");
  ASSERT_TRUE(scrape.ok()) << scrape.status();
  EXPECT_EQ(scrape->status, 200);
  const std::string& text = scrape->body;
  EXPECT_EQ(Sample(text, "pumatune_worker_evaluations_total{outcome=\"ok\"}"), "1");
  EXPECT_EQ(Sample(text, "pumatune_worker_evaluations_total{outcome=\"error\"}"), "1");
  EXPECT_EQ(Sample(text, "pumatune_worker_evaluations_total{outcome=\"late\"}"), "1");
  EXPECT_EQ(Sample(text, "pumatune_worker_busy_threads"), "1");  // one still running
  EXPECT_EQ(Sample(text, "pumatune_worker_threads"), "3");
  EXPECT_EQ(Sample(text, "pumatune_worker_connected"), "1");
  EXPECT_EQ(Sample(text, "pumatune_worker_reconnects_total"), "1");
  EXPECT_EQ(Sample(text, "pumatune_worker_evaluation_seconds_count"), "2");
  EXPECT_EQ(Sample(text, "pumatune_worker_evaluation_seconds_bucket{le=\"0.005\"}"), "1");
  EXPECT_EQ(Sample(text, "pumatune_worker_evaluation_seconds_bucket{le=\"0.05\"}"), "2");
  EXPECT_TRUE(absl::StrContains(text, "# TYPE pumatune_worker_evaluations_total counter"));
  EXPECT_TRUE(absl::StrContains(text, "# TYPE pumatune_worker_evaluation_seconds histogram"));
}

TEST(Endpoint, OnlyMetricsIsServed) {
  auto metrics = std::make_shared<WorkerMetrics>(1);
  absl::StatusOr<std::unique_ptr<Endpoint>> endpoint = Endpoint::Start("127.0.0.1:0", metrics);
  ASSERT_TRUE(endpoint.ok()) << endpoint.status();
  absl::StatusOr<testing_http::HttpResponse> other =
      testing_http::Get((*endpoint)->port(), "/jobs");
  ASSERT_TRUE(other.ok()) << other.status();
  EXPECT_EQ(other->status, 404);
}

TEST(Endpoint, ABadAddressOrATakenPortIsAClearError) {
  auto metrics = std::make_shared<WorkerMetrics>(1);
  absl::StatusOr<std::unique_ptr<Endpoint>> bad = Endpoint::Start("localhost", metrics);
  EXPECT_TRUE(absl::IsInvalidArgument(bad.status())) << bad.status();
  EXPECT_TRUE(absl::StrContains(bad.status().message(), "--metrics-listen"));

  absl::StatusOr<std::unique_ptr<Endpoint>> first = Endpoint::Start("127.0.0.1:0", metrics);
  ASSERT_TRUE(first.ok()) << first.status();
  const std::string taken = absl::StrCat("127.0.0.1:", (*first)->port());
  absl::StatusOr<std::unique_ptr<Endpoint>> second = Endpoint::Start(taken, metrics);
  EXPECT_TRUE(absl::IsUnavailable(second.status())) << second.status();
  EXPECT_TRUE(absl::StrContains(second.status().message(),
                                absl::StrCat("--metrics-listen: cannot listen on ", taken)))
      << second.status();
}

}  // namespace
}  // namespace pumatune::metrics
