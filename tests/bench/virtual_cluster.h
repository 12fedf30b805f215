// W virtual workers on a virtual clock (s): bench_scaling's model of W real workers taking
// candidates as a search releases them. A task released at time r with cost c goes, in release
// order (FIFO), to the worker that is free earliest (ties by the lower index, worker w free at
// f_w); it starts at s = max(r, f_w) and completes at s + c, when that worker is free again.
// The makespan is the latest completion. No preemption and no dispatch cost: the time is what
// the tasks' costs alone impose on W workers (tests/bench/README.md, "bench_scaling").
#pragma once

#include <cstdint>
#include <functional>
#include <queue>
#include <utility>
#include <vector>

namespace pumatune::bench {

class VirtualCluster {
 public:
  // workers >= 1, each free at time 0.
  explicit VirtualCluster(int workers);

  struct Placement {
    int worker = 0;
    double start = 0;       // s
    double completion = 0;  // s
  };
  // Releases a task at `release` (s, not before the previous task's release) with `cost`
  // (s, >= 0); returns where and when it runs.
  Placement Submit(double release, double cost);

  int workers() const { return workers_; }
  // The latest completion so far; 0 before the first task.
  double makespan() const { return makespan_; }
  int64_t tasks() const { return tasks_; }

 private:
  int workers_;
  // (free at, worker), the earliest first, ties by the lower index.
  std::priority_queue<std::pair<double, int>, std::vector<std::pair<double, int>>, std::greater<>>
      free_;
  double last_release_ = 0;
  double makespan_ = 0;
  int64_t tasks_ = 0;
};

}  // namespace pumatune::bench
