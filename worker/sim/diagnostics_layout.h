// The flat diagnostics vector of a tuning evaluation (tuning.h Evaluate), as workers return it
// and the coordinator stores it: its layout, the encoder of one run's block and its decoder, side
// by side, so that the workers, the coordinator's objectives and the CLI read one definition.
//
// Layout. One block per run (scenario k, variant v), k-major, of kScenarioFields +
// kJointFields · 6 values:
//   J, diverged (0 or 1), stiff (0 or 1), t_stop (s), steps_accepted, steps_rejected,
//   min_step (s; 0 when no step was accepted), effort (s), torque_rate (1/s),
//   saturation_time (s), objective (of this run, its soft penalties included),
//   then for each joint field, joints 1..6: rms_error (rad), max_error (rad), settling_time (s),
//   overshoot (%), max_tau (N·m), saturation_fraction, final_error (rad);
// then each requirement's violation, per run in block order; then the totals: objective (the
// fitness before the feasibility rule) and hard_violation.
#pragma once

#include <array>
#include <vector>

#include "absl/types/span.h"
#include "worker/sim/simulator.h"

namespace pumatune::sim {

// A run's scenario fields, by their offset in its block.
enum RunField : int {
  kRunJ = 0,
  kRunDiverged,
  kRunStiff,
  kRunTStop,
  kRunStepsAccepted,
  kRunStepsRejected,
  kRunMinStep,
  kRunEffort,
  kRunTorqueRate,
  kRunSaturationTime,
  kRunObjective,
  kScenarioFields,  // their count
};
inline constexpr int kJointFields = 7;
inline constexpr int kDiagnosticsPerRun = kScenarioFields + kJointFields * robot::kDof;

// The fields' names in layout order, as DiagnosticNames suffixes them ("step[0].J",
// "step[0].rms_error1").
inline constexpr std::array<const char*, kScenarioFields> kScenarioFieldNames = {
    "J",        "diverged", "stiff",       "t_stop",          "steps_accepted", "steps_rejected",
    "min_step", "effort",   "torque_rate", "saturation_time", "objective"};
inline constexpr std::array<const char*, kJointFields> kJointFieldNames = {
    "rms_error", "max_error",           "settling_time", "overshoot",
    "max_tau",   "saturation_fraction", "final_error"};

// Appends one run's block: `result` and the run's objective.
void AppendRunDiagnostics(const SimResult& result, double objective, std::vector<double>& out);

// The Diagnostics of one run's block (kDiagnosticsPerRun values), wall_time 0: what
// AppendRunDiagnostics wrote, a min_step of 0 for a run that accepted no step.
Diagnostics DecodeRunDiagnostics(absl::Span<const double> block);

}  // namespace pumatune::sim
