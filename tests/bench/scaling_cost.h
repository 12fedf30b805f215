// What one evaluation costs in bench_scaling, measured two ways: its CPU time, and its solver
// steps as issue 37 counts them from the diagnostics (tests/bench/README.md, "bench_scaling").
#pragma once

#include <vector>

#include "absl/types/span.h"
#include "server/ga/thread_pool_evaluator.h"
#include "worker/problems/tuning_from_proto.h"
#include "worker/sim/tuning.h"

namespace pumatune::bench {

// One simulated evaluation, in the order the searches asked for them.
struct TaskCost {
  double fitness = 0;
  double cpu_s = 0;  // the evaluating thread's CPU time (CLOCK_THREAD_CPUTIME_ID), s
  double steps = 0;  // StepCost of its diagnostics, weighted steps
};

// The steps an evaluation took, Σ_runs w_v · (accepted + rejected), over its scenario × variant
// runs (diagnostics_layout.h, one block per run, k-major), with w_v = 1.8 for a variant that
// carries a payload (its dynamics take the generic RNEA + CRBA: bench_dynamics' ratio to the
// closed form, as issue 37 weighs a payload run) and 1 otherwise. 0 for diagnostics shorter than
// the runs' blocks.
double StepCost(const sim::TuningProblem& problem, absl::Span<const double> diagnostics);

// The fitness of MracFitness(mrac), timed: each call appends its TaskCost to `*log`. For an
// evaluator of one thread (no lock); `mrac` and `log` must outlive it.
ga::ThreadPoolEvaluator::Fitness TimedMracFitness(const problems::Tuning& mrac,
                                                  std::vector<TaskCost>* log);

}  // namespace pumatune::bench
