// Every island algorithm (island_algorithm.h) by its Options::algorithm kind: the one place
// outside its own folder where the engine's side names an algorithm.
#pragma once

#include <memory>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "server/ga/island_algorithm.h"
#include "server/ga/options.h"
#include "server/ga/problem.h"

namespace pumatune::ga {

// The algorithm of the islands of `kind`; it keeps the problem and options it is given.
std::unique_ptr<const IslandAlgorithm> MakeIslandAlgorithm(Algorithm kind,
                                                           std::shared_ptr<const Problem> problem,
                                                           std::shared_ptr<const Options> options);

// INVALID_ARGUMENT naming the field if the options of the algorithm `kind` (options.cmaes, say)
// do not fit n genes.
absl::Status ValidateAlgorithmOptions(Algorithm kind, const Options& options, int n_genes);

// The state that an island of `kind` packed (AlgorithmState::Pack) for n genes. DATA_LOSS if
// `packed` cannot be one (an algorithm that keeps no state has none to read).
absl::StatusOr<std::shared_ptr<const AlgorithmState>> UnpackAlgorithmState(
    Algorithm kind, absl::Span<const double> packed, int n);

}  // namespace pumatune::ga
