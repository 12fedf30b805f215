#include "worker/problems/proto_mapping.h"

#include <cmath>

#include "absl/strings/strip.h"

namespace pumatune::problems {
namespace {

absl::Status Unknown(int value) {
  return absl::InvalidArgumentError(absl::StrCat("unknown value ", value));
}

}  // namespace

absl::StatusOr<control::Parameterization> ParameterizationFromProto(v1::Parameterization p) {
  switch (p) {
    case v1::PARAMETERIZATION_UNSPECIFIED:
    case v1::PARAMETERIZATION_DIAGONAL:
      return control::Parameterization::kDiagonal;
    case v1::PARAMETERIZATION_FULL:
      return control::Parameterization::kFull;
    default:
      return Unknown(p);
  }
}

v1::Parameterization ParameterizationToProto(control::Parameterization p) {
  return p == control::Parameterization::kFull ? v1::PARAMETERIZATION_FULL
                                               : v1::PARAMETERIZATION_DIAGONAL;
}

absl::StatusOr<sim::ActuatorMode> ActuatorModeFromProto(v1::ActuatorMode mode) {
  switch (mode) {
    case v1::ACTUATOR_MODE_UNSPECIFIED:
    case v1::ACTUATOR_MODE_UNLIMITED:
      return sim::ActuatorMode::kUnlimited;
    case v1::ACTUATOR_MODE_TABLE4:
      return sim::ActuatorMode::kTable4;
    case v1::ACTUATOR_MODE_PER_JOINT:
      return sim::ActuatorMode::kPerJoint;
    default:
      return Unknown(mode);
  }
}

absl::StatusOr<sim::FitnessReference> FitnessReferenceFromProto(v1::FitnessReference reference) {
  switch (reference) {
    case v1::FITNESS_REFERENCE_UNSPECIFIED:
    case v1::FITNESS_REFERENCE_MODEL:
      return sim::FitnessReference::kReferenceModel;
    case v1::FITNESS_REFERENCE_DESIRED:
      return sim::FitnessReference::kDesired;
    default:
      return Unknown(reference);
  }
}

absl::StatusOr<sim::SolverKind> SolverKindFromProto(v1::Solver solver) {
  switch (solver) {
    case v1::SOLVER_UNSPECIFIED:
    case v1::SOLVER_DOPRI5:
      return sim::SolverKind::kDopri5;
    case v1::SOLVER_RK4:
      return sim::SolverKind::kRk4;
    default:
      return Unknown(solver);
  }
}

absl::StatusOr<sim::Actuators> ActuatorsFromProto(
    v1::ActuatorMode mode, const google::protobuf::RepeatedField<double>& tau_limit) {
  absl::StatusOr<sim::ActuatorMode> parsed = ActuatorModeFromProto(mode);
  if (!parsed.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("actuators: ", parsed.status().message()));
  }
  sim::Actuators actuators;
  actuators.mode = *parsed;
  if (*parsed != sim::ActuatorMode::kPerJoint) {
    if (!tau_limit.empty()) {
      return absl::InvalidArgumentError("tau_limit: for ACTUATOR_MODE_PER_JOINT only");
    }
    return actuators;
  }
  if (tau_limit.size() != robot::kDof) {
    return absl::InvalidArgumentError(absl::StrCat(
        "tau_limit: needs 6 values (N·m) with ACTUATOR_MODE_PER_JOINT, got ", tau_limit.size()));
  }
  for (int i = 0; i < robot::kDof; ++i) {
    if (!(std::isfinite(tau_limit[i]) && tau_limit[i] > 0)) {
      return absl::InvalidArgumentError(
          absl::StrCat("tau_limit: every limit must be finite and > 0, got ", tau_limit[i]));
    }
    actuators.tau_limit[i] = tau_limit[i];
  }
  return actuators;
}

absl::Status ValidateSolverAs(const sim::SolverOptions& solver, double duration,
                              absl::string_view prefix) {
  absl::Status status = sim::ValidateSolverOptions(solver, duration);
  if (status.ok()) return status;
  absl::string_view message = status.message();
  if (absl::ConsumePrefix(&message, "max_step:")) {
    return absl::InvalidArgumentError(absl::StrCat(prefix, "max_step_s:", message));
  }
  return absl::InvalidArgumentError(absl::StrCat(prefix, message));
}

v1::ActuatorMode ActuatorModeToProto(sim::ActuatorMode mode) {
  switch (mode) {
    case sim::ActuatorMode::kTable4:
      return v1::ACTUATOR_MODE_TABLE4;
    case sim::ActuatorMode::kPerJoint:
      return v1::ACTUATOR_MODE_PER_JOINT;
    case sim::ActuatorMode::kUnlimited:
      break;
  }
  return v1::ACTUATOR_MODE_UNLIMITED;
}

}  // namespace pumatune::problems
