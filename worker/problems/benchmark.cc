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

}  // namespace pumatune::problems
