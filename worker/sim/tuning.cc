#include "worker/sim/tuning.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

namespace pumatune::sim {
namespace {

constexpr std::array<const char*, kJointFields> kJointFieldNames = {
    "rms_error", "max_error", "settling_time", "overshoot", "max_tau", "saturation_fraction"};

// Appends one scenario's block of the layout in tuning.h.
void AppendDiagnostics(const SimResult& result, std::vector<double>& out) {
  const Diagnostics& d = result.diagnostics;
  out.push_back(result.J);
  out.push_back(d.diverged ? 1.0 : 0.0);
  out.push_back(d.stiff ? 1.0 : 0.0);
  out.push_back(d.t_stop);
  out.push_back(static_cast<double>(d.solver.steps_accepted));
  out.push_back(static_cast<double>(d.solver.steps_rejected));
  out.push_back(std::isfinite(d.solver.min_step) ? d.solver.min_step : 0.0);
  for (const Vector6* field : {&d.rms_error, &d.max_error, &d.settling_time, &d.overshoot,
                               &d.max_tau, &d.saturation_fraction}) {
    out.insert(out.end(), field->data(), field->data() + robot::kDof);
  }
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

std::vector<std::string> DiagnosticNames(const TuningProblem& problem) {
  std::vector<std::string> names;
  names.reserve(problem.scenarios.size() * kDiagnosticsPerScenario);
  for (size_t k = 0; k < problem.scenarios.size(); ++k) {
    const std::string prefix = absl::StrCat(problem.scenarios[k].scenario.name, "[", k, "].");
    for (const char* field :
         {"J", "diverged", "stiff", "t_stop", "steps_accepted", "steps_rejected", "min_step"}) {
      names.push_back(prefix + field);
    }
    for (const char* field : kJointFieldNames) {
      for (int i = 1; i <= robot::kDof; ++i) names.push_back(absl::StrCat(prefix, field, i));
    }
  }
  return names;
}

absl::StatusOr<TuningEvaluation> Evaluate(const TuningProblem& problem, const robot::Model& model,
                                          absl::Span<const double> genome) {
  absl::StatusOr<control::MracGains> gains =
      control::GainsFromGenome(problem.parameterization, genome);
  if (!gains.ok()) return gains.status();
  TuningEvaluation evaluation;
  evaluation.diagnostics.reserve(problem.scenarios.size() * kDiagnosticsPerScenario);
  for (const WeightedScenario& ws : problem.scenarios) {
    absl::StatusOr<SimResult> result = Simulate(model, ws.scenario, *gains, problem.options);
    if (!result.ok()) return result.status();
    evaluation.J += ws.weight * result->J;
    evaluation.wall_time += result->diagnostics.wall_time;
    AppendDiagnostics(*result, evaluation.diagnostics);
  }
  return evaluation;
}

}  // namespace pumatune::sim
