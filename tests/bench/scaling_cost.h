// What one evaluation costs in bench_scaling, measured two ways: its CPU time, and its solver
// steps as issue 37 counts them from the diagnostics (tests/bench/README.md, "bench_scaling").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/types/span.h"
#include "server/ga/evaluator.h"
#include "server/ga/thread_pool_evaluator.h"
#include "tests/bench/task_cost.h"
#include "worker/problems/tuning_from_proto.h"
#include "worker/sim/tuning.h"

namespace pumatune::bench {

// The steps an evaluation took, Σ_runs w_v · (accepted + rejected), over its scenario × variant
// runs (diagnostics_layout.h, one block per run, k-major), with w_v = 1.8 for a variant that
// carries a payload (its dynamics take the generic RNEA + CRBA: bench_dynamics' ratio to the
// closed form, as issue 37 weighs a payload run) and 1 otherwise. 0 for diagnostics shorter than
// the runs' blocks.
double StepCost(const sim::TuningProblem& problem, absl::Span<const double> diagnostics);

// Evaluations by genome (the bytes of its doubles), each with the cost its first computation
// measured: a search's runs over W ask for the same genomes, and the fitness is a pure function
// of the genome, so each is computed for real once and every run is charged what it measured
// then (its CPU time is a measurement; the same genome costs the same on every W's clock).
class EvaluationCache {
 public:
  struct Entry {
    ga::Evaluation evaluation;
    TaskCost cost;
  };
  // nullptr if `genome` was not computed yet.
  const Entry* Find(absl::Span<const double> genome) const;
  void Insert(absl::Span<const double> genome, Entry entry);

  int64_t computed() const { return static_cast<int64_t>(entries_.size()); }

 private:
  static std::string Key(absl::Span<const double> genome);

  absl::flat_hash_map<std::string, Entry> entries_;
};

// The fitness of MracFitness(mrac), timed: each call appends its TaskCost to `*log`. With a
// `cache`, a genome it holds is not computed again: its evaluation and first cost are. For an
// evaluator of one thread at a time (no lock); `mrac`, `log` and `cache` must outlive it.
ga::ThreadPoolEvaluator::Fitness TimedMracFitness(const problems::Tuning& mrac,
                                                  std::vector<TaskCost>* log,
                                                  EvaluationCache* cache = nullptr);

}  // namespace pumatune::bench
