// Scoring the new candidates of a generation (engine.h): through the fitness cache, one batch
// call of the evaluator, and the confirmation of the results the next generation trusts.
#pragma once

#include <functional>
#include <vector>

#include "absl/status/status.h"
#include "server/ga/evaluator.h"
#include "server/ga/events.h"
#include "server/ga/fitness_cache.h"
#include "server/ga/options.h"
#include "server/ga/population/state.h"
#include "server/ga/problem.h"

namespace pumatune::ga {

// A slot of one of the islands being scored.
struct Candidate {
  int island;
  int slot;
};

// Which of the candidates (indices) the next generation trusts, given the islands as scored.
using TrustedFn = std::function<std::vector<int>(const std::vector<IslandState>& islands)>;

// Scores the candidates (slots with no score yet) of `islands`: a genome `cache` holds is
// scored at once, the others once each in one Evaluate call. Then, as `verify` says, has the
// evaluator confirm the new results of the `trusted` candidates (or all), again as long as
// corrected results change which candidates those are. Fills event.islands[k].evaluations (cache
// misses), event.cache_hits, event.evaluations and event.evaluation_time, and leaves the new
// results in `cache`. INTERNAL for a fitness that is not finite; the evaluator's errors name
// event.generation.
absl::Status Score(const Problem& problem, VerifyPolicy verify, BatchEvaluator& evaluator,
                   FitnessCache& cache, const std::vector<Candidate>& candidates,
                   std::vector<IslandState>& islands, GenerationEvent& event,
                   const TrustedFn& trusted);

}  // namespace pumatune::ga
