// pagmo2's archipelago of cmaes-14 islands on W virtual workers, one run per W (scaling_runs.h).
// Which island evolves next is decided on the steps clock; both clocks' times are reported.
#include <cstdint>
#include <deque>
#include <exception>
#include <limits>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/archipelago.hpp>
#include <pagmo/rng.hpp>
#include <pagmo/topologies/ring.hpp>
#include <pagmo/topology.hpp>
#include <pagmo/types.hpp>
#include <utility>

#include "absl/strings/str_cat.h"
#include "server/ga/random.h"
#include "server/ga/thread_pool_evaluator.h"
#include "tests/bench/pagmo_problem.h"
#include "tests/bench/scaling_cost.h"
#include "tests/bench/scaling_runs.h"
#include "tests/bench/search_budget.h"

namespace pumatune::bench {
namespace {

// cmaes-14 as bench_search configures it (search_runs.cc): lambda 14, sigma0 0.5, ftol and xtol
// 1e-6, samples clipped to the box (force_bounds), the rest pagmo's defaults; but one
// generation per evolve() with memory, so that the island's distribution carries over from one
// generation to the next as in one long evolve() and migration can happen between any two.
constexpr unsigned kLambda = 14;

pagmo::algorithm Cmaes14(unsigned seed) {
  return pagmo::algorithm(pagmo::cmaes(1u, -1, -1, -1, -1, .5, 1e-6, 1e-6, /*memory=*/true,
                                       /*force_bounds=*/true, seed));
}

// One island's virtual worker: its clocks (the sums of its evaluations' costs so far) and the
// migrants it has emitted, each with the steps-clock time it was emitted at.
struct IslandClock {
  double cpu_s = 0, steps = 0;
  bool evolving = true;  // false once cmaes stopped on its tolerances (an evolve without samples)
  std::deque<std::pair<double, pagmo::individuals_group_t>> emitted;
};

// The archipelago's run for W = `workers`.
class ArchipelagoRun {
 public:
  ArchipelagoRun(const CompiledPreset& objective, const ScalingOptions& options, int workers,
                 Trace& trace, BudgetedEvaluator& budgeted, const std::vector<TaskCost>& log)
      : objective_(objective),
        options_(options),
        workers_(workers),
        trace_(trace),
        budgeted_(budgeted),
        log_(log),
        islands_(static_cast<size_t>(workers)),
        reached_(options.targets) {}

  absl::Status Run() {
    // The seeds of island k's population and algorithm are the two that bench_search draws for
    // cmaes-14 with island 0's stream, so W = 1 is its run; migration's draws (pagmo's global
    // random_device) come from a third.
    for (int k = 0; k < workers_; ++k) {
      ga::Stream seeds(static_cast<uint64_t>(options_.seed), k, 0, ga::Purpose::kCreation);
      const auto population_seed = static_cast<unsigned>(seeds.NextU64());
      const auto algorithm_seed = static_cast<unsigned>(seeds.NextU64());
      if (k == 0) pagmo::random_device::set_seed(static_cast<unsigned>(seeds.NextU64()));
      // Generation 0: the population is evaluated as the island is built, at time 0 on its
      // worker.
      const size_t first = log_.size();
      archipelago_.push_back(Cmaes14(algorithm_seed), PagmoProblem(&objective_.problem, &budgeted_),
                             kLambda, population_seed);
      Account(k, first);
    }
    while (!budgeted_.exhausted()) {
      const int k = Next();
      if (k < 0) break;  // every island stopped on its tolerances
      SetMigrantsAsOf(islands_[static_cast<size_t>(k)].steps);
      const size_t first = log_.size();
      archipelago_[static_cast<size_t>(k)].evolve(1);
      archipelago_[static_cast<size_t>(k)].wait_check();
      if (log_.size() == first) {
        islands_[static_cast<size_t>(k)].evolving = false;
        continue;
      }
      Account(k, first);
    }
    return absl::OkStatus();
  }

  const TargetTimes& reached() const { return reached_; }

 private:
  // The evolving island whose steps clock is smallest, ties by index; -1 if none is evolving.
  // The steps clock decides the schedule, and so which migrants each island sees: it is a
  // function of the genomes alone, so the run repeats bit for bit (the CPU clock, measured,
  // would let two close islands swap on a re-run).
  int Next() const {
    int next = -1;
    for (int k = 0; k < workers_; ++k) {
      const IslandClock& c = islands_[static_cast<size_t>(k)];
      if (c.evolving && (next < 0 || c.steps < islands_[static_cast<size_t>(next)].steps)) {
        next = k;
      }
    }
    return next;
  }

