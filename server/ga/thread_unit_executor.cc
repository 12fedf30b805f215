#include "server/ga/thread_unit_executor.h"

namespace pumatune::ga {

ThreadUnitExecutor::ThreadUnitExecutor(int threads) {
  for (int t = 0; t < threads; ++t) threads_.emplace_back([this] { Loop(); });
}

ThreadUnitExecutor::~ThreadUnitExecutor() {
  {
    absl::MutexLock lock(&mu_);
    stopping_ = true;
    queued_.clear();
  }
  for (std::thread& t : threads_) t.join();
}

void ThreadUnitExecutor::Start(int id, Work work) {
  absl::MutexLock lock(&mu_);
  queued_.emplace_back(id, std::move(work));
}

std::pair<int, absl::Status> ThreadUnitExecutor::Next() {
  absl::MutexLock lock(&mu_);
  mu_.Await(absl::Condition(
      +[](std::deque<std::pair<int, absl::Status>>* done) { return !done->empty(); }, &done_));
  std::pair<int, absl::Status> unit = std::move(done_.front());
  done_.pop_front();
  return unit;
}

void ThreadUnitExecutor::Drain() {
  absl::MutexLock lock(&mu_);
  queued_.clear();
  mu_.Await(absl::Condition(
      +[](int* running) { return *running == 0; }, &running_));
  done_.clear();
}

void ThreadUnitExecutor::Loop() {
  while (true) {
    std::pair<int, Work> unit;
    {
      absl::MutexLock lock(&mu_);
      mu_.Await(absl::Condition(this, &ThreadUnitExecutor::HasWorkOrStop));
      if (stopping_) return;
      unit = std::move(queued_.front());
      queued_.pop_front();
      ++running_;
    }
    absl::Status status = unit.second();
    absl::MutexLock lock(&mu_);
    --running_;
    done_.emplace_back(unit.first, std::move(status));
  }
}

}  // namespace pumatune::ga
