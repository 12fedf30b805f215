#include "server/ga/operators/mutation.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace pumatune::ga {
namespace {

// BoundHandling::kResample for one gene.
double ResampleGene(double parent, double sigma, double lb, double ub, Stream& stream) {
  for (int draw = 0; draw < kMaxResampleDraws; ++draw) {
    const double x = parent + sigma * stream.Normal();
    if (x >= lb && x <= ub) return x;
  }
  // std::min guards against lb + u * (ub - lb) rounding above ub.
  return std::min(lb + stream.Uniform() * (ub - lb), ub);
}

double MutateGene(double parent, double sigma, double lb, double ub, BoundHandling bounds,
                  Stream& stream) {
  if (bounds == BoundHandling::kResample) return ResampleGene(parent, sigma, lb, ub, stream);
  const double x = parent + sigma * stream.Normal();
  return bounds == BoundHandling::kReflect ? ReflectIntoBounds(x, lb, ub) : std::clamp(x, lb, ub);
}

}  // namespace

double ReflectIntoBounds(double x, double lb, double ub) {
  assert(lb <= ub);
  if (lb == ub) return lb;
  const double period = 2.0 * (ub - lb);
  const double d = std::fmod(std::abs(x - lb), period);
  // std::min guards against lb + d rounding above ub.
  return std::min(lb + std::min(d, period - d), ub);
}

void GaussianMutation(absl::Span<const double> parent, absl::Span<const double> lb,
                      absl::Span<const double> ub, const MutationOptions& options, int generation,
                      int generations, Stream& stream, absl::Span<double> child) {
  assert(parent.size() == child.size() && lb.size() == child.size() && ub.size() == child.size());
  const double factor =
      options.scale * (1.0 - options.shrink * static_cast<double>(generation) / generations);
  for (size_t j = 0; j < child.size(); ++j) {
    child[j] =
        MutateGene(parent[j], factor * (ub[j] - lb[j]), lb[j], ub[j], options.bounds, stream);
  }
}

double AdaptiveStepSize(double step_size, int generation, double best_previous,
                        double best_before_previous) {
  if (generation <= 2) return 1.0;
  if (best_previous < best_before_previous) return std::min(1.0, step_size * 4.0);
  return std::max(std::sqrt(std::numeric_limits<double>::epsilon()), step_size / 4.0);
}

void AdaptiveFeasibleMutation(absl::Span<const double> parent, absl::Span<const double> lb,
                              absl::Span<const double> ub, double step_size, Stream& stream,
                              absl::Span<double> child) {
  assert(child.size() == parent.size() && lb.size() == parent.size() && ub.size() == parent.size());
  std::copy(parent.begin(), parent.end(), child.begin());
  std::vector<int> free;
  for (size_t j = 0; j < parent.size(); ++j) {
    if (ub[j] > lb[j]) free.push_back(static_cast<int>(j));
  }
  const int n = static_cast<int>(free.size());
  if (n == 0) return;
  std::vector<double> z(n);
  for (int f = 0; f < n; ++f) {
    const int j = free[f];
    z[f] = (parent[j] - lb[j]) / (ub[j] - lb[j]);
  }

  const int p = static_cast<int>(std::lround(1.0 / std::sqrt(step_size)));
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  Shuffle(absl::MakeSpan(perm), stream);
  // directions[c] is a column of the permuted basis, then the tangent cone.
  std::vector<std::vector<double>> directions(n, std::vector<double>(n, 0.0));
  for (int c = 0; c < n; ++c) {
    for (int r = 0; r < n; ++r) {
      double entry = 0.0;
      if (r == c) {
        entry = stream.Uniform() < 0.5 ? -p : p;
      } else if (r > c && p > 1) {
        entry = static_cast<double>(static_cast<int>(stream.Below(2 * p - 1)) - (p - 1));
      }
      directions[perm[c]][perm[r]] = entry;
    }
  }
  for (int f = 0; f < n; ++f) {
    if (z[f] <= 0.0 || z[f] >= 1.0) {
      std::vector<double> e(n, 0.0);
      e[f] = 1.0;
      directions.push_back(std::move(e));
    }
  }

  const int n_trials = 2 * static_cast<int>(directions.size());
  std::vector<int> order(n_trials);
  std::iota(order.begin(), order.end(), 0);
  Shuffle(absl::MakeSpan(order), stream);
  std::vector<double> trial(n);
  for (int t : order) {
    const std::vector<double>& d = directions[t / 2];
    const double sign = t % 2 == 0 ? 1.0 : -1.0;
    bool feasible = true;
    for (int f = 0; f < n && feasible; ++f) {
      trial[f] = z[f] + step_size * sign * d[f];
      feasible = trial[f] >= 0.0 && trial[f] <= 1.0;
    }
    if (feasible) {
      for (int f = 0; f < n; ++f) {
        const int j = free[f];
        child[j] = std::clamp(lb[j] + trial[f] * (ub[j] - lb[j]), lb[j], ub[j]);
      }
      return;
    }
  }
}

}  // namespace pumatune::ga
