#pragma once

namespace pumatune::ga {

// SPEC 5.1 (MATLAB ga): nX = round(CF * (N - E)), nM = N - E - nX, nP = 2 nX + nM.
// round is half away from zero, as MATLAB's.
struct ChildCounts {
  int elites = 0;
  int crossover = 0;
  int mutation = 0;
  int parents = 0;
};

ChildCounts CountChildren(int population_size, int elite_count, double crossover_fraction);

}  // namespace pumatune::ga
