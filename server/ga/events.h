#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "absl/time/time.h"
#include "absl/types/span.h"
#include "server/ga/migration_record.h"
#include "server/ga/population/state.h"

namespace pumatune::ga {

// Score statistics of one island after a generation and its migration; std is the sample
// standard deviation (N - 1), as MATLAB's std.
struct IslandStats {
  double best = 0.0;
  double mean = 0.0;
  double worst = 0.0;
  double std = 0.0;
  int evaluations = 0;  // Performed for this island's new candidates (cache misses).
};

IslandStats ComputeIslandStats(absl::Span<const double> scores, int evaluations);

// Emitted once per generation, generation 0 being the initial population.
struct GenerationEvent {
  int generation = 0;
  std::vector<IslandStats> islands;
  int64_t evaluations = 0;  // Performed in this generation, all islands.
  int64_t cache_hits = 0;   // New candidates answered by the fitness cache.
  std::vector<Migration> migrations;
  absl::Duration evaluation_time;  // Inside BatchEvaluator::Evaluate.
  absl::Duration time;             // The whole generation.
};

// Called on the engine's thread after each generation, with the state to store.
using Observer = std::function<void(const GenerationEvent& event, const State& state)>;

}  // namespace pumatune::ga
