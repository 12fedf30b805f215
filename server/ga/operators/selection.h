#pragma once

#include <vector>

#include "absl/types/span.h"

namespace pumatune::ga {

// SPEC 5.3, MATLAB selectionstochunif: lay the cumulative expectations on a line, walk it
// with n_parents equal steps of sum(expectation) / n_parents (= 1 after rank scaling) from
// position start * step, start in [0, 1), and pick the individual under each position.
// Returns n_parents indices in line order; the caller shuffles them.
std::vector<int> StochasticUniform(absl::Span<const double> expectation, int n_parents,
                                   double start);

}  // namespace pumatune::ga
