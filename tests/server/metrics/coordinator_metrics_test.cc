// The coordinator's metrics as Prometheus collects them: counters by bounded labels, histograms of
// answered attempts only, gauges read at the scrape.
#include "server/metrics/coordinator_metrics.h"

#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "prometheus/text_serializer.h"

namespace pumatune::server {
namespace {

// The value of the sample `name` with the label pair (or none), or nullopt.
std::optional<double> Value(const std::vector<prometheus::MetricFamily>& families,
                            const std::string& name, const std::string& label = "",
                            const std::string& value = "") {
  for (const prometheus::MetricFamily& family : families) {
    if (family.name != name) continue;
    for (const prometheus::ClientMetric& m : family.metric) {
      const bool match = label.empty() ? m.label.empty()
                                       : m.label.size() == 1 && m.label[0].name == label &&
                                             m.label[0].value == value;
      if (!match) continue;
      switch (family.type) {
        case prometheus::MetricType::Counter:
          return m.counter.value;
        case prometheus::MetricType::Gauge:
          return m.gauge.value;
        case prometheus::MetricType::Histogram:
          return static_cast<double>(m.histogram.sample_count);
        default:
          return std::nullopt;
      }
    }
  }
  return std::nullopt;
}

Attempt AttemptOf(AttemptOutcome outcome, absl::Duration took) {
  Attempt a;
  a.started = absl::FromUnixSeconds(1000);
  a.finished = a.started + took;
  a.outcome = outcome;
  return a;
}

TEST(CoordinatorMetrics, AttemptsByOutcomeAndTheTimeOfThoseAnswered) {
  CoordinatorMetrics metrics;
  metrics.AttemptRecorded(AttemptOf(AttemptOutcome::kOk, absl::Milliseconds(20)));
  metrics.AttemptRecorded(AttemptOf(AttemptOutcome::kOk, absl::Milliseconds(40)));
  metrics.AttemptRecorded(AttemptOf(AttemptOutcome::kRejected, absl::Milliseconds(1)));
  metrics.AttemptRecorded(AttemptOf(AttemptOutcome::kDeadline, absl::Seconds(30)));
  metrics.AttemptRecorded(AttemptOf(AttemptOutcome::kDisconnected, absl::Seconds(3)));
  const auto families = metrics.Collect();
  EXPECT_EQ(Value(families, "pumatune_evaluations_total", "outcome", "ok"), 2);
  EXPECT_EQ(Value(families, "pumatune_evaluations_total", "outcome", "rejected"), 1);
  EXPECT_EQ(Value(families, "pumatune_evaluations_total", "outcome", "deadline"), 1);
  EXPECT_EQ(Value(families, "pumatune_evaluations_total", "outcome", "disconnected"), 1);
  EXPECT_EQ(Value(families, "pumatune_evaluations_total", "outcome", "late"), 0);
  EXPECT_EQ(Value(families, "pumatune_evaluations_total", "outcome", "error"), 0);
  // A deadline or a broken stream has no result to time.
  EXPECT_EQ(Value(families, "pumatune_evaluation_seconds"), 3);
}

TEST(CoordinatorMetrics, GaugesAreReadAtEachScrape) {
  CoordinatorMetrics metrics;
  EXPECT_EQ(Value(metrics.Collect(), "pumatune_workers_connected"), 0);  // no reader yet
  CoordinatorGauges now;
  (*now.jobs_by_state)[v1::JOB_STATE_RUNNING] = 2;
  (*now.jobs_by_state)[v1::JOB_STATE_SUCCEEDED] = 5;
  now.workers_connected = 3;
  now.candidates_pending = 140;
  now.store_writable = false;
  metrics.set_gauges([&now] { return now; });
  auto families = metrics.Collect();
  EXPECT_EQ(Value(families, "pumatune_jobs", "state", "running"), 2);
  EXPECT_EQ(Value(families, "pumatune_jobs", "state", "succeeded"), 5);
  EXPECT_EQ(Value(families, "pumatune_jobs", "state", "queued"), 0);
  EXPECT_EQ(Value(families, "pumatune_workers_connected"), 3);
  EXPECT_EQ(Value(families, "pumatune_candidates_pending"), 140);
  EXPECT_EQ(Value(families, "pumatune_store_writable"), 0);
  now.workers_connected = 1;
  now.store_writable = true;
  families = metrics.Collect();
  EXPECT_EQ(Value(families, "pumatune_workers_connected"), 1);
  EXPECT_EQ(Value(families, "pumatune_store_writable"), 1);
  EXPECT_EQ(Value(families, "pumatune_store_read_errors_total"), 0);
}

TEST(CoordinatorMetrics, AStoreThatCannotBeReadKeepsTheLastJobCountsAndCounts) {
  CoordinatorMetrics metrics;
  CoordinatorGauges now;
  (*now.jobs_by_state)[v1::JOB_STATE_RUNNING] = 2;
  metrics.set_gauges([&now] { return now; });
  metrics.Collect();
  now.jobs_by_state.reset();
  now.workers_connected = 4;
  auto families = metrics.Collect();
  EXPECT_EQ(Value(families, "pumatune_jobs", "state", "running"), 2);  // not 0
  EXPECT_EQ(Value(families, "pumatune_workers_connected"), 4);
  EXPECT_EQ(Value(families, "pumatune_store_read_errors_total"), 1);
  now.jobs_by_state = std::array<int64_t, 6>{};
  families = metrics.Collect();
  EXPECT_EQ(Value(families, "pumatune_jobs", "state", "running"), 0);
  EXPECT_EQ(Value(families, "pumatune_store_read_errors_total"), 1);
}

TEST(CoordinatorMetrics, CommitsAndSubmissions) {
  CoordinatorMetrics metrics;
  metrics.GenerationCommitted(absl::Microseconds(800));
  metrics.GenerationCommitted(absl::Milliseconds(3));
  metrics.JobSubmitted();
  const auto families = metrics.Collect();
  EXPECT_EQ(Value(families, "pumatune_generations_total"), 2);
  EXPECT_EQ(Value(families, "pumatune_generation_commit_seconds"), 2);
  EXPECT_EQ(Value(families, "pumatune_jobs_submitted_total"), 1);
  // Every family has its help text, and no label names a job or a worker.
  for (const prometheus::MetricFamily& family : families) {
    EXPECT_FALSE(family.help.empty()) << family.name;
    for (const prometheus::ClientMetric& m : family.metric) {
      for (const prometheus::ClientMetric::Label& l : m.label) {
        EXPECT_TRUE(l.name == "outcome" || l.name == "state" || l.name == "le") << l.name;
      }
    }
  }
}

}  // namespace
}  // namespace pumatune::server
