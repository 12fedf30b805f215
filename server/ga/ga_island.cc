#include "server/ga/ga_island.h"

#include <algorithm>
#include <vector>

#include "server/ga/operators/counts.h"
#include "server/ga/operators/crossover.h"
#include "server/ga/operators/mutation.h"
#include "server/ga/operators/ranking.h"
#include "server/ga/operators/scaling.h"
#include "server/ga/operators/selection.h"
#include "server/ga/population/ids.h"
#include "server/ga/population/rows.h"
#include "server/ga/random.h"
#include "server/ga/trusted_slots.h"

namespace pumatune::ga {

IslandState GaOffspring(const Problem& problem, const Options& options, const IslandState& cur,
                        int island, int generation) {
  const int n = problem.n_genes();
  const int pop = options.population_size;
  const ChildCounts counts = CountChildren(pop, options.elite_count, options.crossover_fraction);
  const uint64_t seed = options.seed;
  IslandState next = EmptyIsland(pop, n);
  next.best_history = cur.best_history;
  const std::vector<double>& hist = cur.best_history;
  next.step_size = generation > 2 ? AdaptiveStepSize(cur.step_size, generation,
                                                     hist[generation - 1], hist[generation - 2])
                                  : 1.0;

  const std::vector<int> order = SortByScore(cur.scores);
  for (int e = 0; e < counts.elites; ++e) CopyIndividual(cur, order[e], next, e, n);

  const std::vector<double> expectation = RankScaling(cur.scores, counts.parents);
  Stream selection(seed, island, generation, Purpose::kSelection);
  std::vector<int> parents = StochasticUniform(expectation, counts.parents, selection.Uniform());
  Stream shuffle(seed, island, generation, Purpose::kShuffle);
  Shuffle(absl::MakeSpan(parents), shuffle);

  Stream crossover(seed, island, generation, Purpose::kCrossover);
  for (int c = 0; c < counts.crossover; ++c) {
    ScatteredCrossover(Row(cur, parents[2 * c], n), Row(cur, parents[2 * c + 1], n), crossover,
                       Row(next, counts.elites + c, n));
  }
  Stream mutation(seed, island, generation, Purpose::kMutation);
  for (int c = 0; c < counts.mutation; ++c) {
    const absl::Span<const double> parent = Row(cur, parents[2 * counts.crossover + c], n);
    const absl::Span<double> child = Row(next, counts.elites + counts.crossover + c, n);
    if (options.mutation.kind == MutationKind::kGaussian) {
      GaussianMutation(parent, problem.lb(), problem.ub(), options.mutation, generation,
                       options.stopping.generations, mutation, child);
    } else {
      AdaptiveFeasibleMutation(parent, problem.lb(), problem.ub(), next.step_size, mutation, child);
    }
  }
  for (int i = counts.elites; i < pop; ++i) next.ids[i] = MakeId(island, generation, i);
  return next;
}

IslandOffspring GaIsland::Next(const IslandState& cur, int island, int generation) const {
  return {GaOffspring(*problem_, *options_, cur, island, generation), options_->elite_count,
          options_->population_size};
}

std::vector<int> GaIsland::Trusted(const IslandState& scored, int /*island*/,
                                   int generation) const {
  return BestTrusted(*options_, generation, scored, std::max(options_->elite_count, 1));
}

}  // namespace pumatune::ga
