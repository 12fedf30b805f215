// What one simulated evaluation cost bench_scaling, on its two clocks (tests/bench/README.md,
// "bench_scaling"): the record the searches' evaluators append, one per candidate simulated, in
// the order asked.
#pragma once

namespace pumatune::bench {

struct TaskCost {
  double fitness = 0;
  double cpu_s = 0;  // the evaluating thread's CPU time (CLOCK_THREAD_CPUTIME_ID), s
  double steps = 0;  // StepCost of its diagnostics (scaling_cost.h), weighted steps
};

}  // namespace pumatune::bench
