// A fixed set of threads for work that must not run on a gRPC thread (TraceGenome's simulation),
// which also bounds how much of it runs at once: a task offered while every thread has one is
// refused rather than queued, so that a flood of calls neither starves the jobs nor piles up
// work. No gRPC here. Its own pool because it refuses where worker::TaskPool queues and
// ga::ThreadPoolEvaluator joins one batch.
//
// Thread safety: TrySubmit and WaitIdle may be called from any thread, but not once the
// destructor has begun. The destructor waits for every task accepted to finish, then joins the
// threads.
#pragma once

#include <deque>
#include <thread>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/functional/any_invocable.h"
#include "absl/synchronization/mutex.h"

namespace pumatune::server {

class BoundedExecutor {
 public:
  // `threads` >= 1: at most that many tasks at once.
  explicit BoundedExecutor(int threads);
  ~BoundedExecutor();

  BoundedExecutor(const BoundedExecutor&) = delete;
  BoundedExecutor& operator=(const BoundedExecutor&) = delete;

  // Runs `task` on an idle thread and returns true; returns false, dropping `task` unrun, when
  // every thread has a task.
  bool TrySubmit(absl::AnyInvocable<void() &&> task);

  // Blocks until no task accepted is left unfinished.
  void WaitIdle();

  int max() const { return max_; }

 private:
  void Run();
  bool HasTaskOrStops() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    return !pending_.empty() || stopping_;
  }
  bool Idle() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) { return busy_ == 0; }

  const int max_;
  absl::Mutex mu_;
  // Tasks accepted and not finished (taken by a thread or pending), at most max_: a task accepted
  // always finds a thread free.
  int busy_ ABSL_GUARDED_BY(mu_) = 0;
  std::deque<absl::AnyInvocable<void() &&>> pending_ ABSL_GUARDED_BY(mu_);  // not yet taken
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;
  std::vector<std::thread> threads_;
};

}  // namespace pumatune::server
