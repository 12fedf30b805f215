#include "server/ga/operators/counts.h"

#include <cmath>

namespace pumatune::ga {

ChildCounts CountChildren(int population_size, int elite_count, double crossover_fraction) {
  ChildCounts c;
  c.elites = elite_count;
  c.crossover = static_cast<int>(std::round(crossover_fraction * (population_size - elite_count)));
  c.mutation = population_size - elite_count - c.crossover;
  c.parents = 2 * c.crossover + c.mutation;
  return c;
}

}  // namespace pumatune::ga
