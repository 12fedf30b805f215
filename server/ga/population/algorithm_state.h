// What an island's algorithm (island_algorithm.h) keeps of an island beyond its population.
#pragma once

#include <variant>
#include <vector>

namespace pumatune::ga {

struct CmaesSummary;
// What the CLI and the dashboard show of an island's search: nothing (the GA's), or CMA-ES's.
using SearchSummary = std::variant<std::monostate, CmaesSummary>;

// An algorithm's own state of one island beyond its population (CMA-ES's distribution, say).
// Immutable once made, so islands and states that share it copy the pointer.
class AlgorithmState {
 public:
  virtual ~AlgorithmState() = default;
  // Bit-exact, as the store keeps it (generations.algorithm_state, SCHEMA.md); read back by the
  // island's algorithm (island_algorithms.h UnpackAlgorithmState).
  virtual std::vector<double> Pack() const = 0;
  virtual SearchSummary Summary() const = 0;
};

// CMA-ES's population size λ, step size σ (on the unit box) and restarts so far.
struct CmaesSummary {
  int lambda = 0;
  double sigma = 0.0;
  int restarts = 0;
};

}  // namespace pumatune::ga
