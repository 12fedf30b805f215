// What a bench_scaling run records on its virtual clocks: when the best so far first reached
// each target, and, optionally, every task's place in the schedule (--trace).
#pragma once

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace pumatune::bench {

// The earliest virtual time, on the CPU clock (s) and on the steps clock (weighted steps), at
// which a generation whose best fitness is <= each target completed.
class TargetTimes {
 public:
  explicit TargetTimes(std::vector<double> targets);

  // A generation whose lowest fitness is `best` completed at `cpu_s` and `steps`. Completions
  // may come in any order (the archipelago's islands): each target keeps the earliest.
  void Completed(double best, double cpu_s, double steps);

  const std::vector<double>& targets() const { return targets_; }
  const std::optional<double>& cpu_s(size_t k) const { return cpu_s_[k]; }
  const std::optional<double>& steps(size_t k) const { return steps_[k]; }

 private:
  std::vector<double> targets_;
  std::vector<std::optional<double>> cpu_s_, steps_;
};

// --trace: one tab-separated line per task and schedule, after a header line:
//   search workers batch task worker release_s cost_s start_s completion_s cost_steps
// `batch` numbers the search's batches (the default's generations, the archipelago's island
// generations, in the order run), `task` the tasks within it, `worker` the virtual worker.
// Times are on the CPU clock. A null file writes nothing.
class Trace {
 public:
  explicit Trace(std::FILE* file);

  void Task(const std::string& search, int workers, int64_t batch, int task, int worker,
            double release_s, double cost_s, double start_s, double completion_s,
            double cost_steps);

 private:
  std::FILE* file_;
};

}  // namespace pumatune::bench
