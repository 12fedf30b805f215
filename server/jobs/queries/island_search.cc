#include "server/jobs/queries/island_search.h"

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "server/ga/cmaes/cmaes.h"
#include "server/ga/hybrid_polish.h"

namespace pumatune::server {
namespace {

// The gene count a packed CMA-ES state was written for: cmaes::Pack stores it at [1].
int CmaesGenes(absl::Span<const double> packed) {
  return packed.size() > 1 && packed[1] >= 1 && packed[1] < 1e6 ? static_cast<int>(packed[1]) : 0;
}

v1::IslandSearch Summary(const v1::IslandStats& island) {
  v1::IslandSearch search;
  if (!island.polish_state().empty()) {
    v1::IslandSearch::Polish& summary = *search.mutable_polish();
    const int n = ga::PackedPolishGenes(island.polish_state());
    absl::StatusOr<ga::PolishState> polish =
        n >= 1 ? ga::UnpackPolish(island.polish_state(), n)
               : absl::StatusOr<ga::PolishState>(absl::DataLossError("no gene count"));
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
  if (!island.cmaes_state().empty()) {
    v1::IslandSearch::Cmaes& summary = *search.mutable_cmaes();
    const int n = CmaesGenes(island.cmaes_state());
    absl::StatusOr<ga::cmaes::State> cmaes =
        n >= 1 ? ga::cmaes::Unpack(island.cmaes_state(), n)
               : absl::StatusOr<ga::cmaes::State>(absl::DataLossError("no gene count"));
    if (!cmaes.ok()) {
      search.set_unreadable(true);
      return search;
    }
    summary.set_lambda(cmaes->lambda);
    summary.set_sigma(cmaes->sigma);
    summary.set_restarts(cmaes->restarts);
    return search;
  }
  return search;  // the GA's
}

}  // namespace

void FillIslandSearch(v1::GenerationRecord& generation) {
  for (v1::IslandStats& island : *generation.mutable_islands()) {
    *island.mutable_search() = Summary(island);
  }
}

}  // namespace pumatune::server
