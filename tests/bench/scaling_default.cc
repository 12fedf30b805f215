// The default preset's search on W virtual workers at once (scaling_runs.h).
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "server/ga/cmaes/cmaes.h"
#include "server/ga/engine.h"
#include "server/ga/evaluator.h"
#include "server/ga/thread_pool_evaluator.h"
#include "tests/bench/scaling_cost.h"
#include "tests/bench/scaling_runs.h"
#include "tests/bench/search_budget.h"
#include "tests/bench/virtual_cluster.h"

namespace pumatune::bench {
namespace {

// One W's timeline: its workers on both clocks and when it reached each target.
struct Timeline {
  int workers;
  VirtualCluster cpu, steps;
  TargetTimes reached;
};

// A BatchEvaluator that has `budgeted` compute each batch, then releases the batch's simulated
// candidates (the new entries of `log`, in row order) on every timeline at the time its
// previous batch completed (the engine's barrier), and advances it to the batch's makespan.
// Candidates past the budget are not simulated and cost nothing.
class VirtualClusterEvaluator : public ga::BatchEvaluator {
 public:
  VirtualClusterEvaluator(BudgetedEvaluator* budgeted, const std::vector<TaskCost>* log,
                          std::vector<Timeline>* timelines, Trace* trace)
      : budgeted_(budgeted), log_(log), timelines_(timelines), trace_(trace) {}

  absl::Status Evaluate(absl::Span<const double> genomes, int n_genes,
                        absl::Span<ga::Evaluation> out) override {
    const size_t first = log_->size();
    if (absl::Status s = budgeted_->Evaluate(genomes, n_genes, out); !s.ok()) return s;
    for (Timeline& t : *timelines_) {
      const double release_cpu = t.cpu.makespan(), release_steps = t.steps.makespan();
      for (size_t i = first; i < log_->size(); ++i) {
        const TaskCost& c = (*log_)[i];
        const VirtualCluster::Placement p = t.cpu.Submit(release_cpu, c.cpu_s);
        t.steps.Submit(release_steps, c.steps);
        trace_->Task(kDefaultSearch, t.workers, batches_, static_cast<int>(i - first), p.worker,
                     release_cpu, c.cpu_s, p.start, p.completion, c.steps);
      }
    }
    ++batches_;
    return absl::OkStatus();
  }

 private:
  BudgetedEvaluator* budgeted_;
  const std::vector<TaskCost>* log_;
  std::vector<Timeline>* timelines_;
  Trace* trace_;
  int64_t batches_ = 0;
};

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
// the budget in generations, no fitness, time or stall limit.
ga::Options DefaultOptions(const CompiledPreset& objective, int seed, int64_t budget) {
  ga::Options o = objective.options;
  o.seed = static_cast<uint64_t>(seed);
  o.initial_population.clear();
  o.stopping = {};
  const double islands_share = 1.0 / (1.0 + o.polish.budget_fraction);
  const int64_t islands_budget = std::llround(islands_share * static_cast<double>(budget));
  o.stopping.generations = Generations(o, objective.problem.n_genes(), islands_budget);
  o.stopping.stall_generations = std::numeric_limits<int>::max();
  return o;
}

}  // namespace

absl::StatusOr<std::vector<ScalingRow>> RunDefaultScaling(const CompiledPreset& objective,
                                                          const ScalingOptions& options,
                                                          Trace& trace) {
  std::vector<TaskCost> log;
  absl::StatusOr<ga::ThreadPoolEvaluator> simulator =
      ga::ThreadPoolEvaluator::Create(1, TimedMracFitness(objective.mrac, &log));
  if (!simulator.ok()) return simulator.status();
  BudgetedEvaluator budgeted(*std::move(simulator), options.budget);
  std::vector<Timeline> timelines;
  for (const int w : options.workers) {
    timelines.push_back({w, VirtualCluster(w), VirtualCluster(w), TargetTimes(options.targets)});
  }
  VirtualClusterEvaluator evaluator(&budgeted, &log, &timelines, &trace);
  absl::StatusOr<ga::Engine> engine = ga::Engine::Create(
      objective.problem, DefaultOptions(objective, options.seed, options.budget), &evaluator);
  if (!engine.ok()) return engine.status();
  engine->set_cancel([&budgeted] { return budgeted.exhausted(); });
  // A generation completes, on each timeline, when its last batch does: the best it leaves
  // counts from then.
  engine->set_observer([&timelines](const ga::GenerationEvent&, const ga::State& state) {
    for (Timeline& t : timelines) {
      t.reached.Completed(state.best_history.back(), t.cpu.makespan(), t.steps.makespan());
    }
  });
  if (absl::StatusOr<ga::Outcome> outcome = engine->Run(); !outcome.ok()) {
    return outcome.status();
  }
  double cpu_s = 0;
  for (const TaskCost& c : log) cpu_s += c.cpu_s;
  std::vector<ScalingRow> rows;
  for (const Timeline& t : timelines) {
    for (size_t k = 0; k < options.targets.size(); ++k) {
      rows.push_back({kDefaultSearch, t.workers, options.targets[k], options.seed, options.budget,
                      t.reached.cpu_s(k), t.reached.steps(k), budgeted.used(), budgeted.best(),
                      cpu_s});
    }
  }
  return rows;
}

}  // namespace pumatune::bench
