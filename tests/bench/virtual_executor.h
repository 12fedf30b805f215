// The engine's units (server/ga/unit_executor.h) on W virtual workers (virtual_cluster.h):
// bench_scaling's model of a tuning job's islands on W real workers (tests/bench/README.md,
// "bench_scaling"). The engine is created with evaluator() and set_executor(this).
//
// Start(id, work) runs the unit's work at once, in the caller's thread: its batch goes through
// evaluator() to the simulator, which computes every candidate for real and appends one
// TaskCost per candidate it simulated (in row order; a candidate past a budget it does not
// simulate costs nothing and is no task). The unit's tasks are released at the executor's now
// on the W workers of each clock (FIFO, virtual_cluster.h); the unit completes at its last
// task's completion (at its release if it has none). Next() returns the started unit whose
// completion on the deciding clock is smallest (ties by the lower id) and sets now to it.
//
// One clock decides (the steps clock unless told otherwise: a function of the genomes alone,
// so the schedule, and with it the budget's cut, repeats bit for bit); the other follows the
// same dispatch: a unit is released on it at the latest completion of the units Next has
// returned so far, so its times are those of the same order of work on that clock's costs.
// An Evaluate call outside a unit (the engine's polish) is a barrier: released at now, and now
// moves to its last task's completion on both clocks. Drain() forgets the started units: their
// tasks keep their workers until they complete (a worker finishes what it holds), now stays,
// and their evaluations were spent for nothing (wasted_tasks()).
//
// The engine's results do not depend on the order its units finish in (engine.h), so one run
// on one W gives the makespans that W real workers would see. Not thread-safe.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/types/span.h"
#include "server/ga/evaluator.h"
#include "server/ga/unit_executor.h"
#include "tests/bench/scaling_timeline.h"
#include "tests/bench/task_cost.h"
#include "tests/bench/virtual_cluster.h"

namespace pumatune::bench {

class VirtualExecutor final : public ga::UnitExecutor {
 public:
  enum class Clock { kCpu = 0, kSteps = 1 };
  using TaskFn = std::function<void(const TracedTask&)>;

  // `workers` >= 1; `simulator` computes the candidates and appends their costs to `*log`; both
  // must outlive the executor.
  VirtualExecutor(int workers, ga::BatchEvaluator* simulator, const std::vector<TaskCost>* log,
                  Clock decides = Clock::kSteps);
  VirtualExecutor(const VirtualExecutor&) = delete;
  VirtualExecutor& operator=(const VirtualExecutor&) = delete;

  // The evaluator the engine must be created with.
  ga::BatchEvaluator* evaluator() { return &evaluator_; }
  // Called for every task as it is released (--trace).
  void set_on_task(TaskFn on_task) { on_task_ = std::move(on_task); }

  void Start(int id, Work work) override;
  std::pair<int, absl::Status> Next() override;
  void Drain() override;

  int workers() const { return clusters_[0].workers(); }
  Clock decides() const { return decides_; }
  // The virtual now on `clock` (s on the CPU clock, weighted steps on the steps clock): the
  // completion of the last unit Next returned or of the last barrier.
  double now(Clock clock) const { return now_[Index(clock)]; }
  int64_t tasks() const { return clusters_[0].tasks(); }  // released so far
  int64_t drained_units() const { return drained_units_; }
  int64_t wasted_tasks() const { return wasted_tasks_; }  // of the drained units

 private:
  // Forwards to the simulator and releases what it simulated.
  class CostEvaluator final : public ga::BatchEvaluator {
   public:
    explicit CostEvaluator(VirtualExecutor* executor) : executor_(executor) {}
    absl::Status Evaluate(absl::Span<const double> genomes, int n_genes,
                          absl::Span<ga::Evaluation> out) override;
    absl::Status Verify(absl::Span<const int> which, absl::Span<ga::Evaluation> out) override;

   private:
    VirtualExecutor* executor_;
  };

  struct Started {
    absl::Status status;
    std::array<double, 2> completion{};  // per clock
    int64_t tasks = 0;
  };

  static size_t Index(Clock clock) { return static_cast<size_t>(clock); }
  // Releases the costs of log_ from `first` on both clocks at now; returns each clock's latest
  // completion (now if there are none) and the number of tasks.
  std::pair<std::array<double, 2>, int64_t> Release(size_t first);

  ga::BatchEvaluator* simulator_;
  const std::vector<TaskCost>* log_;
  Clock decides_;
  CostEvaluator evaluator_{this};
  TaskFn on_task_;
  std::array<VirtualCluster, 2> clusters_;  // per clock
  std::array<double, 2> now_{};             // per clock
  std::map<int, Started> started_;          // not yet returned by Next, by id
  Started* running_ = nullptr;              // the unit whose work is running, in Start
  int running_id_ = -1;
  int64_t batches_ = 0;
  int64_t drained_units_ = 0, wasted_tasks_ = 0;
};

}  // namespace pumatune::bench
