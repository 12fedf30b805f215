// ga::BatchEvaluator over the coordinator's worker pool: one job's batches go to whichever
// workers are connected, and come back by index.
#pragma once

#include <functional>

#include "pumatune/v1/worker.pb.h"
#include "server/ga/evaluator.h"
#include "server/pool/worker_pool.h"
#include "worker/problems/problem_registry.h"

namespace pumatune::server {

class RemoteEvaluator final : public ga::BatchEvaluator {
 public:
  // `pool` must outlive the evaluator; `cancelled` is polled while a batch waits.
  RemoteEvaluator(WorkerPool* pool, int64_t job_id, v1::ProblemSpec problem,
                  std::function<bool()> cancelled)
      : pool_(pool),
        job_id_(job_id),
        problem_(std::move(problem)),
        cancelled_(std::move(cancelled)) {}

  // Each result must have the problem's diagnostics and a fitness of at least kLeastFitness.
  absl::Status Evaluate(absl::Span<const double> genomes, int n_genes,
                        absl::Span<ga::Evaluation> out) override {
    if (check_.diagnostics < 0) {
      absl::StatusOr<int> diagnostics = problems::DiagnosticsSize(problem_);
      if (!diagnostics.ok()) return diagnostics.status();
      check_ = {*diagnostics, problems::kLeastFitness};
    }
    return pool_->Evaluate(job_id_, problem_, genomes, n_genes, out, cancelled_, check_);
  }

 private:
  ResultCheck check_;  // Set on the first batch.
  WorkerPool* pool_;
  int64_t job_id_;
  v1::ProblemSpec problem_;
  std::function<bool()> cancelled_;
};

}  // namespace pumatune::server
