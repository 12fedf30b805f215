// Scenarios of the paper's §V as data (SPEC 3): initial state, desired trajectory, duration,
// disturbance and actuators. Units: s, rad, rad/s, N, N·m.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "worker/robot/model.h"
#include "worker/sim/trajectory.h"

namespace pumatune::sim {

enum class ActuatorMode {
  kUnlimited,  // the paper's "more powerful actuators"
  kTable4,     // saturate at the model's tau_max (Table 4)
  kPerJoint,   // saturate at given per-joint limits
};

absl::StatusOr<ActuatorMode> ParseActuatorMode(absl::string_view name);
std::string ActuatorModeName(ActuatorMode mode);

struct Actuators {
  ActuatorMode mode = ActuatorMode::kUnlimited;
  Vector6 tau_limit = Vector6::Zero();  // N·m, for kPerJoint

  // The torque bound per joint for `model`, +∞ where unlimited.
  Vector6 Limits(const robot::Model& model) const;
};

// A wrench on the flange during t_start ≤ t < t_end, in world coordinates.
struct Disturbance {
  double t_start = 0, t_end = 0;  // s
  robot::Wrench wrench;
};

struct Scenario {
  std::string name;
  Vector6 q0 = Vector6::Zero();   // rad
  Vector6 qd0 = Vector6::Zero();  // rad/s
  double duration = 5.0;          // s
  double dt = 1e-3;               // fixed RK4 step, s
  std::shared_ptr<const Trajectory> trajectory;
  std::vector<Disturbance> disturbances;
  Actuators actuators;
};

// The step target of Figs. 5–10, rad.
Vector6 StepTarget();

// The built-in scenarios: "step", "sinusoid" and "disturbance", from q0 = qz at rest, 5 s, 1 ms.
// The disturbance is `step` plus a downward force of 10 kg · g on the flange for 2.6 s ≤ t < 2.7 s.
absl::StatusOr<Scenario> BuiltinScenario(absl::string_view name, double g = 9.81);

// The names BuiltinScenario accepts.
std::vector<std::string> BuiltinScenarioNames();

// A "custom" scenario following `trajectory` from its value at t = 0, at rest.
Scenario CustomScenario(std::shared_ptr<const Trajectory> trajectory, double duration);

// INVALID_ARGUMENT naming the field when a scenario cannot be simulated: non-finite state,
// duration or dt out of range, no trajectory, or a per-joint limit that is not positive.
absl::Status ValidateScenario(const Scenario& scenario);

}  // namespace pumatune::sim
