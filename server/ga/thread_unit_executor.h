#pragma once

#include <deque>
#include <thread>
#include <utility>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"
#include "server/ga/unit_executor.h"

namespace pumatune::ga {

// Runs units on `threads` threads of its own, in the order started, so that the batches of
// several islands are out at once: each unit's batch blocks its thread in the evaluator, which
// must then be safe to call from several threads (ThreadPoolEvaluator is). A unit's status is
// collected by Next in the order units finish.
class ThreadUnitExecutor final : public UnitExecutor {
 public:
  explicit ThreadUnitExecutor(int threads);
  ~ThreadUnitExecutor() override;
  ThreadUnitExecutor(const ThreadUnitExecutor&) = delete;
  ThreadUnitExecutor& operator=(const ThreadUnitExecutor&) = delete;

  void Start(int id, Work work) override;
  std::pair<int, absl::Status> Next() override;
  void Drain() override;

 private:
  void Loop();
  bool HasWorkOrStop() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    return stopping_ || !queued_.empty();
  }

  absl::Mutex mu_;
  std::deque<std::pair<int, Work>> queued_ ABSL_GUARDED_BY(mu_);
  std::deque<std::pair<int, absl::Status>> done_ ABSL_GUARDED_BY(mu_);
  int running_ ABSL_GUARDED_BY(mu_) = 0;
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;
  std::vector<std::thread> threads_;
};

}  // namespace pumatune::ga
