// What the coordinator tells Prometheus (`pumatune-coordinator --metrics-listen`), named as the
// Prometheus naming guide asks (base units, `_total` on counters) and with bounded labels only
// (never a job id or a worker name):
//   pumatune_evaluations_total{outcome}  attempts of the worker pool by outcome: ok, deadline,
//       disconnected, late, error, rejected (server/pool/attempt.h)
//   pumatune_evaluation_seconds          histogram, dispatch to result of the attempts answered
//                                        in time (ok, error, rejected)
//   pumatune_generations_total           generations committed to the store, every job's
//   pumatune_generation_commit_seconds   histogram, one generation's commit transaction
//   pumatune_jobs_submitted_total        jobs stored by Submit (a retried request counts once)
//   pumatune_jobs{state}                 jobs in the store by state: queued, running, succeeded,
//                                        failed, cancelled
//   pumatune_workers_connected           worker streams open
//   pumatune_candidates_pending          genomes handed to the pool and not yet answered
//   pumatune_store_writable              1 while the store can write, 0 while it cannot
//   pumatune_store_read_errors_total     scrapes whose job counts the store could not give (the
//                                        pumatune_jobs gauges then keep their last values)
// The gauges mirror state held elsewhere, read at every scrape (set_gauges).
// Thread-safe: counters and histograms are atomic; Collect runs on the scraper's thread.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "absl/time/time.h"
#include "prometheus/collectable.h"
#include "prometheus/counter.h"
#include "prometheus/gauge.h"
#include "prometheus/histogram.h"
#include "prometheus/registry.h"
#include "pumatune/v1/job.pb.h"
#include "server/pool/attempt.h"

namespace pumatune::server {

// The state the gauges show, read at each scrape.
struct CoordinatorGauges {
  // By v1::JobState number, [0] unused; unset: the store could not be read.
  std::optional<std::array<int64_t, 6>> jobs_by_state = std::array<int64_t, 6>{};
  int64_t workers_connected = 0;
  int64_t candidates_pending = 0;
  bool store_writable = true;
};

class CoordinatorMetrics : public prometheus::Collectable {
 public:
  CoordinatorMetrics();

  // What the gauges read at each scrape; until it is set they read 0. Set it before serving.
  void set_gauges(std::function<CoordinatorGauges()> read) { read_ = std::move(read); }

  void AttemptRecorded(const Attempt& attempt);
  void GenerationCommitted(absl::Duration commit);
  void JobSubmitted() { submitted_.Increment(); }

  std::vector<prometheus::MetricFamily> Collect() const override;

 private:
  std::function<CoordinatorGauges()> read_;
  prometheus::Registry registry_;
  std::array<prometheus::Counter*, 6> attempts_{};  // by AttemptOutcome
  prometheus::Histogram& evaluation_seconds_;
  prometheus::Counter& generations_;
  prometheus::Histogram& commit_seconds_;
  prometheus::Counter& submitted_;
  prometheus::Counter& read_errors_;
  std::array<prometheus::Gauge*, 6> jobs_{};  // by v1::JobState; [0] unused
  prometheus::Gauge &workers_, &pending_, &writable_;
};

}  // namespace pumatune::server
