#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "server/ga/evaluator.h"
#include "server/ga/events.h"
#include "server/ga/fitness_cache.h"
#include "server/ga/island_algorithm.h"
#include "server/ga/options.h"
#include "server/ga/population/state.h"
#include "server/ga/problem.h"
#include "server/ga/stopping.h"
#include "server/ga/unit_executor.h"

namespace pumatune::ga {

// The best individual over all islands (lowest score; ties by island, then slot).
struct Outcome {
  StopReason reason = StopReason::kGenerations;
  int generation = 0;
  int island = 0;
  uint64_t id = 0;
  std::vector<double> genome;  // Problem units.
  double fitness = 0.0;
  std::vector<double> diagnostics;
  int64_t evaluations = 0;
};

// Island model with MATLAB ga semantics (SPEC 5), and MATLAB's HybridFcn after it, as a
// deterministic dataflow. Each island is evolved by its algorithm (island_algorithm.h): the GA
// (ga_island.h), CMA-ES (cmaes/cmaes_island.h) or, for a multi-objective archipelago, NSGA-II
// (nsga2/nsga2_island.h). Island k's generation g is a unit of work (unit_executor.h): its
// offspring from its generation g - 1, its new candidates scored as one batch, its algorithm told
// the scores. It is committed (migration, then its algorithm learns from the island as
// migration left it) once the islands it takes migrants from have scored the generation that
// sends them (migration.h; the lag L of MigrationOptions). Nothing else waits: an island steps as
// soon as what it depends on is scored, up to kMaxLead generations ahead.
//
// Generation g of the run is committed (the state, the observer) when every island has
// committed its g; the stop tests look at the islands there, at fixed generation numbers. So a
// generation is a pure function of the seed and the previous State whatever order the units
// finish in, and Resume(state) and continuing gives the same populations as an uninterrupted
// run. Each island's cache holds its own previous population. Once the islands stop on
// generations or stall, an enabled polish goes on for as many generations as its search needs
// (hybrid_polish.h). Not thread-safe; the evaluator and the executor must outlive the engine.
class Engine {
 public:
  // Returns true to stop before the next generation.
  using CancelFn = std::function<bool()>;

  static absl::StatusOr<Engine> Create(Problem problem, Options options, BatchEvaluator* evaluator);
  // Waits for the units still running on the executor.
  ~Engine();
  Engine(Engine&&) = default;
  Engine& operator=(Engine&&) = default;
  // `state` as exposed after some generation by state() or the observer of a run with the
  // same problem and options. The fitness caches only ever hold the previous generation's
  // populations, so the resumed run evaluates exactly what the uninterrupted one would.
  static absl::StatusOr<Engine> Resume(Problem problem, Options options, BatchEvaluator* evaluator,
                                       State state);

  // How many generations an island may run ahead of the committed state: what a stop test
  // throws away is bounded by it.
  static constexpr int kMaxLead = 8;

  void set_observer(Observer observer) { observer_ = std::move(observer); }
  // Where units run (unit_executor.h); the engine's own InlineExecutor unless set. `executor`
  // must outlive the engine.
  void set_executor(UnitExecutor* executor) { executor_ = executor; }
  void set_cancel(CancelFn cancel) { cancel_ = std::move(cancel); }

  // Evaluates the initial population (generation 0) on the first call, then commits one
  // generation per call (units of later generations may be started already). On error the state
  // is unchanged and every unit started is forgotten.
  absl::Status Step();
  // Why the run should stop now (SPEC 5 Stopping), std::nullopt to go on or before Step().
  std::optional<StopReason> ShouldStop() const;
  // Steps until ShouldStop(). CancelledError if cancelled before generation 0 was evaluated.
  absl::StatusOr<Outcome> Run();

  bool started() const { return started_; }
  const State& state() const { return state_; }
  const Problem& problem() const { return *problem_; }
  const Options& options() const { return *options_; }
  // Best individual so far; requires started().
  Outcome Best(StopReason reason) const;

 private:
  // One island's generation in flight: its offspring, scored by ScoreUnit on the executor.
  struct Unit {
    int island = 0;
    int generation = 0;
    IslandOffspring next;
    std::unique_ptr<BatchEvaluator> session;  // BatchEvaluator::NewSession's, if any.
    FitnessCache cache;                       // The island's previous population.
    GenerationEvent event;                    // Its counts, as one island.
    IslandState scored;                       // After scoring and IslandAlgorithm::Scored.
  };
  // One island's generation past the committed state, from scored to committed.
  struct Progress {
    std::optional<IslandState> scored;     // Before migration, until committed.
    std::optional<IslandState> committed;  // After migration and IslandAlgorithm::Migrated.
    std::vector<Migration> migrations;     // Received at the end of it.
    int evaluations = 0;
    int64_t cache_hits = 0;
    absl::Duration evaluation_time;
  };

  Engine(Problem problem, Options options, BatchEvaluator* evaluator);

  IslandOffspring InitialIsland(int k) const;
  // The last generation island k has committed (state_.generation's or one run ahead), -1
  // before generation 0; and its state then.
  int Latest(int k) const;
  const IslandState& Committed(int k, int generation) const;
  // Starts the next generation of every island that is idle and at most kMaxLead generations
  // ahead of the committed state, and no further than stopping.generations.
  void Launch();
  // A unit's work: its new candidates scored (scoring.h) with the island's own cache and
  // trusted slots, its best recorded, its algorithm told.
  static absl::Status ScoreUnit(const Problem& problem, const Options& options,
                                const IslandAlgorithm& algorithm, BatchEvaluator& evaluator,
                                Unit& unit);
  // A unit done: its island's generation scored, what it sends kept, and it and the islands
  // that take its migrants committed where they can be.
  void Land(Unit& unit);
  // Commits island k's scored `generation` once the outboxes it takes migrants from are there.
  void TryCommit(int k, int generation);
  // Once every island has committed the next generation: it becomes the state (Commit).
  bool CommitGlobal(absl::Time start);
  // Forgets every unit and every island's progress past the committed state.
  void Drain();
  // One iteration of the hybrid polish (hybrid_polish.h) as generation `generation`.
  absl::Status PolishStep(int generation, PolishState polish, absl::Time start);
  // Fills the fitness cache with the current populations.
  void CacheCurrent();
  // Makes `islands` the state of `generation` and tells the observer.
  void Commit(int generation, std::vector<IslandState> islands, std::vector<Migration> migrations,
              std::optional<PolishState> polish, GenerationEvent& event, absl::Time start);

  // Shared with the island algorithms, which keep them.
  std::shared_ptr<const Problem> problem_;
  std::shared_ptr<const Options> options_;
  std::vector<std::unique_ptr<const IslandAlgorithm>> algorithms_;  // Per island.
  BatchEvaluator* evaluator_;
  std::unique_ptr<UnitExecutor> inline_;  // The default executor.
  UnitExecutor* executor_;
  FitnessCache cache_;  // The polish's.
  Observer observer_;
  CancelFn cancel_;
  State state_;
  bool started_ = false;
  std::map<int, std::unique_ptr<Unit>> units_;  // Started, by id.
  int next_unit_ = 0;
  std::vector<bool> busy_;                          // Per island: a unit of it is started.
  std::vector<std::map<int, Progress>> progress_;   // Per island, by generation.
  std::map<std::pair<int, int>, Outbox> outboxes_;  // By (island, generation), until taken.
};

}  // namespace pumatune::ga
