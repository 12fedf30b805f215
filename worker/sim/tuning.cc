#include "worker/sim/tuning.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

namespace pumatune::sim {
namespace {

// The prefix of run (k, v)'s names.
std::string RunPrefix(const TuningProblem& problem, size_t k, int v) {
  std::string prefix = absl::StrCat(problem.scenarios[k].scenario.name, "[", k, "].");
  if (!problem.variants.empty()) absl::StrAppend(&prefix, "v", v, ".");
  return prefix;
}

// A requirement's short name in diagnostics: "overshoot<=5".
std::string RequirementKey(const Requirement& r) {
  return absl::StrFormat("%s<=%g", RequirementKindName(r.kind), r.bound);
}

}  // namespace

absl::Status ValidateTuningProblem(const TuningProblem& problem) {
  const std::vector<absl::string_view> models = robot::ModelNames();
  if (std::find(models.begin(), models.end(), problem.model) == models.end()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "model: unknown '", problem.model, "'; expected one of ", absl::StrJoin(models, ", ")));
  }
  if (problem.scenarios.empty()) {
    return absl::InvalidArgumentError("scenarios: at least one scenario is needed");
  }
  for (size_t k = 0; k < problem.scenarios.size(); ++k) {
    const WeightedScenario& ws = problem.scenarios[k];
    if (!(std::isfinite(ws.weight) && ws.weight > 0)) {
      return absl::InvalidArgumentError(
          absl::StrFormat("scenarios[%d].weight: must be finite and > 0, got %g", k, ws.weight));
    }
    if (absl::Status status = ValidateScenario(ws.scenario); !status.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("scenarios[", k, "].", status.message()));
    }
    if (absl::Status status = ValidateObjectiveWeights(ws.terms); !status.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("scenarios[", k, "].terms.", status.message()));
    }
    for (size_t j = 0; j < ws.requirements.size(); ++j) {
      if (absl::Status status = ValidateRequirement(ws.requirements[j]); !status.ok()) {
        return absl::InvalidArgumentError(
            absl::StrCat("scenarios[", k, "].requirements[", j, "].", status.message()));
      }
    }
  }
  for (size_t v = 0; v < problem.variants.size(); ++v) {
    if (absl::Status status = robot::ValidatePlantVariant(problem.variants[v]); !status.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("variants[", v, "].", status.message()));
    }
  }
  const size_t runs = problem.scenarios.size() * VariantCount(problem);
  if (runs > kMaxRuns) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "variants: %d scenarios x %d variants = %d runs per evaluation, more than %d",
        problem.scenarios.size(), VariantCount(problem), runs, kMaxRuns));
  }
  if (absl::Status status = control::ValidateAdaptationOptions(problem.options.adaptation);
      !status.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("adaptation.", status.message()));
  }
  const control::ReferenceModel& ref = problem.options.reference;
  if (!(ref.zeta.allFinite() && (ref.zeta.array() > 0).all())) {
    return absl::InvalidArgumentError("options.reference.zeta: every entry must be finite and > 0");
  }
  if (!(ref.omega.allFinite() && (ref.omega.array() > 0).all())) {
    return absl::InvalidArgumentError(
        "options.reference.omega: every entry must be finite and > 0 rad/s");
  }
  return absl::OkStatus();
}

int VariantCount(const TuningProblem& problem) {
  return std::max<int>(1, static_cast<int>(problem.variants.size()));
}

std::vector<robot::Model> PlantModels(const TuningProblem& problem, const robot::Model& nominal) {
  if (problem.variants.empty()) return {nominal};
  std::vector<robot::Model> plants;
  plants.reserve(problem.variants.size());
  for (const robot::PlantVariant& v : problem.variants) {
    plants.push_back(robot::ApplyVariant(nominal, v));
  }
  return plants;
}

double Fitness(double objective, double hard_violation) {
  return hard_violation > 0 ? kInfeasible * (1.0 + hard_violation)
                            : std::min(objective, kInfeasible);
}

std::vector<std::string> DiagnosticNames(const TuningProblem& problem) {
  const int variants = VariantCount(problem);
  std::vector<std::string> names;
  for (size_t k = 0; k < problem.scenarios.size(); ++k) {
    for (int v = 0; v < variants; ++v) {
      const std::string prefix = RunPrefix(problem, k, v);
      for (const char* field : kScenarioFieldNames) names.push_back(prefix + field);
      for (const char* field : kJointFieldNames) {
        for (int i = 1; i <= robot::kDof; ++i) names.push_back(absl::StrCat(prefix, field, i));
      }
    }
  }
  for (size_t k = 0; k < problem.scenarios.size(); ++k) {
    for (int v = 0; v < variants; ++v) {
      for (const Requirement& r : problem.scenarios[k].requirements) {
        names.push_back(RunPrefix(problem, k, v) + RequirementKey(r));
      }
    }
  }
  names.push_back("objective");
  names.push_back("hard_violation");
  return names;
}

absl::StatusOr<TuningEvaluation> Evaluate(const TuningProblem& problem,
                                          absl::Span<const robot::Model> plants,
                                          absl::Span<const double> genome) {
  absl::StatusOr<control::MracGains> gains =
      control::GainsFromGenome(problem.parameterization, genome);
  if (!gains.ok()) return gains.status();
  if (static_cast<int>(plants.size()) != VariantCount(problem)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("plants: %d models for %d variants", plants.size(), VariantCount(problem)));
  }
  TuningEvaluation evaluation;
  std::vector<double> violations;
  double objective = 0, hard_violation = 0;
  for (const WeightedScenario& ws : problem.scenarios) {
    double aggregate = 0;
    for (const robot::Model& plant : plants) {
      absl::StatusOr<SimResult> result = Simulate(plant, ws.scenario, *gains, problem.options);
      if (!result.ok()) return result.status();
      const Vector6 tau_norm = ws.scenario.actuators.Scale(plant);
      double run = Objective(ws.terms, *result);
      for (const Requirement& r : ws.requirements) {
        const double violation = Violation(r, *result, tau_norm, ws.scenario.duration);
        violations.push_back(violation);
        if (r.hard) {
          hard_violation += violation;
        } else {
          run += r.weight * violation;
        }
      }
      aggregate = problem.aggregation == Aggregation::kWorst ? std::max(aggregate, run)
                                                             : aggregate + run / plants.size();
      evaluation.wall_time += result->diagnostics.wall_time;
      AppendRunDiagnostics(*result, run, evaluation.diagnostics);
    }
    objective += ws.weight * aggregate;
  }
  evaluation.diagnostics.insert(evaluation.diagnostics.end(), violations.begin(), violations.end());
  evaluation.diagnostics.push_back(objective);
  evaluation.diagnostics.push_back(hard_violation);
  evaluation.fitness = Fitness(objective, hard_violation);
  return evaluation;
}

}  // namespace pumatune::sim
