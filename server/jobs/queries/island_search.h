// IslandStats.search, the typed summary of what evolved each island in a generation, decoded from
// the island's packed states (its algorithm's, ga::PackPolish) so that no client decodes the GA's
// layouts. Filled in every generation a reply or an event carries.
#pragma once

#include "pumatune/v1/ga.pb.h"
#include "server/ga/options.h"

namespace pumatune::server {

// Fills islands[i].search of `generation`, of a job with `options` and `n_genes` genes: what
// island i's algorithm summarises of its state (CMA-ES: lambda, sigma, restarts; the GA and
// NSGA-II: nothing), or the polish's (mesh, iteration, evaluations, budget) on the island that
// receives it; unreadable where a state does not decode.
void FillIslandSearch(const ga::Options& options, int n_genes, v1::GenerationRecord& generation);

}  // namespace pumatune::server
