#include "server/ga/operators/crossover.h"

#include <cassert>

namespace pumatune::ga {

void ScatteredCrossover(absl::Span<const double> parent_a, absl::Span<const double> parent_b,
                        Stream& stream, absl::Span<double> child) {
  assert(parent_a.size() == child.size() && parent_b.size() == child.size());
  for (size_t j = 0; j < child.size(); ++j) {
    child[j] = stream.Uniform() < 0.5 ? parent_a[j] : parent_b[j];
  }
}

}  // namespace pumatune::ga
