#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "server/ga/evaluator.h"
#include "server/ga/events.h"
#include "server/ga/fitness_cache.h"
#include "server/ga/options.h"
#include "server/ga/population/state.h"
#include "server/ga/problem.h"
#include "server/ga/stopping.h"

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

// Island model with MATLAB ga semantics (SPEC 5), and MATLAB's HybridFcn after it. Each island is
// evolved by its algorithm: the GA (ga_island.h), CMA-ES (cmaes_island.h) or, for a
// multi-objective archipelago, NSGA-II (nsga2_island.h). Each generation steps
// all K islands synchronously: their new candidates go to the evaluator as one batch, then
// migration, then the CMA-ES islands update their distributions. A generation is a pure function of
// the seed and the previous State, so Resume(state) and continuing gives the same populations as an
// uninterrupted run. Once the islands stop on generations or stall, an enabled polish goes on
// for as many generations as its search needs (hybrid_polish.h). Not thread-safe; the
// evaluator must outlive the engine.
class Engine {
 public:
  // Returns true to stop before the next generation.
  using CancelFn = std::function<bool()>;

  static absl::StatusOr<Engine> Create(Problem problem, Options options, BatchEvaluator* evaluator);
  // `state` as exposed after some generation by state() or the observer of a run with the
  // same problem and options. The fitness cache only ever holds the previous generation's
  // populations, so the resumed run evaluates exactly what the uninterrupted one would.
  static absl::StatusOr<Engine> Resume(Problem problem, Options options, BatchEvaluator* evaluator,
                                       State state);

  void set_observer(Observer observer) { observer_ = std::move(observer); }
  void set_cancel(CancelFn cancel) { cancel_ = std::move(cancel); }

  // Evaluates the initial population (generation 0) on the first call, then produces one
  // generation per call. On error the state is unchanged.
  absl::Status Step();
  // Why the run should stop now (SPEC 5 Stopping), std::nullopt to go on or before Step().
  std::optional<StopReason> ShouldStop() const;
  // Steps until ShouldStop(). CancelledError if cancelled before generation 0 was evaluated.
  absl::StatusOr<Outcome> Run();

  bool started() const { return started_; }
  const State& state() const { return state_; }
  const Problem& problem() const { return problem_; }
  const Options& options() const { return options_; }
  // Best individual so far; requires started().
  Outcome Best(StopReason reason) const;

 private:
  struct Candidate {
    int island;
    int slot;
  };
  // An island's next population and which of its slots are new (unscored).
  struct Offspring {
    IslandState island;
    int first_new = 0;
    int end_new = 0;
    std::vector<bool> repaired;  // CMA-ES samples mirrored into the box.
  };

  Engine(Problem problem, Options options, BatchEvaluator* evaluator);

  std::vector<Offspring> InitialIslands() const;
  std::vector<Offspring> NextIslands(int generation) const;
  // One iteration of the hybrid polish (hybrid_polish.h) as generation `generation`.
  absl::Status PolishStep(int generation, PolishState polish, absl::Time start);
  // Fills the fitness cache with the current populations.
  void CacheCurrent();
  // Makes `islands` the state of `generation` and tells the observer.
  void Commit(int generation, std::vector<IslandState> islands, std::vector<Migration> migrations,
              std::optional<PolishState> polish, GenerationEvent& event, absl::Time start);
  // Which of the candidates (indices) the next generation trusts, given the islands as scored.
  using TrustedFn = std::function<std::vector<int>(const std::vector<IslandState>& islands)>;
  // Scores the candidates (slots with no score yet) through the cache and one batch call;
  // fills per-island evaluation counts and cache hits. Then, as options.verify says, has the
  // evaluator confirm the new results of the `trusted` candidates (or all), again as long as
  // corrected results change which candidates those are.
  absl::Status Score(const std::vector<Candidate>& candidates, std::vector<IslandState>& islands,
                     GenerationEvent& event, const TrustedFn& trusted);
  // Score's parts. The candidates' genomes that the cache does not hold, each once (cache hits
  // are scored at once); their results written to the islands (INTERNAL for a fitness that is
  // not finite); the confirmation of the trusted candidates' results.
  struct Batch {
    std::vector<double> genomes;      // search space, row-major
    std::vector<int> of;              // per candidate: its row in the batch, or -1 (a cache hit)
    std::vector<Evaluation> results;  // per row
  };
  Batch Gather(const std::vector<Candidate>& candidates, std::vector<IslandState>& islands,
               GenerationEvent& event) const;
  absl::Status Apply(const Batch& batch, const std::vector<Candidate>& candidates,
                     std::vector<IslandState>& islands, int generation) const;
  absl::Status VerifyTrusted(Batch& batch, const std::vector<Candidate>& candidates,
                             std::vector<IslandState>& islands, int generation,
                             const TrustedFn& trusted);

  Problem problem_;
  Options options_;
  BatchEvaluator* evaluator_;
  FitnessCache cache_;
  Observer observer_;
  CancelFn cancel_;
  State state_;
  bool started_ = false;
};

}  // namespace pumatune::ga
