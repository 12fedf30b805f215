#include "worker/sim/scenario.h"

#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace pumatune::sim {
namespace {

// Bounds on what one simulation may ask for: at most 60 s and 10⁷ steps.
constexpr double kMaxDuration = 60.0;
constexpr double kMinDt = 1e-5, kMaxDt = 1e-2;
// Tolerances above these are absurd: nothing of the dynamics is left (kMinRtol: scenario.h).
constexpr double kMaxRtol = 0.1, kMaxAtol = 1.0;
// Simulink's default maximum step: the duration over 50.
constexpr double kMaxStepFraction = 1.0 / 50;

}  // namespace

absl::StatusOr<SolverKind> ParseSolverKind(absl::string_view name) {
  if (name == "dopri5") return SolverKind::kDopri5;
  if (name == "rk4") return SolverKind::kRk4;
  return absl::InvalidArgumentError(
      absl::StrCat("solver: unknown solver '", name, "'; expected dopri5 or rk4"));
}

std::string SolverKindName(SolverKind kind) { return kind == SolverKind::kRk4 ? "rk4" : "dopri5"; }

double MaxStep(const Scenario& scenario) {
  return scenario.solver.max_step > 0 ? scenario.solver.max_step
                                      : scenario.duration * kMaxStepFraction;
}

absl::StatusOr<ActuatorMode> ParseActuatorMode(absl::string_view name) {
  if (name == "unlimited") return ActuatorMode::kUnlimited;
  if (name == "table4") return ActuatorMode::kTable4;
  if (name == "per-joint") return ActuatorMode::kPerJoint;
  return absl::InvalidArgumentError(absl::StrCat("actuators: unknown mode '", name,
                                                 "'; expected unlimited, table4 or per-joint"));
}

std::string ActuatorModeName(ActuatorMode mode) {
  switch (mode) {
    case ActuatorMode::kUnlimited:
      return "unlimited";
    case ActuatorMode::kTable4:
      return "table4";
    case ActuatorMode::kPerJoint:
      return "per-joint";
  }
  return "unlimited";
}

Vector6 Actuators::Limits(const robot::Model& model) const {
  switch (mode) {
    case ActuatorMode::kTable4:
      return model.tau_max();
    case ActuatorMode::kPerJoint:
      return tau_limit;
    case ActuatorMode::kUnlimited:
      break;
  }
  return Vector6::Constant(std::numeric_limits<double>::infinity());
}

Vector6 Actuators::Scale(const robot::Model& model) const {
  return mode == ActuatorMode::kPerJoint ? tau_limit : model.tau_max();
}

Vector6 StepTarget() { return (Vector6() << 0.8, -0.5, 0.6, 0.5, 0.5, 0.5).finished(); }

absl::StatusOr<Scenario> BuiltinScenario(absl::string_view name, double g) {
  Scenario s;
  s.name = std::string(name);
  if (name == "step" || name == "disturbance") {
    s.trajectory = std::make_shared<StepTrajectory>(StepTarget());
    if (name == "disturbance") {
      constexpr double kLoadMass = 10.0;  // kg
      Disturbance load{2.6, 2.7, {}};
      load.wrench.force = robot::Vector3(0, 0, -kLoadMass * g);
      s.disturbances.push_back(load);
    }
    return s;
  }
  if (name == "sinusoid") {
    s.trajectory =
        std::make_shared<SinusoidTrajectory>(s.q0, Vector6::Constant(0.5), Vector6::Constant(0.5));
    return s;
  }
  return absl::InvalidArgumentError(absl::StrCat("scenario: unknown scenario '", name,
                                                 "'; expected step, sinusoid or disturbance"));
}

std::vector<std::string> BuiltinScenarioNames() { return {"step", "sinusoid", "disturbance"}; }

Scenario CustomScenario(std::shared_ptr<const Trajectory> trajectory, double duration) {
  Scenario s;
  s.name = "custom";
  s.q0 = trajectory->At(0).theta;
  s.duration = duration;
  s.trajectory = std::move(trajectory);
  return s;
}

absl::Status ValidateSolverOptions(const SolverOptions& solver, double duration) {
  if (solver.kind != SolverKind::kDopri5 && solver.kind != SolverKind::kRk4) {
    return absl::InvalidArgumentError("solver: unknown solver; expected dopri5 or rk4");
  }
  if (!(solver.rtol >= kMinRtol && solver.rtol <= kMaxRtol)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("rtol: must be in [%g, %g], got %g", kMinRtol, kMaxRtol, solver.rtol));
  }
  if (!(solver.atol > 0 && solver.atol <= kMaxAtol)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("atol: must be in (0, %g], got %g", kMaxAtol, solver.atol));
  }
  if (!(solver.max_steps_per_second > 0 && std::isfinite(solver.max_steps_per_second))) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "max_steps_per_second: must be finite and > 0, got %g", solver.max_steps_per_second));
  }
  if (!(solver.max_step >= 0 && solver.max_step <= duration)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("max_step: must be in [0, %g] s (the duration; 0: duration / 50), got %g",
                        duration, solver.max_step));
  }
  return absl::OkStatus();
}

absl::Status ValidateScenario(const Scenario& s) {
  if (!s.trajectory) return absl::InvalidArgumentError("scenario.trajectory: missing");
  if (!s.q0.allFinite()) return absl::InvalidArgumentError("scenario.q0: not finite");
  if (!s.qd0.allFinite()) return absl::InvalidArgumentError("scenario.qd0: not finite");
  if (!(s.duration > 0 && s.duration <= kMaxDuration)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "scenario.duration: must be in (0, %g] s, got %g", kMaxDuration, s.duration));
  }
  if (!(s.dt >= kMinDt && s.dt <= kMaxDt)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("scenario.dt: must be in [%g, %g] s, got %g", kMinDt, kMaxDt, s.dt));
  }
  if (absl::Status status = ValidateSolverOptions(s.solver, s.duration); !status.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("scenario.", status.message()));
  }
  if (s.actuators.mode == ActuatorMode::kPerJoint && !(s.actuators.tau_limit.array() > 0).all()) {
    return absl::InvalidArgumentError("scenario.actuators.tau_limit: every limit must be > 0");
  }
  for (const Disturbance& d : s.disturbances) {
    if (!(d.t_end >= d.t_start) || !d.wrench.force.allFinite() || !d.wrench.moment.allFinite()) {
      return absl::InvalidArgumentError(
          "scenario.disturbances: needs t_end >= t_start and a finite wrench");
    }
  }
  return absl::OkStatus();
}

}  // namespace pumatune::sim
