#pragma once

#include <deque>
#include <map>
#include <thread>
#include <utility>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"
#include "server/ga/unit_executor.h"

namespace pumatune::ga {

// Runs each unit on a thread of its own from Start to its end, so that the batches of several
// islands are out at once (an engine has at most one unit per island started): each unit's batch
// blocks its thread in the evaluator, which must then take calls from several threads
// (BatchEvaluator::NewSession). Next returns units in the order they finish.
class ThreadUnitExecutor final : public UnitExecutor {
 public:
  ThreadUnitExecutor() = default;
  ~ThreadUnitExecutor() override { Drain(); }
  ThreadUnitExecutor(const ThreadUnitExecutor&) = delete;
  ThreadUnitExecutor& operator=(const ThreadUnitExecutor&) = delete;

  void Start(int id, Work work) override;
  std::pair<int, absl::Status> Next() override;
  void Drain() override;

 private:
  bool AnyDone() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) { return !done_.empty(); }

  absl::Mutex mu_;
  std::deque<std::pair<int, absl::Status>> done_ ABSL_GUARDED_BY(mu_);
  std::map<int, std::thread> running_;  // By id, until Next or Drain joins it.
};

}  // namespace pumatune::ga
