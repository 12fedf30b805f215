#include "server/ga/island_algorithms.h"

#include <utility>

#include "absl/strings/str_format.h"
#include "server/ga/cmaes/cmaes_island.h"
#include "server/ga/ga_island.h"
#include "server/ga/nsga2/nsga2_island.h"

namespace pumatune::ga {

absl::Status IslandAlgorithm::CheckState(const IslandState& island, int island_index) const {
  if (island.algorithm == nullptr) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrFormat("island %d must not have an algorithm state", island_index));
}

std::unique_ptr<const IslandAlgorithm> MakeIslandAlgorithm(Algorithm kind,
                                                           std::shared_ptr<const Problem> problem,
                                                           std::shared_ptr<const Options> options) {
  switch (kind) {
    case Algorithm::kCmaes:
      return std::make_unique<CmaesIsland>(std::move(problem), std::move(options));
    case Algorithm::kNsga2:
      return std::make_unique<Nsga2Island>(std::move(problem), std::move(options));
    case Algorithm::kGa:
      break;
  }
  return std::make_unique<GaIsland>(std::move(problem), std::move(options));
}

absl::Status ValidateAlgorithmOptions(Algorithm kind, const Options& options, int n_genes) {
  if (kind == Algorithm::kCmaes) return cmaes::Validate(options.cmaes, n_genes);
  return absl::OkStatus();
}

absl::StatusOr<std::shared_ptr<const AlgorithmState>> UnpackAlgorithmState(
    Algorithm kind, absl::Span<const double> packed, int n) {
  if (kind == Algorithm::kCmaes) return UnpackCmaesIsland(packed, n);
  return absl::DataLossError("this island's algorithm keeps no state");
}

}  // namespace pumatune::ga
