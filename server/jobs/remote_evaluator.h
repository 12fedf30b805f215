// ga::BatchEvaluator over the coordinator's worker pool: one job's batches go to whichever
// workers are connected, and come back by index.
#pragma once

#include <functional>

#include "pumatune/v1/worker.pb.h"
#include "server/ga/evaluator.h"
#include "server/pool/worker_pool.h"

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

  absl::Status Evaluate(absl::Span<const double> genomes, int n_genes,
                        absl::Span<ga::Evaluation> out) override {
    return pool_->Evaluate(job_id_, problem_, genomes, n_genes, out, cancelled_);
  }

 private:
  WorkerPool* pool_;
  int64_t job_id_;
  v1::ProblemSpec problem_;
  std::function<bool()> cancelled_;
};

}  // namespace pumatune::server
