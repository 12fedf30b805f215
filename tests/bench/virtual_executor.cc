#include "tests/bench/virtual_executor.h"

#include <algorithm>
#include <cassert>
#include <iterator>

namespace pumatune::bench {

VirtualExecutor::VirtualExecutor(int workers, ga::BatchEvaluator* simulator,
                                 const std::vector<TaskCost>* log, Clock decides)
    : simulator_(simulator),
      log_(log),
      decides_(decides),
      clusters_{VirtualCluster(workers), VirtualCluster(workers)} {}

absl::Status VirtualExecutor::CostEvaluator::Evaluate(absl::Span<const double> genomes, int n_genes,
                                                      absl::Span<ga::Evaluation> out) {
  VirtualExecutor& x = *executor_;
  const size_t first = x.log_->size();
  if (absl::Status s = x.simulator_->Evaluate(genomes, n_genes, out); !s.ok()) return s;
  const auto [completion, tasks] = x.Release(first);
  if (x.running_ != nullptr) {
    // A unit's batches (the engine makes one) are all released at its start.
    for (size_t c = 0; c < 2; ++c) {
      x.running_->completion[c] = std::max(x.running_->completion[c], completion[c]);
    }
    x.running_->tasks += tasks;
  } else {
    x.now_ = completion;  // a barrier: the engine waits for it
  }
  return absl::OkStatus();
}

absl::Status VirtualExecutor::CostEvaluator::Verify(absl::Span<const int> which,
                                                    absl::Span<ga::Evaluation> out) {
  return executor_->simulator_->Verify(which, out);
}

std::pair<std::array<double, 2>, int64_t> VirtualExecutor::Release(size_t first) {
  std::array<double, 2> completion = now_;
  const int64_t batch = batches_++;
  for (size_t i = first; i < log_->size(); ++i) {
    const TaskCost& cost = (*log_)[i];
    TracedTask traced;
    traced.batch = batch;
    traced.unit = running_ != nullptr ? running_id_ : -1;
    traced.task = static_cast<int>(i - first);
    for (size_t c = 0; c < 2; ++c) {
      const double task_cost = c == Index(Clock::kCpu) ? cost.cpu_s : cost.steps;
      const VirtualCluster::Placement p = clusters_[c].Submit(now_[c], task_cost);
      completion[c] = std::max(completion[c], p.completion);
      (c == Index(Clock::kCpu) ? traced.cpu : traced.steps) = {p.worker, now_[c], task_cost,
                                                               p.start, p.completion};
    }
    if (on_task_) on_task_(traced);
  }
  return {completion, static_cast<int64_t>(log_->size() - first)};
}

void VirtualExecutor::Start(int id, Work work) {
  assert(running_ == nullptr && !started_.contains(id));
  Started& unit = started_[id];
  unit.completion = now_;
  running_ = &unit;
  running_id_ = id;
  unit.status = work();
  running_ = nullptr;
  running_id_ = -1;
}

std::pair<int, absl::Status> VirtualExecutor::Next() {
  assert(!started_.empty());
  const size_t d = Index(decides_);
  // The smallest completion on the deciding clock; the map's order breaks ties by id.
  auto next = started_.begin();
  for (auto it = std::next(started_.begin()); it != started_.end(); ++it) {
    if (it->second.completion[d] < next->second.completion[d]) next = it;
  }
  // On the deciding clock that is the unit's completion (no started unit completes before it);
  // on the other, the latest completion returned so far.
  for (size_t c = 0; c < 2; ++c) now_[c] = std::max(now_[c], next->second.completion[c]);
  std::pair<int, absl::Status> done{next->first, std::move(next->second.status)};
  started_.erase(next);
  return done;
}

void VirtualExecutor::Drain() {
  for (const auto& [id, unit] : started_) wasted_tasks_ += unit.tasks;
  drained_units_ += static_cast<int64_t>(started_.size());
  started_.clear();
}

}  // namespace pumatune::bench
