#pragma once

#include <cstdint>
#include <vector>

#include "absl/time/time.h"
#include "server/ga/migration_record.h"

namespace pumatune::ga {

// One island's population after a generation (and its migration). Genomes are in search
// space (log10 for log-scale genes) so that a stored state resumes bit for bit.
struct IslandState {
  std::vector<double> genomes;                   // N x n_genes, row-major.
  std::vector<double> scores;                    // N fitness values.
  std::vector<uint64_t> ids;                     // N ids, see population/ids.h.
  std::vector<std::vector<double>> diagnostics;  // N opaque vectors from the evaluator.
  std::vector<double> best_history;              // Best score of generations 0..g.
  double step_size = 1.0;                        // Adaptive-feasible mesh size.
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
  int64_t evaluations = 0;            // Fitness evaluations performed so far.
  absl::Duration elapsed;             // Wall time spent so far.
};

}  // namespace pumatune::ga
