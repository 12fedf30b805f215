// The one home of the mappings between job.proto's enums and solver fields and the domain's
// (control::, sim::). An unknown enum value is INVALID_ARGUMENT "unknown value N"; the caller
// prefixes the field's path.
#pragma once

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "pumatune/v1/job.pb.h"
#include "worker/control/gains.h"
#include "worker/sim/closed_loop.h"
#include "worker/sim/scenario.h"

namespace pumatune::problems {

// UNSPECIFIED is diagonal (job.proto).
absl::StatusOr<control::Parameterization> ParameterizationFromProto(v1::Parameterization p);
v1::Parameterization ParameterizationToProto(control::Parameterization p);

// UNSPECIFIED is unlimited.
absl::StatusOr<sim::ActuatorMode> ActuatorModeFromProto(v1::ActuatorMode mode);
v1::ActuatorMode ActuatorModeToProto(sim::ActuatorMode mode);

// UNSPECIFIED is the reference model.
absl::StatusOr<sim::FitnessReference> FitnessReferenceFromProto(v1::FitnessReference reference);

// UNSPECIFIED is dopri5.
absl::StatusOr<sim::SolverKind> SolverKindFromProto(v1::Solver solver);

// An actuator mode and its tau_limit field (N·m, 6 positive values with ACTUATOR_MODE_PER_JOINT,
// none otherwise); errors name "actuators" or "tau_limit".
absl::StatusOr<sim::Actuators> ActuatorsFromProto(
    v1::ActuatorMode mode, const google::protobuf::RepeatedField<double>& tau_limit);

// The solver fields that WeightedScenario and PathPlanning share: solver, rtol and atol (unset:
// sim::kDefaultRtol, kDefaultAtol), max_step_s (0: duration / 50). The ranges are
// sim::ValidateSolverOptions's (ValidateSolverAs); here only an unknown solver is an error,
// named "solver".
template <typename Message>
absl::StatusOr<sim::SolverOptions> SolverFromProto(const Message& m) {
  sim::SolverOptions solver;
  absl::StatusOr<sim::SolverKind> kind = SolverKindFromProto(m.solver());
  if (!kind.ok())
    return absl::InvalidArgumentError(absl::StrCat("solver: ", kind.status().message()));
  solver.kind = *kind;
  if (m.has_rtol()) solver.rtol = m.rtol();
  if (m.has_atol()) solver.atol = m.atol();
  solver.max_step = m.max_step_s();
  return solver;
}

// sim::ValidateSolverOptions with the proto's field names, below `prefix` (e.g. "spec.path.").
absl::Status ValidateSolverAs(const sim::SolverOptions& solver, double duration,
                              absl::string_view prefix);

}  // namespace pumatune::problems
