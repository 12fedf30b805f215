#include "server/ga/nsga2/nsga2_island.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "absl/container/flat_hash_set.h"
#include "server/ga/fitness_cache.h"
#include "server/ga/nsga2/nsga2.h"
#include "server/ga/nsga2/sorting.h"
#include "server/ga/population/ids.h"
#include "server/ga/population/rows.h"

namespace pumatune::ga {

void ObjectiveVector(const MultiObjective& multi_objective, absl::Span<const double> diagnostics,
                     absl::Span<double> f, double& violation) {
  constexpr double kWorst = std::numeric_limits<double>::max();
  multi_objective.objectives(diagnostics, f, violation);
  for (double& v : f) {
    if (!std::isfinite(v)) v = kWorst;
  }
  if (!(violation >= 0.0) || std::isinf(violation)) violation = kWorst;
}

IslandObjectives ComputeObjectives(const MultiObjective& multi_objective,
                                   const IslandState& island) {
  const int m = multi_objective.count;
  IslandObjectives out{std::vector<double>(static_cast<size_t>(island.size()) * m),
                       std::vector<double>(island.size())};
  for (int i = 0; i < island.size(); ++i) {
    ObjectiveVector(multi_objective, island.diagnostics[i],
                    absl::MakeSpan(out.f).subspan(static_cast<size_t>(i) * m, m), out.violation[i]);
  }
  return out;
}

IslandState Nsga2Offspring(const Problem& problem, const Options& options, const IslandState& cur,
                           int island, int generation) {
  const int n = problem.n_genes();
  const int pop = cur.size();
  const IslandObjectives objectives = ComputeObjectives(options.multi_objective, cur);
  const Ranking ranking =
      RankAndCrowd(objectives.f, options.multi_objective.count, objectives.violation);
  const std::vector<double> children =
      Offspring(cur.genomes, ranking, problem.lb(), problem.ub(), options.multi_objective.nsga2,
                options.seed, island, generation);
  IslandState next = EmptyIsland(2 * pop, n);
  next.best_history = cur.best_history;
  for (int i = 0; i < pop; ++i) CopyIndividual(cur, i, next, i, n);
  std::copy(children.begin(), children.end(), next.genomes.begin() + static_cast<size_t>(pop) * n);
  for (int i = pop; i < 2 * pop; ++i) next.ids[i] = MakeId(island, generation, i - pop);
  return next;
}

void TellNsga2Island(const Options& options, IslandState& next) {
  const int n = static_cast<int>(next.genomes.size()) / next.size();
  const int m = options.multi_objective.count;
  const int pop = options.population_size;
  const IslandObjectives objectives = ComputeObjectives(options.multi_objective, next);
  // A genome met before (a child that copies its parent, say) competes only when there are
  // fewer than N distinct ones, as pymoo's eliminate_duplicates: copies would crowd the front.
  std::vector<int> distinct, copies;
  absl::flat_hash_set<std::string> seen;
  for (int i = 0; i < next.size(); ++i) {
    (seen.insert(FitnessCache::Key(Row(next, i, n))).second ? distinct : copies).push_back(i);
  }
  std::vector<double> f, violation;
  for (int i : distinct) {
    f.insert(f.end(), objectives.f.begin() + static_cast<size_t>(i) * m,
             objectives.f.begin() + static_cast<size_t>(i + 1) * m);
    violation.push_back(objectives.violation[i]);
  }
  std::vector<int> survivors;
  for (int s : Survivors(f, m, std::min<int>(pop, distinct.size()), violation)) {
    survivors.push_back(distinct[s]);
  }
  survivors.insert(survivors.end(), copies.begin(), copies.begin() + (pop - survivors.size()));
  IslandState kept = EmptyIsland(pop, n);
  kept.best_history = std::move(next.best_history);
  for (int s = 0; s < pop; ++s) CopyIndividual(next, survivors[s], kept, s, n);
  next = std::move(kept);
}

IslandOffspring Nsga2Island::Next(const IslandState& cur, int island, int generation) const {
  return {Nsga2Offspring(*problem_, *options_, cur, island, generation), cur.size(),
          2 * cur.size()};
}

std::vector<int> Nsga2Island::Trusted(const IslandState& scored, int /*island*/,
                                      int /*generation*/) const {
  IslandState told = scored;
  TellNsga2Island(*options_, told);
  const absl::flat_hash_set<uint64_t> survivors(told.ids.begin(), told.ids.end());
  std::vector<int> slots;
  for (int i = 0; i < scored.size(); ++i) {
    if (survivors.contains(scored.ids[i])) slots.push_back(i);
  }
  return slots;
}

}  // namespace pumatune::ga
