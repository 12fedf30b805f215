#include "worker/service/task_pool.h"

#include <cassert>
#include <utility>

namespace pumatune::worker {

TaskPool::TaskPool(int threads) {
  assert(threads >= 1);
  threads_.reserve(threads);
  for (int i = 0; i < threads; ++i) threads_.emplace_back([this] { Loop(); });
}

TaskPool::~TaskPool() {
  {
    absl::MutexLock lock(&mutex_);
    stopping_ = true;
  }
  ready_.SignalAll();
  for (std::thread& thread : threads_) thread.join();
}

void TaskPool::Submit(std::function<void()> job) {
  {
    absl::MutexLock lock(&mutex_);
    jobs_.push_back(std::move(job));
  }
  ready_.Signal();
}

void TaskPool::Loop() {
  while (true) {
    std::function<void()> job;
    {
      absl::MutexLock lock(&mutex_);
      while (!stopping_ && jobs_.empty()) ready_.Wait(&mutex_);
      if (jobs_.empty()) return;  // stopping, and nothing left to run
      job = std::move(jobs_.front());
      jobs_.pop_front();
    }
    job();
  }
}

}  // namespace pumatune::worker
