// The default preset's search on W virtual workers, one engine run per W on the VirtualExecutor
// (scaling_runs.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "server/ga/cmaes/cmaes.h"
#include "server/ga/engine.h"
#include "server/ga/evaluator.h"
#include "server/ga/options.h"
#include "server/ga/thread_pool_evaluator.h"
#include "tests/bench/scaling_cost.h"
#include "tests/bench/scaling_runs.h"
#include "tests/bench/search_budget.h"
#include "tests/bench/virtual_executor.h"

namespace pumatune::bench {
namespace {

// As search_runs.cc's Generations, which sizes bench_search's `default` to a budget: the
// generations `budget` buys at the islands' nominal rate (generation 0 evaluates N per island,
// each later one N - elite_count children per GA island and the initial lambda per CMA-ES
// island), so that the schedule spans the budget; the budget stops the run.
int Generations(const ga::Options& o, int n_genes, int64_t budget) {
  int64_t per_generation = 0;
  for (int k = 0; k < o.islands; ++k) {
    per_generation += o.algorithm(k) == ga::Algorithm::kGa
                          ? o.population_size - o.elite_count
                          : ga::cmaes::InitialLambda(o.cmaes, n_genes);
  }
  const int64_t after_initial =
      std::max<int64_t>(0, budget - int64_t{o.islands} * o.population_size);
  return static_cast<int>(
      std::max<int64_t>(1, (after_initial + per_generation - 1) / per_generation));
}

// The preset's options as bench_search's `default` sets them for a budget (search_runs.cc,
// SearchEngine): its own search, seed and polish fraction a; the islands get 1 / (1 + a) of
// the budget in generations, no fitness, time or stall limit. With options.islands > 0, that
// many islands of options.algorithm, migrating as the preset says on a ring.
ga::Options DefaultOptions(const CompiledPreset& objective, const ScalingOptions& options) {
  ga::Options o = objective.options;
  o.seed = static_cast<uint64_t>(options.seed);
  o.initial_population.clear();
  if (options.islands > 0) {
    o.islands = options.islands;
    o.algorithms.assign(static_cast<size_t>(options.islands), options.algorithm);
    o.migration.direction = ga::MigrationDirection::kForward;
  }
  o.stopping = {};
  const double islands_share = 1.0 / (1.0 + o.polish.budget_fraction);
  const int64_t islands_budget = std::llround(islands_share * static_cast<double>(options.budget));
  o.stopping.generations = Generations(o, objective.problem.n_genes(), islands_budget);
  o.stopping.stall_generations = std::numeric_limits<int>::max();
  return o;
}

// One run on W = `workers`: its rows, its stderr line.
absl::Status RunOnWorkers(const CompiledPreset& objective, const ScalingOptions& options,
                          const std::string& search, int workers, EvaluationCache& cache,
                          Trace& trace, std::vector<ScalingRow>& rows) {
  std::vector<TaskCost> log;
  absl::StatusOr<ga::ThreadPoolEvaluator> simulator =
      ga::ThreadPoolEvaluator::Create(1, TimedMracFitness(objective.mrac, &log, &cache));
  if (!simulator.ok()) return simulator.status();
  BudgetedEvaluator budgeted(*std::move(simulator), options.budget);
  VirtualExecutor executor(workers, &budgeted, &log);
  executor.set_on_task(
      [&trace, &search, workers](const TracedTask& task) { trace.Task(search, workers, task); });
  TargetTimes reached(options.targets);
  const int64_t computed = cache.computed();
  {
    absl::StatusOr<ga::Engine> engine = ga::Engine::Create(
        objective.problem, DefaultOptions(objective, options), executor.evaluator());
    if (!engine.ok()) return engine.status();
    engine->set_executor(&executor);
    engine->set_cancel([&budgeted] { return budgeted.exhausted(); });
    // A generation is committed when its last unit lands (Next set now to that unit's
    // completion), or when a polish batch completes: the best it leaves counts from then.
    engine->set_observer([&](const ga::GenerationEvent&, const ga::State& state) {
      reached.Completed(state.best_history.back(), executor.now(VirtualExecutor::Clock::kCpu),
                        executor.now(VirtualExecutor::Clock::kSteps));
    });
    if (absl::StatusOr<ga::Outcome> outcome = engine->Run(); !outcome.ok()) {
      return outcome.status();
    }
  }
  double cpu_s = 0;
  for (const TaskCost& c : log) cpu_s += c.cpu_s;
  for (size_t k = 0; k < options.targets.size(); ++k) {
    rows.push_back({search, workers, options.targets[k], options.seed, options.budget,
                    reached.cpu_s(k), reached.steps(k), budgeted.used(), budgeted.best(), cpu_s});
  }
  std::fprintf(stderr,
               "bench_scaling: %s, W %d: %lld evaluations (%lld computed now, the others "
               "measured by an earlier W), %lld in units drained unfinished; makespan %.6g s, "
               "%.6g steps\n",
               search.c_str(), workers, static_cast<long long>(budgeted.used()),
               static_cast<long long>(cache.computed() - computed),
               static_cast<long long>(executor.wasted_tasks()),
               executor.now(VirtualExecutor::Clock::kCpu),
               executor.now(VirtualExecutor::Clock::kSteps));
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::vector<ScalingRow>> RunDefaultScaling(const CompiledPreset& objective,
                                                          const ScalingOptions& options,
                                                          Trace& trace) {
  const std::string search =
      options.islands > 0
          ? DefaultSearchName(options.islands, options.algorithm == ga::Algorithm::kGa)
          : std::string(kDefaultSearch);
  EvaluationCache cache;  // one per search: every W asks for (nearly) the same genomes
  std::vector<ScalingRow> rows;
  for (const int w : options.workers) {
    if (absl::Status s = RunOnWorkers(objective, options, search, w, cache, trace, rows); !s.ok()) {
      return s;
    }
  }
  return rows;
}

}  // namespace pumatune::bench
