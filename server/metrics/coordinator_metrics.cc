#include "server/metrics/coordinator_metrics.h"

#include <utility>

#include "absl/strings/ascii.h"
#include "prometheus/family.h"
#include "worker/metrics/worker_metrics.h"

namespace pumatune::server {
namespace {

constexpr AttemptOutcome kOutcomes[] = {AttemptOutcome::kOk,           AttemptOutcome::kDeadline,
                                        AttemptOutcome::kDisconnected, AttemptOutcome::kLate,
                                        AttemptOutcome::kError,        AttemptOutcome::kRejected};
constexpr std::pair<v1::JobState, const char*> kStates[] = {{v1::JOB_STATE_QUEUED, "queued"},
                                                            {v1::JOB_STATE_RUNNING, "running"},
                                                            {v1::JOB_STATE_SUCCEEDED, "succeeded"},
                                                            {v1::JOB_STATE_FAILED, "failed"},
                                                            {v1::JOB_STATE_CANCELLED, "cancelled"}};

prometheus::Gauge& Gauge(prometheus::Registry& registry, const char* name, const char* help) {
  return prometheus::BuildGauge().Name(name).Help(help).Register(registry).Add({});
}

// A commit writes a generation's individuals and events in one transaction: 0.1 ms to 10 s.
prometheus::Histogram::BucketBoundaries CommitBuckets() {
  return {0.0001, 0.0002, 0.0005, 0.001, 0.002, 0.005, 0.01, 0.02,
          0.05,   0.1,    0.2,    0.5,   1,     2,     5,    10};
}

// The attempts whose result came back in time: their dispatch-to-result time is known.
bool Answered(AttemptOutcome outcome) {
  return outcome == AttemptOutcome::kOk || outcome == AttemptOutcome::kError ||
         outcome == AttemptOutcome::kRejected;
}

}  // namespace

CoordinatorMetrics::CoordinatorMetrics()
    : evaluation_seconds_(prometheus::BuildHistogram()
                              .Name("pumatune_evaluation_seconds")
                              .Help("Dispatch to result of the worker pool's answered attempts")
                              .Register(registry_)
                              .Add({}, metrics::EvaluationBuckets())),
      generations_(prometheus::BuildCounter()
                       .Name("pumatune_generations_total")
                       .Help("Generations committed to the store, over every job")
                       .Register(registry_)
                       .Add({})),
      commit_seconds_(prometheus::BuildHistogram()
                          .Name("pumatune_generation_commit_seconds")
                          .Help("Time of one generation's commit transaction")
                          .Register(registry_)
                          .Add({}, CommitBuckets())),
      submitted_(prometheus::BuildCounter()
                     .Name("pumatune_jobs_submitted_total")
                     .Help("Jobs stored by Submit; a retried request counts once")
                     .Register(registry_)
                     .Add({})),
      read_errors_(prometheus::BuildCounter()
                       .Name("pumatune_store_read_errors_total")
                       .Help("Scrapes whose job counts the store could not give; pumatune_jobs "
                             "then kept its last values")
                       .Register(registry_)
                       .Add({})),
      workers_(Gauge(registry_, "pumatune_workers_connected", "Worker streams open")),
      pending_(Gauge(registry_, "pumatune_candidates_pending",
                     "Genomes handed to the worker pool and not yet answered")),
      writable_(Gauge(registry_, "pumatune_store_writable",
                      "1 while the SQLite store can write, 0 while it cannot (a full disk)")) {
  prometheus::Family<prometheus::Counter>& attempts =
      prometheus::BuildCounter()
          .Name("pumatune_evaluations_total")
          .Help("Evaluation attempts of the worker pool by outcome")
          .Register(registry_);
  for (AttemptOutcome outcome : kOutcomes) {
    attempts_[static_cast<size_t>(outcome)] =
        &attempts.Add({{"outcome", absl::AsciiStrToLower(AttemptOutcomeName(outcome))}});
  }
  prometheus::Family<prometheus::Gauge>& jobs = prometheus::BuildGauge()
                                                    .Name("pumatune_jobs")
                                                    .Help("Jobs in the store by state")
                                                    .Register(registry_);
  for (const auto& [state, name] : kStates) jobs_[state] = &jobs.Add({{"state", name}});
}

void CoordinatorMetrics::AttemptRecorded(const Attempt& attempt) {
  attempts_[static_cast<size_t>(attempt.outcome)]->Increment();
  if (Answered(attempt.outcome)) {
    evaluation_seconds_.Observe(absl::ToDoubleSeconds(attempt.finished - attempt.started));
  }
}

void CoordinatorMetrics::GenerationCommitted(absl::Duration commit) {
  generations_.Increment();
  commit_seconds_.Observe(absl::ToDoubleSeconds(commit));
}

std::vector<prometheus::MetricFamily> CoordinatorMetrics::Collect() const {
  const CoordinatorGauges gauges = read_ ? read_() : CoordinatorGauges{};
  if (gauges.jobs_by_state) {
    for (const auto& [state, name] : kStates) {
      jobs_[state]->Set(static_cast<double>((*gauges.jobs_by_state)[state]));
    }
  } else {
    read_errors_.Increment();
  }
  workers_.Set(static_cast<double>(gauges.workers_connected));
  pending_.Set(static_cast<double>(gauges.candidates_pending));
  writable_.Set(gauges.store_writable ? 1 : 0);
  return registry_.Collect();
}

}  // namespace pumatune::server
