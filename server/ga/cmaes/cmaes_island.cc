#include "server/ga/cmaes/cmaes_island.h"

#include <algorithm>
#include <utility>

#include "absl/strings/str_format.h"
#include "server/ga/population/ids.h"
#include "server/ga/population/rows.h"
#include "server/ga/random.h"
#include "server/ga/trusted_slots.h"
#include "server/ga/unit_box.h"

namespace pumatune::ga {
namespace {

int BestSlot(const IslandState& island) {
  return static_cast<int>(std::min_element(island.scores.begin(), island.scores.end()) -
                          island.scores.begin());
}

const CmaesIslandState& StateOf(const IslandState& island) {
  return static_cast<const CmaesIslandState&>(*island.algorithm);
}

}  // namespace

const cmaes::State* CmaesOf(const IslandState& island) {
  const auto* state = dynamic_cast<const CmaesIslandState*>(island.algorithm.get());
  return state != nullptr ? &state->cmaes : nullptr;
}

absl::StatusOr<std::shared_ptr<const AlgorithmState>> UnpackCmaesIsland(
    absl::Span<const double> packed, int n) {
  absl::StatusOr<cmaes::State> state = cmaes::Unpack(packed, n);
  if (!state.ok()) return state.status();
  return std::make_shared<const CmaesIslandState>(*std::move(state), std::vector<bool>{});
}

IslandOffspring CmaesIsland::Next(const IslandState& cur, int island, int generation) const {
  const Options& options = *options_;
  const int n = problem_->n_genes();
  cmaes::State s = StateOf(cur).cmaes;
  if (cmaes::RestartReason(options.cmaes, s).has_value()) {
    Stream uniform(options.seed, island, generation, Purpose::kCmaesRestart);
    const bool grow = cmaes::CanRestart(options.cmaes, s);
    cmaes::State restarted = cmaes::Restart(options.cmaes, s, uniform);
    if (!grow) {
      restarted.lambda = s.lambda;
      restarted.restarts = s.restarts;
    }
    s = std::move(restarted);
  }
  const int lambda = s.lambda;
  IslandOffspring out{EmptyIsland(lambda + 1, n), 0, lambda};
  IslandState& next = out.island;
  next.best_history = cur.best_history;

  std::vector<double> u(static_cast<size_t>(lambda) * n);
  Stream normal(options.seed, island, generation, Purpose::kCmaesSample);
  std::vector<bool> repaired;
  cmaes::Sample(s, options.cmaes.repair, normal, absl::MakeSpan(u), repaired);
  FromUnit(*problem_, u, absl::MakeSpan(next.genomes).subspan(0, u.size()));
  for (int i = 0; i < lambda; ++i) next.ids[i] = MakeId(island, generation, i);
  CopyIndividual(cur, BestSlot(cur), next, lambda, n);
  next.algorithm = std::make_shared<const CmaesIslandState>(std::move(s), std::move(repaired));
  return out;
}

std::vector<int> CmaesIsland::Trusted(const IslandState& scored, int /*island*/,
                                      int generation) const {
  return BestTrusted(*options_, generation, scored, 1);
}

void CmaesIsland::Migrated(IslandState& next, int island, int generation) const {
  const int n = problem_->n_genes();
  if (generation == 0) {
    std::vector<double> mean0(n);
    ToUnit(*problem_, Row(next, BestSlot(next), n), absl::MakeSpan(mean0));
    const cmaes::Options& o = options_->cmaes;
    next.algorithm = std::make_shared<const CmaesIslandState>(
        cmaes::Start(o, mean0, cmaes::InitialLambda(o, n)), std::vector<bool>{});
    return;
  }
  const CmaesIslandState& state = StateOf(next);
  const int lambda = next.size() - 1;
  std::vector<bool> injected(lambda);
  for (int i = 0; i < lambda; ++i) {
    injected[i] = state.repaired[i] || next.ids[i] != MakeId(island, generation, i);
  }
  std::vector<double> u(static_cast<size_t>(lambda) * n);
  ToUnit(*problem_, absl::MakeConstSpan(next.genomes).subspan(0, u.size()), absl::MakeSpan(u));
  next.algorithm = std::make_shared<const CmaesIslandState>(
      cmaes::Update(state.cmaes, u, absl::MakeConstSpan(next.scores).subspan(0, lambda), injected),
      std::vector<bool>{});
  const int best = BestSlot(next);
  if (next.scores[best] < next.scores[lambda]) CopyIndividual(next, best, next, lambda, n);
}

absl::Status CmaesIsland::CheckState(const IslandState& island, int island_index) const {
  if (CmaesOf(island) != nullptr) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrFormat("island %d must have a CMA-ES state", island_index));
}

int CmaesIsland::Size(const IslandState& island, int generation) const {
  return generation > 0 ? CmaesOf(island)->lambda + 1 : options_->population_size;
}

}  // namespace pumatune::ga
