// A fixed set of threads running queued jobs in order of submission: the worker's evaluation
// capacity, announced to the coordinator as Hello.threads. Its own pool because it queues (the
// coordinator bounds what a worker holds) where server::BoundedExecutor refuses.
#pragma once

#include <deque>
#include <functional>
#include <thread>
#include <vector>

#include "absl/synchronization/mutex.h"

namespace pumatune::worker {

class TaskPool {
 public:
  explicit TaskPool(int threads);
  // Runs every job already submitted, then joins the threads.
  ~TaskPool();
  TaskPool(const TaskPool&) = delete;
  TaskPool& operator=(const TaskPool&) = delete;

  void Submit(std::function<void()> job);
  int threads() const { return static_cast<int>(threads_.size()); }

 private:
  void Loop();

  absl::Mutex mutex_;
  absl::CondVar ready_;
  std::deque<std::function<void()>> jobs_ ABSL_GUARDED_BY(mutex_);
  bool stopping_ ABSL_GUARDED_BY(mutex_) = false;
  std::vector<std::thread> threads_;
};

}  // namespace pumatune::worker
