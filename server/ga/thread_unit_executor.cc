#include "server/ga/thread_unit_executor.h"

namespace pumatune::ga {

void ThreadUnitExecutor::Start(int id, Work work) {
  running_.emplace(id, std::thread([this, id, work = std::move(work)] {
                     absl::Status status = work();
                     absl::MutexLock lock(&mu_);
                     done_.emplace_back(id, std::move(status));
                   }));
}

std::pair<int, absl::Status> ThreadUnitExecutor::Next() {
  std::pair<int, absl::Status> unit;
  {
    absl::MutexLock lock(&mu_);
    mu_.Await(absl::Condition(this, &ThreadUnitExecutor::AnyDone));
    unit = std::move(done_.front());
    done_.pop_front();
  }
  auto thread = running_.extract(unit.first);
  thread.mapped().join();  // It has only its return left.
  return unit;
}

void ThreadUnitExecutor::Drain() {
  for (auto& [id, thread] : running_) thread.join();
  running_.clear();
  absl::MutexLock lock(&mu_);
  done_.clear();
}

}  // namespace pumatune::ga
