#pragma once

#include <vector>

#include "absl/types/span.h"

namespace pumatune::ga {

// SPEC 5.2, MATLAB fitscalingrank: rank 1 = best, raw = 1 / sqrt(rank),
// expectation = n_parents * raw / sum(raw). Tied scores get distinct consecutive ranks in
// index order (MATLAB's stable sort), so equal scores may get different expectations.
// Returns one expectation per entry of `scores`; they sum to n_parents.
std::vector<double> RankScaling(absl::Span<const double> scores, int n_parents);

}  // namespace pumatune::ga
