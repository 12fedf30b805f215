#include "server/ga/operators/selection.h"

#include <cassert>

namespace pumatune::ga {

std::vector<int> StochasticUniform(absl::Span<const double> expectation, int n_parents,
                                   double start) {
  assert(!expectation.empty() && start >= 0.0 && start < 1.0);
  std::vector<double> wheel(expectation.size());
  double total = 0.0;
  for (size_t j = 0; j < expectation.size(); ++j) wheel[j] = total += expectation[j];
  const double step = total / n_parents;
  std::vector<int> parents(n_parents);
  size_t j = 0;
  for (int i = 0; i < n_parents; ++i) {
    const double position = (start + i) * step;
    while (j + 1 < wheel.size() && !(position < wheel[j])) ++j;
    parents[i] = static_cast<int>(j);
  }
  return parents;
}

}  // namespace pumatune::ga
