#include "server/jobs/queries/island_search.h"

#include <memory>
#include <variant>

#include "absl/status/statusor.h"
#include "server/ga/hybrid_polish.h"
#include "server/ga/island_algorithms.h"

namespace pumatune::server {
namespace {

v1::IslandSearch Summary(ga::Algorithm algorithm, int n_genes, const v1::IslandStats& island) {
  v1::IslandSearch search;
  if (!island.polish_state().empty()) {
    absl::StatusOr<ga::PolishState> polish = ga::UnpackPolish(island.polish_state(), n_genes);
    v1::IslandSearch::Polish& summary = *search.mutable_polish();
    if (!polish.ok()) {
      search.set_unreadable(true);
      return search;
    }
    summary.set_mesh(polish->search.mesh);
    summary.set_iteration(polish->search.iteration);
    summary.set_evaluations(polish->search.evaluations);
    summary.set_budget(polish->budget);
    return search;
  }
  if (island.algorithm_state().empty()) return search;  // the GA's or NSGA-II's
  absl::StatusOr<std::shared_ptr<const ga::AlgorithmState>> state =
      ga::UnpackAlgorithmState(algorithm, island.algorithm_state(), n_genes);
  if (!state.ok()) {
    search.set_unreadable(true);
    return search;
  }
  const ga::SearchSummary summary = (*state)->Summary();
  if (const auto* cmaes = std::get_if<ga::CmaesSummary>(&summary)) {
    v1::IslandSearch::Cmaes& out = *search.mutable_cmaes();
    out.set_lambda(cmaes->lambda);
    out.set_sigma(cmaes->sigma);
    out.set_restarts(cmaes->restarts);
  }
  return search;
}

}  // namespace

void FillIslandSearch(const ga::Options& options, int n_genes, v1::GenerationRecord& generation) {
  for (v1::IslandStats& island : *generation.mutable_islands()) {
    const ga::Algorithm algorithm = island.island() < static_cast<uint32_t>(options.islands)
                                        ? options.algorithm(static_cast<int>(island.island()))
                                        : ga::Algorithm::kGa;
    *island.mutable_search() = Summary(algorithm, n_genes, island);
  }
}

}  // namespace pumatune::server
