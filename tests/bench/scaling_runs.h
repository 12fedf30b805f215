// bench_scaling's two searches on virtual clocks, each evaluation computed for real in process
// on this thread (tests/bench/README.md, "bench_scaling"):
// - the project's default preset (ga::Engine, a deterministic dataflow of units, one island's
//   generation each), one run per W on the VirtualExecutor (virtual_executor.h): each unit's
//   batch released on W virtual workers (virtual_cluster.h) when the engine starts it, the
//   steps clock deciding which unit completes first; optionally on K islands (--islands);
// - pagmo2's archipelago of W cmaes-14 islands with ring migration, one run per W, each island
//   on its own virtual worker, evolved one generation at a time, always the island whose steps
//   clock is smallest (ties by index).
// Both are cut at the same budget of evaluations as bench_search's runs (search_budget.h). Each
// search's runs share one EvaluationCache (scaling_cost.h): a genome is computed for real once,
// and every run is charged the cost that computation measured.
#pragma once

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "server/ga/options.h"
#include "tests/bench/preset_run.h"
#include "tests/bench/scaling_results.h"
#include "tests/bench/scaling_timeline.h"

namespace pumatune::bench {

struct ScalingOptions {
  std::vector<int> workers;     // each >= 1
  std::vector<double> targets;  // fitness values
  int64_t budget = 20000;       // evaluations, over all islands
  int seed = 1;
  // The default search's islands: 0 for the preset's own (kDefaultSearch); else K islands of
  // `algorithm` (the preset's CMA-ES island, or GA islands of its population), the preset's
  // migration on a ring (DefaultSearchName).
  int islands = 0;
  ga::Algorithm algorithm = ga::Algorithm::kCmaes;
};

// The default preset's search as bench_search runs `default` at this budget and seed (or on
// options.islands islands): one row per (W, target), W in the order given, targets in the
// order given.
absl::StatusOr<std::vector<ScalingRow>> RunDefaultScaling(const CompiledPreset& objective,
                                                          const ScalingOptions& options,
                                                          Trace& trace);

// pagmo's archipelago on the same objective, budget and seed: the same rows.
absl::StatusOr<std::vector<ScalingRow>> RunPagmoScaling(const CompiledPreset& objective,
                                                        const ScalingOptions& options,
                                                        Trace& trace);

}  // namespace pumatune::bench
