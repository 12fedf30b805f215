#pragma once

#include <vector>

#include "absl/types/span.h"

namespace pumatune::ga {

// Indices of `scores` from best (lowest) to worst; ties by index, as MATLAB's stable sort.
// This order gives the elites (SPEC 5.1), the ranks (5.2) and the migrants (5 Islands).
std::vector<int> SortByScore(absl::Span<const double> scores);

}  // namespace pumatune::ga
