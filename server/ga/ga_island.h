#pragma once

#include <memory>
#include <vector>

#include "server/ga/island_algorithm.h"
#include "server/ga/options.h"
#include "server/ga/population/state.h"
#include "server/ga/problem.h"

namespace pumatune::ga {

// The next population of GA island `island` (SPEC 5, MATLAB ga): the elite_count best of `cur`
// keep their scores in slots 0..E-1; slots E..N-1 are crossover then mutation children of
// parents chosen by rank scaling and stochastic uniform selection, unscored. A pure function
// of (seed, island, generation, cur).
IslandState GaOffspring(const Problem& problem, const Options& options, const IslandState& cur,
                        int island, int generation);

// MATLAB ga's island: N individuals, GaOffspring each generation, no state beyond the
// population and its adaptive-feasible step size; it trusts its elites.
class GaIsland final : public IslandAlgorithm {
 public:
  using IslandAlgorithm::IslandAlgorithm;

  IslandOffspring Next(const IslandState& cur, int island, int generation) const override;
  std::vector<int> Trusted(const IslandState& scored, int island, int generation) const override;
};

}  // namespace pumatune::ga