  // Puts in the archipelago's migrant database, for each island, what it held at virtual time
  // `t` on the steps clock: the last migrants the island emitted at or before t (none before
  // its first). pagmo's islands replace their entry after each evolve and read their sources'
  // before it (migrant_handling::preserve, the default), so an island that evolves from t sees
  // what W real workers would have let it see then, not what islands that ran later (from
  // earlier clocks) emitted after t. Drops what no later island, which starts at t or after, can
  // see. (On the CPU clock, which follows the same schedule, an island may take a migrant a
  // little before its source's CPU clock emitted it, where the two clocks disagree.)
  void SetMigrantsAsOf(double t) {
    pagmo::archipelago::migrants_db_t db = archipelago_.get_migrants_db();
    for (size_t j = 0; j < islands_.size(); ++j) {
      auto& emitted = islands_[j].emitted;
      while (emitted.size() >= 2 && emitted[1].first <= t) emitted.pop_front();
      db[j] = !emitted.empty() && emitted.front().first <= t ? emitted.front().second
                                                             : pagmo::individuals_group_t();
    }
    archipelago_.set_migrants_db(std::move(db));
  }

  // The tasks of island k's generation that just ran (log_ from `first`): one after the other on
  // its worker from its clocks; the migrants it emitted at their end; the best they reached.
  void Account(int k, size_t first) {
    IslandClock& c = islands_[static_cast<size_t>(k)];
    const double release_s = c.cpu_s, release_steps = c.steps;
    double best = std::numeric_limits<double>::infinity();
    for (size_t i = first; i < log_.size(); ++i) {
      const TaskCost& task = log_[i];
      trace_.Task(kPagmoSearch, workers_,
                  {batches_,
                   k,
                   static_cast<int>(i - first),
                   {k, release_s, task.cpu_s, c.cpu_s, c.cpu_s + task.cpu_s},
                   {k, release_steps, task.steps, c.steps, c.steps + task.steps}});
      c.cpu_s += task.cpu_s;
      c.steps += task.steps;
      best = std::min(best, task.fitness);
    }
    ++batches_;
    c.emitted.emplace_back(c.steps, archipelago_.get_migrants_db()[static_cast<size_t>(k)]);
    if (first < log_.size()) reached_.Completed(best, c.cpu_s, c.steps);
  }

  const CompiledPreset& objective_;
  const ScalingOptions& options_;
  int workers_;
  Trace& trace_;
  BudgetedEvaluator& budgeted_;
  const std::vector<TaskCost>& log_;
  pagmo::archipelago archipelago_{pagmo::topology{pagmo::ring{}}};
  std::vector<IslandClock> islands_;
  TargetTimes reached_;
  int64_t batches_ = 0;
};

}  // namespace

absl::StatusOr<std::vector<ScalingRow>> RunPagmoScaling(const CompiledPreset& objective,
                                                        const ScalingOptions& options,
                                                        Trace& trace) {
  EvaluationCache cache;  // island k's initial population is the same on every W > k
  std::vector<ScalingRow> rows;
  for (const int w : options.workers) {
    std::vector<TaskCost> log;
    absl::StatusOr<ga::ThreadPoolEvaluator> simulator =
        ga::ThreadPoolEvaluator::Create(1, TimedMracFitness(objective.mrac, &log, &cache));
    if (!simulator.ok()) return simulator.status();
    BudgetedEvaluator budgeted(*std::move(simulator), options.budget);
    TargetTimes reached(options.targets);
    try {
      ArchipelagoRun run(objective, options, w, trace, budgeted, log);
      if (absl::Status s = run.Run(); !s.ok()) return s;
      reached = run.reached();
    } catch (const std::exception& e) {
      return absl::InternalError(absl::StrCat("pagmo archipelago of ", w, ": ", e.what()));
    }
    double cpu_s = 0;
    for (const TaskCost& c : log) cpu_s += c.cpu_s;
    for (size_t k = 0; k < options.targets.size(); ++k) {
      rows.push_back({kPagmoSearch, w, options.targets[k], options.seed, options.budget,
                      reached.cpu_s(k), reached.steps(k), budgeted.used(), budgeted.best(), cpu_s});
    }
  }
  return rows;
}

}  // namespace pumatune::bench
