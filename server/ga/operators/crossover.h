#pragma once

#include "absl/types/span.h"
#include "server/ga/random.h"

namespace pumatune::ga {

// SPEC 5.4, MATLAB crossoverscattered: one child per pair of parents, each gene from
// parent_a or parent_b with probability 1/2 (one uniform draw per gene).
void ScatteredCrossover(absl::Span<const double> parent_a, absl::Span<const double> parent_b,
                        Stream& stream, absl::Span<double> child);

}  // namespace pumatune::ga
