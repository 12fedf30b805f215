#include "server/ga/unit_box.h"

#include <algorithm>

namespace pumatune::ga {

void ToUnit(const Problem& problem, absl::Span<const double> x, absl::Span<double> u) {
  const int n = problem.n_genes();
  for (size_t i = 0; i < x.size(); ++i) {
    const int j = static_cast<int>(i % n);
    const double width = problem.ub()[j] - problem.lb()[j];
    u[i] = width > 0.0 ? (x[i] - problem.lb()[j]) / width : 0.0;
  }
}

void FromUnit(const Problem& problem, absl::Span<const double> u, absl::Span<double> x) {
  const int n = problem.n_genes();
  for (size_t i = 0; i < u.size(); ++i) {
    const int j = static_cast<int>(i % n);
    const double lb = problem.lb()[j], ub = problem.ub()[j];
    // The mirrored u is in [0, 1]; min() keeps x <= ub where lb + u * width rounds above it.
    x[i] = std::min(ub, lb + u[i] * (ub - lb));
  }
}

}  // namespace pumatune::ga
