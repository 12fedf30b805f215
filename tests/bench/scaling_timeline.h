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

// One task's place in one schedule, on both clocks: the virtual worker it ran on, when it was
// released, what it cost, when it started and completed (s on the CPU clock, weighted steps on
// the steps clock).
struct TracedTask {
  int64_t batch = 0;  // the search's batches in the order released
  int unit = 0;       // the engine's unit id (-1: a polish batch), or the archipelago's island
  int task = 0;       // within the batch
  struct Clock {
    int worker = 0;
    double release = 0, cost = 0, start = 0, completion = 0;
  };
  Clock cpu, steps;
};

// --trace: one tab-separated line per task and schedule, after a header line:
//   search workers batch unit task worker_s release_s cost_s start_s completion_s
//   worker_steps release_steps cost_steps start_steps completion_steps
// (TracedTask's fields; `_s` on the CPU clock, `_steps` on the steps clock). A null file writes
// nothing.
class Trace {
 public:
  explicit Trace(std::FILE* file);

  void Task(const std::string& search, int workers, const TracedTask& task);

 private:
  std::FILE* file_;
};

}  // namespace pumatune::bench
