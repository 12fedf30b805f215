#include "worker/problems/tuning_from_proto.h"

#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/string_view.h"
#include "absl/strings/strip.h"
#include "worker/problems/spec_defaults.h"
#include "worker/robot/puma560.h"
#include "worker/sim/trajectory.h"

namespace pumatune::problems {
namespace {

constexpr char kCustom[] = "custom";

// The proto field for each field sim::ValidateScenario names in its messages.
constexpr std::array<std::pair<absl::string_view, absl::string_view>, 7> kScenarioFieldNames = {{
    {"scenario.duration", "duration_s"},
    {"scenario.dt", "dt_s"},
    {"scenario.actuators.tau_limit", "tau_limit"},
    {"scenario.solver", "solver"},
    {"scenario.rtol", "rtol"},
    {"scenario.atol", "atol"},
    {"scenario.max_step", "max_step_s"},
}};

absl::Status FieldError(absl::string_view field, absl::string_view reason) {
  return absl::InvalidArgumentError(absl::StrCat("mrac.", field, ": ", reason));
}

// `status`'s message ("bound: ...") below "mrac." and `prefix`.
absl::Status Prefixed(absl::string_view prefix, const absl::Status& status) {
  return absl::InvalidArgumentError(absl::StrCat("mrac.", prefix, status.message()));
}

// sim::ValidateScenario's message with its field renamed to the proto's, below `prefix`.
absl::Status ValidateScenarioAs(const sim::Scenario& scenario, const std::string& prefix) {
  absl::Status status = sim::ValidateScenario(scenario);
  if (status.ok()) return status;
  absl::string_view message = status.message();
  for (const auto& [sim_name, proto_name] : kScenarioFieldNames) {
    if (absl::StartsWith(message, absl::StrCat(sim_name, ":"))) {
      return FieldError(absl::StrCat(prefix, proto_name),
                        absl::StripPrefix(message, absl::StrCat(sim_name, ": ")));
    }
  }
  return FieldError(prefix, message);
}

absl::StatusOr<std::shared_ptr<const sim::Trajectory>> CustomTrajectory(
    const v1::WeightedScenario& ws, const std::string& prefix) {
  if (ws.samples_size() < 2) {
    return FieldError(prefix + "samples",
                      absl::StrCat("\"custom\" needs at least 2, got ", ws.samples_size()));
  }
  std::vector<double> t;
  std::vector<robot::Vector6> theta;
  for (int j = 0; j < ws.samples_size(); ++j) {
    const v1::TrajectorySample& sample = ws.samples(j);
    const std::string field = absl::StrCat(prefix, "samples[", j, "]");
    const bool increasing = j == 0 ? sample.t() >= 0 : sample.t() > t.back();
    if (!std::isfinite(sample.t()) || !increasing) {
      return FieldError(
          field + ".t",
          absl::StrFormat("must be finite, >= 0 and strictly increasing, got %g", sample.t()));
    }
    if (sample.theta_size() != robot::kDof) {
      return FieldError(field + ".theta",
                        absl::StrCat("needs 6 values (rad), got ", sample.theta_size()));
    }
    robot::Vector6 q;
    for (int i = 0; i < robot::kDof; ++i) q[i] = sample.theta(i);
    if (!q.allFinite()) return FieldError(field + ".theta", "not finite");
    t.push_back(sample.t());
    theta.push_back(q);
  }
  absl::StatusOr<sim::SplineTrajectory> spline =
      sim::SplineTrajectory::Create(std::move(t), std::move(theta));
  if (!spline.ok()) return FieldError(prefix + "samples", spline.status().message());
  return std::make_shared<const sim::SplineTrajectory>(*std::move(spline));
}

absl::StatusOr<sim::WeightedScenario> ScenarioFromProto(const v1::WeightedScenario& ws, int k,
                                                        const robot::Model& model) {
  const std::string prefix = absl::StrCat("scenarios[", k, "].");
  const std::string& name = ws.name();
  sim::WeightedScenario out;
  const double duration = ws.duration_s() == 0 ? defaults::kScenarioDuration : ws.duration_s();
  if (name == kCustom) {
    absl::StatusOr<std::shared_ptr<const sim::Trajectory>> trajectory =
        CustomTrajectory(ws, prefix);
    if (!trajectory.ok()) return trajectory.status();
    out.scenario = sim::CustomScenario(*std::move(trajectory), duration);
  } else {
    // The built-in scenarios' load weighs m·g with the model's g, as in `pumatune simulate`.
    absl::StatusOr<sim::Scenario> builtin = sim::BuiltinScenario(name, model.gravity().norm());
    if (!builtin.ok()) {
      std::vector<std::string> names = sim::BuiltinScenarioNames();
      names.push_back(kCustom);
      return FieldError(prefix + "name",
                        absl::StrCat("unknown scenario '", name, "'; expected one of ",
                                     absl::StrJoin(names, ", ")));
    }
    if (ws.samples_size() > 0) return FieldError(prefix + "samples", "for \"custom\" only");
    out.scenario = *std::move(builtin);
    out.scenario.duration = duration;
  }
  out.scenario.dt = ws.dt_s() == 0 ? defaults::kScenarioDt : ws.dt_s();
  absl::StatusOr<sim::SolverOptions> solver = SolverFromProto(ws);
  if (!solver.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("mrac.", prefix, solver.status().message()));
  }
  out.scenario.solver = *solver;

