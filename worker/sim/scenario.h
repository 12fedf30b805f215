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
  // τmax, the scale of torques in the objective and the requirements: the per-joint limits, or
  // the model's Table 4 tau_max (for unlimited actuators too), N·m.
  Vector6 Scale(const robot::Model& model) const;
};

// A wrench on the flange during t_start ≤ t < t_end, in world coordinates.
struct Disturbance {
  double t_start = 0, t_end = 0;  // s
  robot::Wrench wrench;
};

enum class SolverKind {
  kDopri5,  // error-controlled Dormand–Prince 5(4), Simulink's ode45 (SPEC 9)
  kRk4,     // classical fixed-step RK4 of step dt
};

absl::StatusOr<SolverKind> ParseSolverKind(absl::string_view name);
std::string SolverKindName(SolverKind kind);

// The default tolerances: J within 0.1 % of a reference at rtol 1e-12, atol 1e-14 for the
// hand-set gains and the tuned bests of tests/data, and for all but the poorly conditioned
// closed loops among random genomes, whose J is not defined to 0.1 % by any solver at usable
// cost (`bench_sim --genomes N` prints the spread; figures: worker/sim/README.md). atol is in rad
// and rad/s; simulator.h scales it for the other parts of the state.
inline constexpr double kDefaultRtol = 1e-8;
// The smallest rtol ValidateSolverOptions accepts: below it the error test asks for less than 50
// units of round-off in a state of order 1.
inline constexpr double kMinRtol = 1e-14;
inline constexpr double kDefaultAtol = 1e-10;
// dopri5's step budget per simulated second: an average step of 50 µs, about 30 times the
// evaluations of RK4 at 1 ms (simulator.h stops a run that needs more as stiff).
inline constexpr double kMaxStepsPerSecond = 2e4;  // 1/s

struct SolverOptions {
  SolverKind kind = SolverKind::kDopri5;
  double rtol = kDefaultRtol;  // relative tolerance, dopri5
  double atol = kDefaultAtol;  // absolute tolerance of angles (rad) and rates (rad/s), dopri5
  double max_step = 0;         // s, dopri5; 0: duration / 50 (Simulink's default)
  // Steps tried per simulated second before the run stops as stiff, 1/s, dopri5; > 0. Not in the
  // job spec: only the verification (server/jobs/run/verification.h) raises it.
  double max_steps_per_second = kMaxStepsPerSecond;
};

struct Scenario {
  std::string name;
  Vector6 q0 = Vector6::Zero();   // rad
  Vector6 qd0 = Vector6::Zero();  // rad/s
  double duration = 5.0;          // s
  double dt = 1e-3;               // RK4's step, and the sample period of diagnostics and traces, s
  SolverOptions solver;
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

// The largest step dopri5 takes in `scenario`: its max_step, or duration / 50 when that is 0, s.
double MaxStep(const Scenario& scenario);

// INVALID_ARGUMENT naming the field ("rtol: ..."): an unknown solver, rtol not in [1e-14, 0.1],
// atol not in (0, 1], max_step not in [0, duration]; NaN fails every test.
absl::Status ValidateSolverOptions(const SolverOptions& solver, double duration);

// INVALID_ARGUMENT naming the field when a scenario cannot be simulated: non-finite state,
// duration or dt out of range, tolerances that are not finite or out of [1e-14, 0.1] (rtol) and
// (0, 1] (atol), a max_step < 0 or > duration, no trajectory, or a per-joint limit that is not
// positive.
absl::Status ValidateScenario(const Scenario& scenario);

}  // namespace pumatune::sim
