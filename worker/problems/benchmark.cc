#include "worker/problems/benchmark.h"

#include <cmath>
#include <numbers>

namespace pumatune::problems {

double Rastrigin(absl::Span<const double> x) {
  double f = 10.0 * static_cast<double>(x.size());
  for (double xi : x) f += xi * xi - 10.0 * std::cos(2.0 * std::numbers::pi * xi);
  return f;
}

double Sphere(absl::Span<const double> x) {
  double f = 0;
  for (double xi : x) f += xi * xi;
  return f;
}

std::array<double, 2> Zdt1(absl::Span<const double> x) {
  double sum = 0;
  for (size_t i = 1; i < x.size(); ++i) sum += x[i];
  const double g = 1.0 + 9.0 * sum / static_cast<double>(x.size() - 1);
  return {x[0], g * (1.0 - std::sqrt(x[0] / g))};
}

}  // namespace pumatune::problems
