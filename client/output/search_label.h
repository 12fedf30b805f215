// What evolved each island, as the coordinator summarises it (IslandStats.search): the CLI reads
// the summary and decodes nothing of the GA's own state layouts.
#pragma once

#include <optional>
#include <string>

#include "pumatune/v1/coordinator.pb.h"
#include "pumatune/v1/ga.pb.h"

namespace pumatune::cli {

// "ga", "cmaes lambda 14 sigma 0.021" (", restart 2" after IPOP restarts), or "polish mesh
// 0.0125" on the island that receives the hybrid polish's points. A state the coordinator could
// not decode reads "cmaes ?" or "polish ?".
std::string SearchLabel(const v1::IslandStats& island);

// The hybrid polish's summary in a generation of it (the island that receives its points), or
// nullopt for a generation of the islands or a state that does not decode.
std::optional<v1::IslandSearch::Polish> PolishOf(const v1::GenerationRecord& generation);

// Whether any island of `history` ran something other than the GA.
bool AnyBeyondGa(const v1::GetGenerationsResponse& history);

}  // namespace pumatune::cli
