// The benchmark problems of pumatune.v1.BenchmarkProblem: near-zero-cost fitness functions for
// tests and for measuring the service's capacity. Rastrigin and sphere have their minimum 0 at
// x = 0; ZDT1 is a two-objective problem for NSGA-II jobs.
#pragma once

#include <array>

#include "absl/types/span.h"

namespace pumatune::problems {

// Rastrigin: f(x) = 10 n + Σ_i (x_i² − 10 cos(2π x_i)).
double Rastrigin(absl::Span<const double> x);

// Sphere: f(x) = Σ_i x_i².
double Sphere(absl::Span<const double> x);

// ZDT1 (Zitzler, Deb, Thiele 2000, "Comparison of multiobjective evolutionary algorithms:
// empirical results", Evol. Comput. 8), x in [0, 1]^n, n >= 2: f1 = x_1,
// g = 1 + 9 Σ_{i>=2} x_i / (n − 1), f2 = g (1 − sqrt(f1 / g)). Its Pareto front is
// f2 = 1 − sqrt(f1), f1 in [0, 1] (g = 1). Returns {f1, f2}, the order of kZdt1Objectives.
std::array<double, 2> Zdt1(absl::Span<const double> x);
inline constexpr std::array<const char*, 2> kZdt1Objectives = {"f1", "f2"};

}  // namespace pumatune::problems
