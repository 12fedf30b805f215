#pragma once

#include <vector>

#include "server/ga/options.h"
#include "server/ga/population/state.h"

namespace pumatune::ga {

// Under VerifyPolicy::kElites, the slots of island `island` (scored, before migration and
// TellNsga2Island) whose scores what follows builds on, so that no false result becomes an elite,
// a migrant or the job's best:
//   - a GA island: its elite_count best (the next generation's elites, ga_island.h), and at least
//     its best;
//   - a CMA-ES island: its best;
//   - on a migration generation (migration.h) also the m = round(fraction * N) best, a bound on
//     the migrants it sends;
//   - an NSGA-II island: the N survivors of TellNsga2Island, every one of which is an elite.
// Best by score, ties by slot, as SortByScore.
std::vector<int> TrustedSlots(const Options& options, int island, int generation,
                              const IslandState& state);

}  // namespace pumatune::ga
