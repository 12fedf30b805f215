#include "server/ga/options.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_format.h"
#include "server/ga/hybrid_polish.h"
#include "server/ga/island_algorithms.h"
#include "server/ga/population/ids.h"

namespace pumatune::ga {
namespace {

bool InUnitInterval(double v) { return v >= 0.0 && v <= 1.0; }

absl::Status Invalid(const absl::FormatSpec<const char*, double>& format, const char* name,
                     double value) {
  return absl::InvalidArgumentError(absl::StrFormat(format, name, value));
}

absl::Status ValidateInitialPopulation(const Options& o, const Problem& problem) {
  const std::vector<double>& rows = o.initial_population;
  const size_t n = static_cast<size_t>(problem.n_genes());
  if (rows.size() % n != 0) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "initial_population must hold whole rows of %d genes, got %d values", n, rows.size()));
  }
  const size_t n_rows = rows.size() / n;
  const size_t capacity = static_cast<size_t>(o.islands) * o.population_size;
  if (n_rows > capacity) {
    return absl::InvalidArgumentError(
        absl::StrFormat("initial_population must have at most islands * population_size = %d "
                        "rows, got %d",
                        capacity, n_rows));
  }
  for (size_t r = 0; r < n_rows; ++r) {
    for (size_t j = 0; j < n; ++j) {
      const double v = rows[r * n + j];
      const Gene& g = problem.genes()[j];
      if (!std::isfinite(v) || v < g.lo || v > g.hi) {
        return absl::InvalidArgumentError(
            absl::StrFormat("initial_population row %d gene \"%s\" must be finite in [%g, %g], "
                            "got %g",
                            r, g.name, g.lo, g.hi, v));
      }
    }
  }
  return absl::OkStatus();
}

// NSGA-II islands rank by objective vectors, the others by the scalar fitness: migrants chosen by
// one order would be arbitrary in the other, so an archipelago does not mix them. The polish
// improves one scalar best, which is not what a Pareto front asks for.
absl::Status ValidateMultiObjective(const Options& o) {
  const size_t nsga2 = std::count(o.algorithms.begin(), o.algorithms.end(), Algorithm::kNsga2);
  if (nsga2 == 0) return absl::OkStatus();
  if (nsga2 != o.algorithms.size()) {
    return absl::InvalidArgumentError(
        absl::StrFormat("algorithms must be all nsga2 or have none, got %d nsga2 of %d", nsga2,
                        o.algorithms.size()));
  }
  if (o.multi_objective.count < 2 || !o.multi_objective.objectives) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "multi_objective must have at least 2 objectives with nsga2 islands, got %d",
        o.multi_objective.count));
  }
  if (o.polish.budget_fraction > 0.0) {
    return Invalid("%s must be 0 with nsga2 islands, got %g", "polish.budget_fraction",
                   o.polish.budget_fraction);
  }
  return Validate(o.multi_objective.nsga2);
}

}  // namespace

absl::Status Options::Validate(const Options& o, const Problem& problem) {
  if (o.islands < 1 || o.islands > kMaxIslands) {
    return Invalid("%s must be in [1, 65535], got %g", "islands", o.islands);
  }
  if (o.population_size < 2 || o.population_size > kMaxPopulation) {
    return Invalid("%s must be in [2, 16777215], got %g", "population_size", o.population_size);
  }
  if (o.elite_count < 0 || o.elite_count >= o.population_size) {
    return absl::InvalidArgumentError(
        absl::StrFormat("elite_count must be in [0, population_size - 1 = %d], got %d",
                        o.population_size - 1, o.elite_count));
  }
  if (!InUnitInterval(o.crossover_fraction)) {
    return Invalid("%s must be in [0, 1], got %g", "crossover_fraction", o.crossover_fraction);
  }
  if (!std::isfinite(o.mutation.scale) || o.mutation.scale < 0.0) {
    return Invalid("%s must be finite and >= 0, got %g", "mutation.scale", o.mutation.scale);
  }
  if (!InUnitInterval(o.mutation.shrink)) {
    return Invalid("%s must be in [0, 1], got %g", "mutation.shrink", o.mutation.shrink);
  }
  if (o.mutation.kind == MutationKind::kAdaptiveFeasible &&
      o.mutation.bounds != BoundHandling::kClip) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "mutation.bounds must be clip with mutation.kind adaptive-feasible, whose children never "
        "leave the bounds, got %s",
        o.mutation.bounds == BoundHandling::kReflect ? "reflect" : "resample"));
  }
  if (o.migration.interval < 1) {
    return Invalid("%s must be >= 1, got %g", "migration.interval", o.migration.interval);
  }
  if (!InUnitInterval(o.migration.fraction)) {
    return Invalid("%s must be in [0, 1], got %g", "migration.fraction", o.migration.fraction);
  }
  if (o.migration.lag < 1 || o.migration.lag > kMaxLag) {
    return absl::InvalidArgumentError(
        absl::StrFormat("migration.lag must be in [1, %d], got %d", kMaxLag, o.migration.lag));
  }
  if (o.migration.direction == MigrationDirection::kBoth &&
      2 * std::round(o.migration.fraction * o.population_size) > o.population_size) {
    return Invalid("%s must be <= 0.5 with direction both (two neighbours), got %g",
                   "migration.fraction", o.migration.fraction);
  }
  if (o.stopping.generations < 1 || o.stopping.generations > kMaxGenerations) {
    return Invalid("%s must be in [1, 16777215], got %g", "stopping.generations",
                   o.stopping.generations);
  }
  if (o.stopping.stall_generations < 1) {
    return Invalid("%s must be >= 1, got %g", "stopping.stall_generations",
                   o.stopping.stall_generations);
  }
  if (!(o.stopping.function_tolerance >= 0.0)) {
    return Invalid("%s must be >= 0, got %g", "stopping.function_tolerance",
                   o.stopping.function_tolerance);
  }
  if (std::isnan(o.stopping.fitness_limit)) {
    return Invalid("%s must not be NaN, got %g", "stopping.fitness_limit",
                   o.stopping.fitness_limit);
  }
  if (o.stopping.max_time <= absl::ZeroDuration()) {
    return absl::InvalidArgumentError(absl::StrFormat("stopping.max_time must be > 0, got %s",
                                                      absl::FormatDuration(o.stopping.max_time)));
  }
  if (!o.algorithms.empty() && o.algorithms.size() != static_cast<size_t>(o.islands)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("algorithms must be empty (all ga) or name one per island (%d), got %d",
                        o.islands, o.algorithms.size()));
  }
  for (const Algorithm algorithm : o.algorithms) {
    if (absl::Status s = ValidateAlgorithmOptions(algorithm, o, problem.n_genes()); !s.ok()) {
      return s;
    }
  }
  if (absl::Status s = ValidateMultiObjective(o); !s.ok()) return s;
  if (absl::Status s = ValidatePolish(o.polish); !s.ok()) return s;
  return ValidateInitialPopulation(o, problem);
}

Options PaperPreset() {
  Options o;
  o.islands = 1;
  return o;
}

}  // namespace pumatune::ga
