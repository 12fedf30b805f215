#pragma once

#include <optional>
#include <string>

#include "pumatune/v1/coordinator.pb.h"
#include "pumatune/v1/ga.pb.h"
#include "server/ga/population/state.h"

namespace pumatune::cli {

// What evolved an island in a generation, from its stored search state: "ga", "cmaes lambda 14
// sigma 0.021" (", restart 2" after IPOP restarts), or "polish mesh 0.0125" on the island that
// receives the hybrid polish's points. A state that does not decode reads "cmaes ?" or "polish ?".
std::string SearchLabel(const v1::IslandStats& island);

// The hybrid polish's state in a generation of it (the island that receives its points), or
// nullopt for a generation of the islands or a state that does not decode.
std::optional<ga::PolishState> PolishOf(const v1::GenerationRecord& generation);

// Whether any island of `history` ran something other than the GA.
bool AnyBeyondGa(const v1::GetGenerationsResponse& history);

}  // namespace pumatune::cli
