#pragma once

#include <cstdint>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "server/ga/options.h"
#include "server/ga/polish/pattern_search.h"
#include "server/ga/population/state.h"
#include "server/ga/problem.h"
#include "server/ga/stop_reason.h"

namespace pumatune::ga {

// MATLAB ga's HybridFcn, batch-parallel. Once the islands stop on generations, max evaluations
// or stall, a complete-poll pattern search (polish/pattern_search.h) starts from the best
// individual on the unit box of the genes (unit_box.h), with a budget of
//   max(1, round(budget_fraction * evaluations the islands spent))
// evaluations. Each of its iterations polls up to 2n points (2n + 1 with combined_search) as
// one batch and is one generation of the run, without migration: a point the search accepts
// replaces the worst individual of the island that held the best, so the job's best, its
// history and its store need nothing new. The run ends when the search does (mesh tolerance or
// budget), with the islands' reason.

// Whether the islands' stop `reason` hands over to the polish.
bool PolishFollows(const PolishOptions& options, StopReason reason);

// INVALID_ARGUMENT naming the field: budget_fraction in [0, 1], and the pattern search's
// initial_mesh and mesh_tolerance.
absl::Status ValidatePolish(const PolishOptions& options);

// The search's options for a polish of `budget` evaluations.
polish::PatternSearchOptions PatternOptions(const PolishOptions& options, int64_t budget);

// The polish from the best of `state` (ties as Engine::Best: lowest island, then slot).
PolishState StartPolish(const Problem& problem, const PolishOptions& options, const State& state,
                        StopReason reason);

// Bit-exact, all doubles: reason, island, budget, the layout tag 2, n, then polish::Pack of the
// search (2n + 6 values). The layout before the tag, reason, island, budget and polish::Pack's
// n + 6 values, had the center's first coordinate, in [0, 1], where the tag is now.
std::vector<double> PackPolish(const PolishState& state);
// Reads either layout; DATA_LOSS for one that does not fit n genes or holds invalid values.
absl::StatusOr<PolishState> UnpackPolish(absl::Span<const double> packed, int n);

}  // namespace pumatune::ga
