#include "server/ga/operators/creation.h"

#include <cassert>

namespace pumatune::ga {

void UniformCreation(absl::Span<const double> lb, absl::Span<const double> ub, Stream& stream,
                     absl::Span<double> genome) {
  assert(lb.size() == genome.size() && ub.size() == genome.size());
  for (size_t j = 0; j < genome.size(); ++j) {
    genome[j] = lb[j] + stream.Uniform() * (ub[j] - lb[j]);
  }
}

}  // namespace pumatune::ga
