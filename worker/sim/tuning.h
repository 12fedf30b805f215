// A tuning job's fitness (SPEC 4): the weighted sum of J over several scenarios, with a flat
// diagnostics vector per genome. No GA here: the caller hands Evaluate to whatever searches.
#pragma once

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "worker/control/gains.h"
#include "worker/robot/model.h"
#include "worker/robot/puma560.h"
#include "worker/sim/scenario.h"
#include "worker/sim/simulator.h"

namespace pumatune::sim {

struct WeightedScenario {
  Scenario scenario;
  double weight = 1.0;  // > 0, finite
};

struct TuningProblem {
  std::string model = std::string(robot::kPuma560Akb);  // a name robot::MakeModel accepts
  robot::Features features;
  control::Parameterization parameterization = control::Parameterization::kDiagonal;
  std::vector<WeightedScenario> scenarios;
  SimOptions options;
};

// INVALID_ARGUMENT naming the field: an unknown model, no scenarios, a weight that is not finite
// or not > 0, a scenario that ValidateScenario rejects, or a reference model with ζ or ω not > 0.
absl::Status ValidateTuningProblem(const TuningProblem& problem);

// Diagnostics layout, per scenario k in order, kScenarioFields + kJointFields · 6 values:
//   J_k, diverged_k (0 or 1), stiff_k (0 or 1), t_stop_k (s), steps_accepted_k,
//   steps_rejected_k, min_step_k (s; 0 when no step was accepted),
//   then for each field, joints 1..6: rms_error (rad), max_error (rad), settling_time (s),
//   overshoot (%), max_tau (N·m), saturation_fraction.
inline constexpr int kScenarioFields = 7;
inline constexpr int kJointFields = 6;
inline constexpr int kDiagnosticsPerScenario = kScenarioFields + kJointFields * robot::kDof;

// Names of the diagnostics in layout order: "<scenario name>[k].J", "step[0].rms_error1", ...
std::vector<std::string> DiagnosticNames(const TuningProblem& problem);

struct TuningEvaluation {
  double J = 0;                     // Σ_k weight_k · J_k
  std::vector<double> diagnostics;  // DiagnosticNames(problem).size() values
  double wall_time = 0;             // s, summed over the scenarios; kept out of diagnostics so
                                    // that those are deterministic
};

// Simulates `genome` (problem.parameterization) in every scenario on `model`, which the caller
// builds once with robot::MakeModel(problem.model, problem.features) and may share read-only
// across threads. `problem` must have passed ValidateTuningProblem. INVALID_ARGUMENT for a genome
// of the wrong size or with a non-finite gene.
absl::StatusOr<TuningEvaluation> Evaluate(const TuningProblem& problem, const robot::Model& model,
                                          absl::Span<const double> genome);

}  // namespace pumatune::sim
