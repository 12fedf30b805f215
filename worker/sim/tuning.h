// A tuning job's fitness (SPEC 4, and issue "Tuning a control engineer would deploy"): per
// scenario an objective of weighted terms and requirements, evaluated on each plant variant and
// aggregated, then summed with the scenario weights; a flat diagnostics vector per genome. No GA
// here: the caller hands Evaluate to whatever searches.
#pragma once

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "worker/control/gains.h"
#include "worker/robot/model.h"
#include "worker/robot/puma560.h"
#include "worker/robot/variant.h"
#include "worker/sim/diagnostics_layout.h"
#include "worker/sim/objective.h"
#include "worker/sim/scenario.h"
#include "worker/sim/simulator.h"

namespace pumatune::sim {

struct WeightedScenario {
  Scenario scenario;
  double weight = 1.0;  // > 0, finite
  ObjectiveWeights terms;
  std::vector<Requirement> requirements;
};

// How a scenario's objective combines over the plant variants.
enum class Aggregation { kMean, kWorst };

// The most simulations one evaluation runs: scenarios × variants.
inline constexpr int kMaxRuns = 16;

struct TuningProblem {
  std::string model = std::string(robot::kPuma560Akb);  // a name robot::MakeModel accepts
  robot::Features features;
  control::Parameterization parameterization = control::Parameterization::kDiagonal;
  std::vector<WeightedScenario> scenarios;
  // Every scenario runs on each; empty: the nominal plant alone.
  std::vector<robot::PlantVariant> variants;
  Aggregation aggregation = Aggregation::kMean;
  SimOptions options;
};

// INVALID_ARGUMENT naming the field: an unknown model, no scenarios, a weight that is not finite
// or not > 0, a scenario that ValidateScenario rejects, bad objective weights or requirements, a
// variant that robot::ValidatePlantVariant rejects, more than kMaxRuns scenarios × variants, bad
// adaptation options, or a reference model with ζ or ω not > 0.
absl::Status ValidateTuningProblem(const TuningProblem& problem);

// The plant of each variant (robot::ApplyVariant of `nominal`), or {nominal} without variants.
std::vector<robot::Model> PlantModels(const TuningProblem& problem, const robot::Model& nominal);

// Any feasible genome's fitness is below this and any infeasible one's above: the fitness of a
// genome that violates hard requirements by H in total is kInfeasible · (1 + H), a feasible
// one's is its objective capped at kInfeasible. Deb's feasibility-first rule (Deb 2000, "An
// efficient constraint handling method for genetic algorithms") as one number, so that the GA's
// rank-based selection and its stall test keep working unchanged.
inline constexpr double kInfeasible = 1e9;

// The fitness as above: Σ_k weight_k · aggregate_v(objective_kv + soft penalties_kv) when the
// hard violation is 0.
double Fitness(double objective, double hard_violation);

// Variants in the problem: its variants' count, or 1.
int VariantCount(const TuningProblem& problem);

// Names of the diagnostics in layout order (diagnostics_layout.h): "<scenario name>[k].J"
// ("<name>[k].v<v>.J" with variants), "step[0].rms_error1", ..., "step[0].overshoot<=5%",
// "objective", "hard_violation".
std::vector<std::string> DiagnosticNames(const TuningProblem& problem);

struct TuningEvaluation {
  double fitness = 0;               // Fitness(objective, hard_violation)
  std::vector<double> diagnostics;  // DiagnosticNames(problem).size() values
  double wall_time = 0;             // s, summed over the runs; kept out of diagnostics so that
                                    // those are deterministic
};

// Simulates `genome` (problem.parameterization) in every scenario on every plant of `plants`
// (PlantModels of the problem and of robot::MakeModel(problem.model, problem.features)), which
// the caller builds once and may share read-only across threads. `problem` must have passed
// ValidateTuningProblem. INVALID_ARGUMENT for a genome of the wrong size or with a non-finite
// gene, or a plant count that is not VariantCount(problem).
absl::StatusOr<TuningEvaluation> Evaluate(const TuningProblem& problem,
                                          absl::Span<const robot::Model> plants,
                                          absl::Span<const double> genome);

}  // namespace pumatune::sim
