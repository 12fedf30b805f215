// What a worker tells Prometheus (`pumatune-worker --metrics-listen`), named as the Prometheus
// naming guide asks (base units, `_total` on counters) and with bounded labels only:
//   pumatune_worker_evaluations_total{outcome="ok"|"error"|"late"}  tasks evaluated, failed, or
//       dropped unevaluated because their deadline had passed
//   pumatune_worker_evaluation_seconds  histogram of one evaluation's time on its thread
//   pumatune_worker_busy_threads        threads evaluating now
//   pumatune_worker_threads             threads announced to the coordinator
//   pumatune_worker_connected           1 while a coordinator has welcomed the stream
//   pumatune_worker_reconnects_total    streams a coordinator welcomed after the first
// Thread-safe: every update is an atomic operation of prometheus-cpp's.
#pragma once

#include <memory>
#include <vector>

#include "absl/time/time.h"
#include "prometheus/collectable.h"
#include "prometheus/counter.h"
#include "prometheus/gauge.h"
#include "prometheus/histogram.h"
#include "prometheus/registry.h"

namespace pumatune::metrics {

class WorkerMetrics : public prometheus::Collectable {
 public:
  explicit WorkerMetrics(int threads);

  void Started() { busy_.Increment(); }
  // A task finished on its thread after `took`: evaluated (ok), or with an error.
  void Finished(bool ok, absl::Duration took);
  // A task dropped unevaluated: its deadline had passed when a thread took it.
  void DroppedLate() { late_.Increment(); }
  void Connected(bool connected) { connected_.Set(connected ? 1 : 0); }
  void Reconnected() { reconnects_.Increment(); }

  std::vector<prometheus::MetricFamily> Collect() const override { return registry_.Collect(); }

 private:
  prometheus::Registry registry_;
  prometheus::Counter &ok_, &error_, &late_, &reconnects_;
  prometheus::Histogram& evaluation_seconds_;
  prometheus::Gauge &busy_, &threads_, &connected_;
};

// Bucket bounds (s) for the time of one evaluation: 1 ms to 100 s, about three per decade (an
// MRAC evaluation takes 10 ms to seconds, a benchmark function microseconds).
prometheus::Histogram::BucketBoundaries EvaluationBuckets();

}  // namespace pumatune::metrics
