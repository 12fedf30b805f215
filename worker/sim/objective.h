// What a tuning scenario asks of the closed loop beyond the paper's J (issue "Tuning a control
// engineer would deploy"): weighted objective terms, and requirements stated as bounds, each a
// hard constraint (feasibility first, Deb 2000) or a soft one (a weighted penalty).
// Units: s, rad, %, and torques as fractions of τmax (closed_loop.h's tau_norm).
#pragma once

#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "worker/sim/simulator.h"

namespace pumatune::sim {

// The objective of one run: tracking · J + effort · ∫‖τ ⊘ τmax‖² dt + torque_rate ·
// ∫‖τ̇ ⊘ τmax‖² dt + saturation · (time in saturation, s); a diverged or stiff run scores its J
// penalty whatever the weights, so that stopping early never pays.
struct ObjectiveWeights {
  double tracking = 1;
  double effort = 0;
  double torque_rate = 0;
  double saturation = 0;
};

// INVALID_ARGUMENT naming the weight ("effort: ..."): a weight that is negative or not finite, or
// all four 0.
absl::Status ValidateObjectiveWeights(const ObjectiveWeights& weights);

double Objective(const ObjectiveWeights& weights, const SimResult& result);

enum class RequirementKind {
  kOvershoot,     // overshoot_i ≤ bound, %
  kSettlingTime,  // settling_time_i ≤ bound, s
  kPeakTorque,    // max_t |τ_cmd,i| / τmax_i ≤ bound (1: the actuator limit)
  kFinalError,    // |θd(T) − q(T)|_i ≤ bound, rad
};

absl::StatusOr<RequirementKind> ParseRequirementKind(absl::string_view name);
std::string RequirementKindName(RequirementKind kind);

struct Requirement {
  RequirementKind kind = RequirementKind::kOvershoot;
  double bound = 0;  // > 0 and finite, in the kind's unit
  bool hard = true;
  double weight = 1;  // of a soft requirement's violation in the objective, ≥ 0
};

// INVALID_ARGUMENT naming the field ("bound: ...", "weight: ..."): a bound that is not finite
// and > 0, a weight that is negative or not finite.
absl::Status ValidateRequirement(const Requirement& requirement);

// A diverged or stiff run violates every requirement by this · (2 − t_stop / T).
inline constexpr double kStoppedViolation = 1e3;

// The requirement's violation in `result`: Σ_i max(0, value_i − bound) / bound over the joints
// (0 when met), dimensionless; `tau_norm` is τmax per joint, N·m.
double Violation(const Requirement& requirement, const SimResult& result, const Vector6& tau_norm,
                 double duration);

// "overshoot <= 5 %", "peak |tau| <= 1 tau_max (soft, weight 10)".
std::string RequirementName(const Requirement& requirement);

}  // namespace pumatune::sim
