#pragma once

#include <vector>

#include "server/ga/options.h"
#include "server/ga/population/state.h"

namespace pumatune::ga {

// Under VerifyPolicy::kElites, the slots of an island (scored, before migration) whose scores
// what follows builds on, so that no false result becomes an elite, a migrant or the job's best
// (IslandAlgorithm::Trusted): its `count` best, and on a migration generation (migration.h)
// also the m = round(fraction * N) best, a bound on the migrants it sends. Best by score, ties
// by slot, as SortByScore. The GA trusts its elite_count best (at least 1), CMA-ES its best,
// NSGA-II its survivors (nsga2/nsga2_island.h).
std::vector<int> BestTrusted(const Options& options, int generation, const IslandState& state,
                             int count);

}  // namespace pumatune::ga
