#pragma once

#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "server/ga/cmaes/cmaes.h"
#include "server/ga/island_algorithm.h"
#include "server/ga/options.h"
#include "server/ga/population/state.h"
#include "server/ga/problem.h"

namespace pumatune::ga {

// A CMA-ES island of the archipelago (engine.h), on the unit box of the genes (unit_box.h).
//
// Generation 0 evaluates N individuals as a GA island does (uniform or given rows); the
// distribution then starts at their best, with sigma0 and C = I. Each later generation:
//   1. restarts the distribution if a criterion of cmaes::RestartReason holds (IPOP: lambda
//      grows by population_growth up to max_restarts times, later restarts keep lambda);
//   2. samples lambda points into slots 0..lambda-1 and copies the island's best so far into
//      slot lambda (so the job's best is never lost: CMA-ES itself is not elitist);
//   3. after scoring, migration copies migrants over the worst slots as on a GA island;
//   4. updates the distribution from slots 0..lambda-1, where migrants and samples mirrored into
//      the box count as injected solutions (Hansen 2011, arXiv:1110.4181): their steps are
//      clipped in the Mahalanobis norm, so a migrant pulls the mean in proportion to its rank
//      among the samples without blowing up sigma or C;
//   5. slot lambda takes the best of the island if that is better than it.
// It trusts its best (trusted_slots.h).

// The island's distribution, and while a generation is out, which of its samples were mirrored
// into the box (step 4 counts them as injected).
class CmaesIslandState final : public AlgorithmState {
 public:
  CmaesIslandState(cmaes::State state, std::vector<bool> mirrored)
      : cmaes(std::move(state)), repaired(std::move(mirrored)) {}
  std::vector<double> Pack() const override { return cmaes::Pack(cmaes); }
  SearchSummary Summary() const override {
    return CmaesSummary{cmaes.lambda, cmaes.sigma, cmaes.restarts};
  }

  const cmaes::State cmaes;
  const std::vector<bool> repaired;
};

// The distribution of a CMA-ES island, nullptr for an island of another algorithm.
const cmaes::State* CmaesOf(const IslandState& island);

// What CmaesIslandState::Pack wrote, for n genes (cmaes::Unpack).
absl::StatusOr<std::shared_ptr<const AlgorithmState>> UnpackCmaesIsland(
    absl::Span<const double> packed, int n);

class CmaesIsland final : public IslandAlgorithm {
 public:
  using IslandAlgorithm::IslandAlgorithm;

  // Steps 1 and 2 for generation >= 1.
  IslandOffspring Next(const IslandState& cur, int island, int generation) const override;
  std::vector<int> Trusted(const IslandState& scored, int island, int generation) const override;
  // Generation 0: the distribution starts at the island's best. Later: steps 4 and 5.
  void Migrated(IslandState& island, int island_index, int generation) const override;
  absl::Status CheckState(const IslandState& island, int island_index) const override;
  // N after generation 0, lambda + 1 after the others.
  int Size(const IslandState& island, int generation) const override;
};

}  // namespace pumatune::ga
