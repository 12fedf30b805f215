#include "server/service/bounded_executor.h"

#include <cassert>
#include <utility>

namespace pumatune::server {

BoundedExecutor::BoundedExecutor(int threads) : max_(threads) {
  assert(threads >= 1);
  threads_.reserve(threads);
  for (int i = 0; i < threads; ++i) threads_.emplace_back([this] { Run(); });
}

BoundedExecutor::~BoundedExecutor() {
  {
    absl::MutexLock lock(&mu_);
    stopping_ = true;
  }
  for (std::thread& thread : threads_) thread.join();
}

bool BoundedExecutor::TrySubmit(absl::AnyInvocable<void() &&> task) {
  absl::MutexLock lock(&mu_);
  if (stopping_ || busy_ >= max_) return false;
  ++busy_;
  pending_.push_back(std::move(task));
  return true;
}

void BoundedExecutor::WaitIdle() {
  absl::MutexLock lock(&mu_);
  mu_.Await(absl::Condition(this, &BoundedExecutor::Idle));
}

void BoundedExecutor::Run() {
  for (;;) {
    {
      absl::AnyInvocable<void() &&> task;
      {
        absl::MutexLock lock(&mu_);
        mu_.Await(absl::Condition(this, &BoundedExecutor::HasTaskOrStops));
        if (pending_.empty()) return;  // stopping, every task accepted has been taken
        task = std::move(pending_.front());
        pending_.pop_front();
      }
      std::move(task)();
    }  // The task and what it holds are released before its thread counts as free.
    absl::MutexLock lock(&mu_);
    --busy_;
  }
}

}  // namespace pumatune::server
