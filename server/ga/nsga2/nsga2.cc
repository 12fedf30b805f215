#include "server/ga/nsga2/nsga2.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "absl/strings/str_format.h"
#include "server/ga/nsga2/variation.h"
#include "server/ga/random.h"

namespace pumatune::ga {
namespace {

absl::Status ValidateIndex(const char* name, double value) {
  if (std::isfinite(value) && value > 0.0) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrFormat("nsga2.%s must be finite and > 0, got %g", name, value));
}

absl::Status ValidateProbability(const char* name, double value) {
  if (value >= 0.0 && value <= 1.0) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrFormat("nsga2.%s must be in [0, 1], got %g", name, value));
}

}  // namespace

absl::Status Validate(const Nsga2Options& options) {
  if (absl::Status s = ValidateIndex("eta_c", options.eta_c); !s.ok()) return s;
  if (absl::Status s = ValidateIndex("eta_m", options.eta_m); !s.ok()) return s;
  if (absl::Status s = ValidateProbability("crossover_probability", options.crossover_probability);
      !s.ok()) {
    return s;
  }
  return ValidateProbability("mutation_probability", options.mutation_probability);
}

std::vector<double> Offspring(absl::Span<const double> parents, const Ranking& ranking,
                              absl::Span<const double> lb, absl::Span<const double> ub,
                              const Nsga2Options& options, uint64_t seed, int island,
                              int generation) {
  const size_t n = lb.size();
  const size_t population = ranking.rank.size();
  assert(n >= 1 && ub.size() == n && parents.size() == population * n);
  const double mutation_probability =
      options.mutation_probability > 0.0 ? options.mutation_probability : 1.0 / n;
  Stream selection(seed, island, generation, Purpose::kNsgaSelection);
  Stream crossover(seed, island, generation, Purpose::kNsgaCrossover);
  Stream mutation(seed, island, generation, Purpose::kNsgaMutation);

  std::vector<double> children(population * n);
  std::vector<double> pair(2 * n);
  const absl::Span<double> first = absl::MakeSpan(pair).first(n);
  const absl::Span<double> second = absl::MakeSpan(pair).last(n);
  for (size_t c = 0; c < population; c += 2) {
    const absl::Span<const double> a =
        parents.subspan(CrowdedTournament(ranking, selection) * n, n);
    const absl::Span<const double> b =
        parents.subspan(CrowdedTournament(ranking, selection) * n, n);
    if (crossover.Uniform() < options.crossover_probability) {
      SbxCrossover(a, b, lb, ub, options.eta_c, crossover, first, second);
    } else {
      std::copy(a.begin(), a.end(), first.begin());
      std::copy(b.begin(), b.end(), second.begin());
    }
    const size_t kept = std::min<size_t>(2, population - c);
    for (size_t i = 0; i < kept; ++i) {
      const absl::Span<double> child = absl::MakeSpan(children).subspan((c + i) * n, n);
      std::copy(pair.begin() + i * n, pair.begin() + (i + 1) * n, child.begin());
      PolynomialMutation(lb, ub, options.eta_m, mutation_probability, mutation, child);
    }
  }
  return children;
}

std::vector<int> Survivors(absl::Span<const double> objectives, int n_objectives, int n,
                           absl::Span<const double> violations) {
  const Fronts sorted = NonDominatedSort(objectives, n_objectives, violations);
  assert(n >= 0 && static_cast<size_t>(n) <= sorted.rank.size());
  std::vector<int> survivors;
  survivors.reserve(n);
  for (const std::vector<int>& front : sorted.fronts) {
    const size_t room = n - survivors.size();
    if (room == 0) break;
    if (front.size() <= room) {
      survivors.insert(survivors.end(), front.begin(), front.end());
      continue;
    }
    std::vector<int> rest = front;
    while (rest.size() > room) {
      const std::vector<double> distance = CrowdingDistance(objectives, n_objectives, rest);
      // The last of the least distances: ties keep the lower index.
      const auto least = std::min_element(distance.rbegin(), distance.rend());
      rest.erase(rest.begin() + (distance.rend() - least - 1));
    }
    survivors.insert(survivors.end(), rest.begin(), rest.end());
  }
  return survivors;
}

}  // namespace pumatune::ga
