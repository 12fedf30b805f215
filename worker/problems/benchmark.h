// The benchmark problems of pumatune.v1.BenchmarkProblem: near-zero-cost fitness functions for
// tests and for measuring the service's capacity. Both have their minimum 0 at x = 0.
#pragma once

#include "absl/types/span.h"

namespace pumatune::problems {

// Rastrigin: f(x) = 10 n + Σ_i (x_i² − 10 cos(2π x_i)).
double Rastrigin(absl::Span<const double> x);

// Sphere: f(x) = Σ_i x_i².
double Sphere(absl::Span<const double> x);

}  // namespace pumatune::problems
