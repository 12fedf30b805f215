#include "server/ga/thread_pool_evaluator.h"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <exception>
#include <thread>
#include <utility>
#include <vector>

#include "absl/strings/str_format.h"
#include "absl/synchronization/mutex.h"

namespace pumatune::ga {

absl::StatusOr<ThreadPoolEvaluator> ThreadPoolEvaluator::Create(int threads, Fitness fitness) {
  if (threads < 1) {
    return absl::InvalidArgumentError(absl::StrFormat("threads must be >= 1, got %d", threads));
  }
  if (!fitness) return absl::InvalidArgumentError("fitness must be callable, got an empty one");
  return ThreadPoolEvaluator(threads, std::move(fitness));
}

ThreadPoolEvaluator::ThreadPoolEvaluator(int threads, Fitness fitness)
    : threads_(threads), fitness_(std::move(fitness)) {}

absl::Status ThreadPoolEvaluator::Evaluate(absl::Span<const double> genomes, int n_genes,
                                           absl::Span<Evaluation> out) {
  assert(n_genes > 0 && genomes.size() == out.size() * static_cast<size_t>(n_genes));
  const size_t n = out.size();
  std::atomic<size_t> next{0};
  absl::Mutex mu;
  size_t failed_index = n;
  std::string failure;

  auto work = [&] {
    for (size_t i = next++; i < n; i = next++) {
      try {
        out[i] = fitness_(genomes.subspan(i * n_genes, n_genes));
      } catch (const std::exception& e) {
        absl::MutexLock lock(&mu);
        if (i < failed_index) {
          failed_index = i;
          failure = e.what();
        }
      } catch (...) {
        absl::MutexLock lock(&mu);
        if (i < failed_index) {
          failed_index = i;
          failure = "unknown exception";
        }
      }
    }
  };
  const int n_workers = static_cast<int>(std::min<size_t>(threads_, n));
  std::vector<std::thread> workers;
  for (int t = 1; t < n_workers; ++t) workers.emplace_back(work);
  work();
  for (std::thread& w : workers) w.join();

  if (failed_index < n) {
    return absl::InternalError(
        absl::StrFormat("fitness of candidate %d threw: %s", failed_index, failure));
  }
  return absl::OkStatus();
}

}  // namespace pumatune::ga