  absl::StatusOr<sim::Actuators> actuators = ActuatorsFromProto(ws.actuators(), ws.tau_limit());
  if (!actuators.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("mrac.", prefix, actuators.status().message()));
  }
  out.scenario.actuators = *actuators;

  out.weight = ws.has_weight() ? ws.weight() : defaults::kScenarioWeight;
  if (!(std::isfinite(out.weight) && out.weight > 0)) {
    return FieldError(prefix + "weight",
                      absl::StrFormat("must be finite and > 0, got %g", out.weight));
  }
  if (absl::Status status = ValidateScenarioAs(out.scenario, prefix); !status.ok()) return status;

  out.terms = TermsFromProto(ws.terms());
  if (absl::Status status = sim::ValidateObjectiveWeights(out.terms); !status.ok()) {
    return Prefixed(prefix + "terms.", status);
  }
  for (int j = 0; j < ws.requirements_size(); ++j) {
    const std::string field = absl::StrCat(prefix, "requirements[", j, "].");
    absl::StatusOr<sim::Requirement> requirement = RequirementFromProto(ws.requirements(j));
    absl::Status status =
        requirement.ok() ? sim::ValidateRequirement(*requirement) : requirement.status();
    if (!status.ok()) return Prefixed(field, status);
    out.requirements.push_back(*requirement);
  }
  return out;
}

}  // namespace

absl::StatusOr<Tuning> TuningFromProto(const v1::MracTuning& mrac) {
  sim::TuningProblem problem;
  if (!mrac.model().empty()) problem.model = mrac.model();
  absl::StatusOr<robot::Model> model = robot::MakeModel(problem.model, problem.features);
  if (!model.ok()) {
    return FieldError("model", absl::StrCat("unknown '", problem.model, "'; expected one of ",
                                            absl::StrJoin(robot::ModelNames(), ", ")));
  }

  absl::StatusOr<control::Parameterization> parameterization =
      ParameterizationFromProto(mrac.parameterization());
  if (!parameterization.ok()) {
    return FieldError("parameterization", parameterization.status().message());
  }
  problem.parameterization = *parameterization;
  absl::StatusOr<sim::FitnessReference> reference =
      FitnessReferenceFromProto(mrac.fitness_reference());
  if (!reference.ok()) return FieldError("fitness_reference", reference.status().message());
  problem.options.fitness_reference = *reference;

  if (mrac.scenarios().empty()) {
    v1::WeightedScenario step;
    step.set_name(std::string(defaults::kScenario));
    absl::StatusOr<sim::WeightedScenario> scenario = ScenarioFromProto(step, 0, *model);
    if (!scenario.ok()) return scenario.status();
    problem.scenarios.push_back(*std::move(scenario));
  }
  for (int k = 0; k < mrac.scenarios_size(); ++k) {
    absl::StatusOr<sim::WeightedScenario> scenario =
        ScenarioFromProto(mrac.scenarios(k), k, *model);
    if (!scenario.ok()) return scenario.status();
    problem.scenarios.push_back(*std::move(scenario));
  }

  for (int v = 0; v < mrac.variants_size(); ++v) {
    robot::PlantVariant variant = PlantVariantFromProto(mrac.variants(v));
    if (absl::Status status = robot::ValidatePlantVariant(variant); !status.ok()) {
      return Prefixed(absl::StrCat("variants[", v, "]."), status);
    }
    problem.variants.push_back(variant);
  }
  const size_t runs = problem.scenarios.size() * sim::VariantCount(problem);
  if (runs > sim::kMaxRuns) {
    return FieldError(
        "variants",
        absl::StrFormat("%d scenarios x %d variants = %d runs, more than %d",
                        problem.scenarios.size(), sim::VariantCount(problem), runs, sim::kMaxRuns));
  }
  absl::StatusOr<sim::Aggregation> aggregation = AggregationFromProto(mrac.aggregation());
  if (!aggregation.ok()) return FieldError("aggregation", aggregation.status().message());
  problem.aggregation = *aggregation;
  absl::StatusOr<control::AdaptationOptions> adaptation = AdaptationFromProto(mrac.adaptation());
  if (!adaptation.ok()) return Prefixed("adaptation.", adaptation.status());
  if (absl::Status status = control::ValidateAdaptationOptions(*adaptation); !status.ok()) {
    return Prefixed("adaptation.", status);
  }
  problem.options.adaptation = *adaptation;

  // Every field was checked above; this catches what sim adds later, under the same prefix.
  if (absl::Status status = sim::ValidateTuningProblem(problem); !status.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("mrac.", status.message()));
  }
  std::vector<robot::Model> plants = sim::PlantModels(problem, *model);
  return Tuning{std::move(problem), *std::move(model), std::move(plants)};
}

}  // namespace pumatune::problems
