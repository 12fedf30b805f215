#pragma once

#include "absl/types/span.h"
#include "server/ga/problem.h"

namespace pumatune::ga {

// The unit box of the genes, where CMA-ES (cmaes/cmaes_island.h) and the hybrid polish
// (hybrid_polish.h) search: u_j = (x_j - lb_j) / (ub_j - lb_j) of the search-space gene x_j
// (u_j = 0 for a fixed gene, lb_j = ub_j), so one step size fits genes of any range. Row by row.
void ToUnit(const Problem& problem, absl::Span<const double> x, absl::Span<double> u);
void FromUnit(const Problem& problem, absl::Span<const double> u, absl::Span<double> x);

}  // namespace pumatune::ga
