#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "absl/time/time.h"
#include "server/ga/migration_record.h"
#include "server/ga/polish/pattern_search.h"
#include "server/ga/population/algorithm_state.h"
#include "server/ga/stop_reason.h"

namespace pumatune::ga {

// One island's population after a generation (and its migration). Genomes are in search
// space (log10 for log-scale genes) so that a stored state resumes bit for bit. A GA island
// holds N individuals; a CMA-ES island holds its N initial ones after generation 0, then the
// lambda samples of the generation (migrants in place of the worst) and, in slot lambda, the
// best individual it has held so far (cmaes/cmaes_island.h).
struct IslandState {
  std::vector<double> genomes;                      // size x n_genes, row-major.
  std::vector<double> scores;                       // size fitness values.
  std::vector<uint64_t> ids;                        // size ids, see population/ids.h.
  std::vector<std::vector<double>> diagnostics;     // size opaque vectors from the evaluator.
  std::vector<double> best_history;                 // Best score of generations 0..g.
  double step_size = 1.0;                           // Adaptive-feasible mesh size.
  std::shared_ptr<const AlgorithmState> algorithm;  // Its algorithm's, if it keeps one.

  int size() const { return static_cast<int>(scores.size()); }
};

// The migrants island `island` sent at the end of `generation` (migration.h): its best
// individuals before that generation's migration, best first.
struct Outbox {
  int island = 0;
  int generation = 0;
  int size = 0;      // The sender's N then.
  IslandState best;  // Its best round(fraction * size), best first.
};

// The hybrid polish that follows the islands' last generation (hybrid_polish.h).
struct PolishState {
  StopReason reason = StopReason::kGenerations;  // Why the islands stopped.
  int island = 0;                                // Receives each accepted point.
  int64_t budget = 0;                            // Evaluations the polish may spend.
  polish::PatternSearchState search;             // On the unit box of the genes.
};

// Everything the next generation depends on, plus this generation's migrations. The engine
// exposes it after every generation; Engine::Resume(state) continues exactly as an
// uninterrupted run (elapsed is the only field that is not a pure function of the seed).
struct State {
  uint64_t seed = 0;
  int generation = 0;
  std::vector<IslandState> islands;
  std::vector<double> best_history;   // Best over all islands, generations 0..g.
  std::vector<Migration> migrations;  // Made at the end of this generation.
  // With a migration lag L > 1 (MigrationOptions::lag): what islands sent at the end of
  // generations after generation - L + 1 and their receivers take later, by (island,
  // generation). Empty with L = 1, where migrants arrive in the generation they are sent.
  std::vector<Outbox> outboxes;
  std::optional<PolishState> polish;  // Set once the polish has begun.
  int64_t evaluations = 0;            // Fitness evaluations performed so far.
  absl::Duration elapsed;             // Wall time spent so far.
};

}  // namespace pumatune::ga
