// IslandStats.search, the typed summary of what evolved each island in a generation, decoded from
// the island's packed state (cmaes::Pack, ga::PackPolish) so that no client decodes the GA's
// layouts. Filled in every generation a reply or an event carries.
#pragma once

#include "pumatune/v1/ga.pb.h"

namespace pumatune::server {

// Fills islands[i].search of `generation`: GA, CMA-ES (lambda, sigma, restarts) or the polish
// (mesh, iteration, evaluations, budget); unreadable where a state does not decode. The gene
// count comes from the packed state itself, so that it needs no job.
void FillIslandSearch(v1::GenerationRecord& generation);

}  // namespace pumatune::server
