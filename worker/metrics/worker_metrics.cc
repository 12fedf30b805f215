#include "worker/metrics/worker_metrics.h"

#include "prometheus/family.h"

namespace pumatune::metrics {
namespace {

prometheus::Counter& Evaluations(prometheus::Registry& registry, const char* outcome) {
  return prometheus::BuildCounter()
      .Name("pumatune_worker_evaluations_total")
      .Help(
          "Tasks this worker evaluated (ok), failed to evaluate (error), or dropped because "
          "their deadline had passed (late)")
      .Register(registry)
      .Add({{"outcome", outcome}});
}

prometheus::Gauge& Gauge(prometheus::Registry& registry, const char* name, const char* help) {
  return prometheus::BuildGauge().Name(name).Help(help).Register(registry).Add({});
}

}  // namespace

prometheus::Histogram::BucketBoundaries EvaluationBuckets() {
  return {0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100};
}

WorkerMetrics::WorkerMetrics(int threads)
    : ok_(Evaluations(registry_, "ok")),
      error_(Evaluations(registry_, "error")),
      late_(Evaluations(registry_, "late")),
      reconnects_(prometheus::BuildCounter()
                      .Name("pumatune_worker_reconnects_total")
                      .Help("Streams a coordinator welcomed after the first")
                      .Register(registry_)
                      .Add({})),
      evaluation_seconds_(prometheus::BuildHistogram()
                              .Name("pumatune_worker_evaluation_seconds")
                              .Help("Time of one task's evaluation on its thread")
                              .Register(registry_)
                              .Add({}, EvaluationBuckets())),
      busy_(Gauge(registry_, "pumatune_worker_busy_threads", "Threads evaluating a task now")),
      threads_(Gauge(registry_, "pumatune_worker_threads",
                     "Threads this worker evaluates on, as announced to the coordinator")),
      connected_(Gauge(registry_, "pumatune_worker_connected",
                       "1 while a coordinator has welcomed this worker's stream, else 0")) {
  threads_.Set(threads);
}

void WorkerMetrics::Finished(bool ok, absl::Duration took) {
  busy_.Decrement();
  (ok ? ok_ : error_).Increment();
  evaluation_seconds_.Observe(absl::ToDoubleSeconds(took));
}

}  // namespace pumatune::metrics
