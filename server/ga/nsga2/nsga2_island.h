#pragma once

#include <memory>
#include <vector>

#include "absl/types/span.h"
#include "server/ga/island_algorithm.h"
#include "server/ga/options.h"
#include "server/ga/population/state.h"
#include "server/ga/problem.h"

namespace pumatune::ga {

// An NSGA-II island of the archipelago (engine.h; Deb, Pratap, Agarwal, Meyarivan 2002). Its N
// individuals are the survivors of the last generation, stored front by front, so slot 0 is in
// the first front and the last slots are the most crowded of the last front kept. Objective
// vectors and violations come from each individual's diagnostics through
// Options::multi_objective, so the island needs no state beyond its population to resume.
//
// Generation 0 scores N individuals (uniform or given rows) and orders them by Survivors. Each
// later generation:
//   1. ranks the N survivors (RankAndCrowd, constrained by their violations);
//   2. puts them in slots 0..N-1 and N children of nsga2.h's IslandOffspring in slots N..2N-1,
//      unscored;
//   3. after scoring, keeps N of the 2N by Survivors, in its order (TellNsga2Island);
//   4. migration (ranked) copies the first slots of the neighbour over the last slots.
// Every survivor is an elite, so it trusts them all (trusted_slots.h).

// One individual's objective vector (multi_objective.count values) and violation from its
// diagnostics; a NaN or infinity becomes the largest double, the worst value sorting can rank.
void ObjectiveVector(const MultiObjective& multi_objective, absl::Span<const double> diagnostics,
                     absl::Span<double> f, double& violation);

// The objective vectors (size x count, row-major) and violations of an island's individuals.
struct IslandObjectives {
  std::vector<double> f;
  std::vector<double> violation;
};
IslandObjectives ComputeObjectives(const MultiObjective& multi_objective,
                                   const IslandState& island);

// Steps 1 and 2 for generation >= 1; a pure function of (seed, island, generation, cur).
IslandState Nsga2Offspring(const Problem& problem, const Options& options, const IslandState& cur,
                           int island, int generation);

// Step 3 (and generation 0's ordering): `next` keeps options.population_size individuals.
void TellNsga2Island(const Options& options, IslandState& next);

class Nsga2Island final : public IslandAlgorithm {
 public:
  using IslandAlgorithm::IslandAlgorithm;

  IslandOffspring Next(const IslandState& cur, int island, int generation) const override;
  // The survivors of Scored: the slots whose ids it keeps.
  std::vector<int> Trusted(const IslandState& scored, int island, int generation) const override;
  void Scored(IslandState& scored) const override { TellNsga2Island(*options_, scored); }
  bool ranked() const override { return true; }
};

}  // namespace pumatune::ga
