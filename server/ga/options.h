#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "absl/status/status.h"
#include "absl/time/time.h"
#include "absl/types/span.h"
#include "server/ga/cmaes/cmaes.h"
#include "server/ga/nsga2/nsga2.h"
#include "server/ga/problem.h"

namespace pumatune::ga {

enum class MutationKind {
  kGaussian,          // MATLAB mutationgaussian (SPEC 5.5), kept in the bounds by `bounds`.
  kAdaptiveFeasible,  // MATLAB mutationadaptfeasible on genes normalised to [0, 1].
};

// Where a gaussian child gene that left [lb, ub] goes; the rules are in operators/mutation.h.
enum class BoundHandling {
  kClip,      // To the bound it crossed, as MATLAB mutationgaussian (SPEC 5.5).
  kReflect,   // Mirrored at the bounds, as often as it overshoots.
  kResample,  // Redrawn up to 10 times, then uniform in [lb, ub].
};

// SPEC 5.5: sigma = scale * (1 - shrink * gen / G) * (ub - lb), per gene, in search space.
struct MutationOptions {
  MutationKind kind = MutationKind::kGaussian;
  double scale = 1.0;
  double shrink = 1.0;
  BoundHandling bounds = BoundHandling::kClip;  // For kGaussian only.
};

enum class MigrationDirection {
  kForward,  // island k -> k + 1 (ring).
  kBoth,     // island k -> k - 1 and k + 1.
};

// SPEC 5 Islands; MATLAB's default interval is 20, ours is 5. With lag L, the migrants that
// islands send at the end of generation s arrive at the end of the receivers' generation
// s + L - 1 (migration.h): L = 1 is MATLAB's, where they arrive at once; a larger L lets an
// island run up to L - 1 generations ahead of its sources (engine.h).
inline constexpr int kMaxLag = 100;
struct MigrationOptions {
  MigrationDirection direction = MigrationDirection::kForward;
  int interval = 5;
  double fraction = 0.2;
  int lag = 1;
};

// How the stall test (stopping.h) scales a change of the best score.
enum class StallTest {
  kMatlab,    // |delta f| / (|f| + 1), MATLAB ga's: an absolute test once |f| << 1.
  kRelative,  // |delta f| / |f|: the same test whatever the scale of f.
};

// SPEC 5 Stopping, with MATLAB's defaults for MaxStallGenerations (50) and FunctionTolerance.
struct StoppingOptions {
  int generations = 20;
  int stall_generations = 50;
  double function_tolerance = 1e-6;
  StallTest stall_test = StallTest::kMatlab;
  double fitness_limit = -std::numeric_limits<double>::infinity();
  absl::Duration max_time = absl::InfiniteDuration();
  int64_t max_evaluations = 0;  // Of State::evaluations; 0: none.
};

// MATLAB ga's HybridFcn: a local search from the best once the islands have stopped on
// generations, max evaluations or stall (hybrid_polish.h).
struct PolishOptions {
  double budget_fraction = 0.0;  // Of the evaluations the islands spent, in [0, 1]; 0: none.
  double initial_mesh = 0.0;     // On the unit box; 0: 0.1 (polish/pattern_search.h).
  double mesh_tolerance = 1e-6;
  bool combined_search = false;  // The search step of polish/pattern_search.h.
};

// What evolves an island's population (engine.h).
enum class Algorithm {
  kGa,     // MATLAB ga (SPEC 5): elites, crossover and mutation over N individuals.
  kCmaes,  // CMA-ES with IPOP restarts (cmaes/cmaes.h), sampling lambda points per generation.
  kNsga2,  // NSGA-II (nsga2/nsga2_island.h) on the objective vectors of MultiObjective.
};

// An individual's objective vector (`f`, MultiObjective::count values, each minimised) and its
// constraint violation (>= 0; 0: feasible), computed from its diagnostics. Must be a pure
// function; a diagnostics vector it cannot read (too short, say) gives the worst values.
using ObjectiveFn = std::function<void(absl::Span<const double> diagnostics, absl::Span<double> f,
                                       double& violation)>;

// What the NSGA-II islands minimise. The scalar fitness still gives the job's best and its
// stopping tests; the Pareto front is the non-dominated set of these vectors.
struct MultiObjective {
  int count = 0;  // >= 2 with NSGA-II islands.
  ObjectiveFn objectives;
  Nsga2Options nsga2;
};

// Which new results the evaluator must confirm (BatchEvaluator::Verify) before a generation is
// committed: none; those that the next generation trusts (trusted_slots.h: elites, migrants, the
// best, NSGA-II survivors, the polish's accepted point); or all.
enum class VerifyPolicy { kNone, kElites, kAll };

// Paper Table 5 defaults per island; unset, 4 islands of 70 (SPEC 5).
struct Options {
  uint64_t seed = 0;
  int islands = 4;
  int population_size = 70;
  int elite_count = 10;
  double crossover_fraction = 0.8;
  MutationOptions mutation;
  MigrationOptions migration;
  StoppingOptions stopping;
  // One per island, or empty for GA islands only.
  std::vector<Algorithm> algorithms;
  cmaes::Options cmaes;            // Of the CMA-ES islands.
  MultiObjective multi_objective;  // Of the NSGA-II islands.
  PolishOptions polish;
  VerifyPolicy verify = VerifyPolicy::kElites;
  // Initial rows in problem units, row-major, n_genes wide, at most islands * population_size
  // rows. As MATLAB's InitialPopulationMatrix: row r seeds island r / N, slot r % N; the
  // remaining slots are created uniformly within the bounds.
  std::vector<double> initial_population;

  Algorithm algorithm(int island) const {
    return algorithms.empty() ? Algorithm::kGa : algorithms[island];
  }

  // Every violation names the option and its value.
  static absl::Status Validate(const Options& options, const Problem& problem);

  // Whether every island runs NSGA-II (an archipelago is all NSGA-II or has none).
  bool multi_objective_islands() const {
    return !algorithms.empty() && algorithms[0] == Algorithm::kNsga2;
  }
};

// Preset `paper`: one island of 70 for 20 generations (SPEC 5).
Options PaperPreset();

}  // namespace pumatune::ga
