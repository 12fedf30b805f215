#pragma once

#include <functional>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "server/ga/evaluator.h"

namespace pumatune::ga {

// In-process BatchEvaluator (pagmo's thread_bfe): each batch is shared by `threads` workers
// that take candidates in index order and write results by index. The fitness function is
// called concurrently and must be thread-safe. An exception from it fails the batch with
// InternalError naming the lowest failing candidate. Not a task pool (worker::TaskPool,
// server::BoundedExecutor): its threads live for one batch and share it by index.
class ThreadPoolEvaluator : public BatchEvaluator {
 public:
  using Fitness = std::function<Evaluation(absl::Span<const double> genome)>;

  // threads >= 1.
  static absl::StatusOr<ThreadPoolEvaluator> Create(int threads, Fitness fitness);

  absl::Status Evaluate(absl::Span<const double> genomes, int n_genes,
                        absl::Span<Evaluation> out) override;

 private:
  ThreadPoolEvaluator(int threads, Fitness fitness);

  int threads_;
  Fitness fitness_;
};

}  // namespace pumatune::ga
