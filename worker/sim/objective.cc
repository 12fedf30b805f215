#include "worker/sim/objective.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace pumatune::sim {
namespace {

struct KindInfo {
  RequirementKind kind;
  const char* name;    // as ParseRequirementKind takes it
  const char* symbol;  // of the bounded quantity
  const char* unit;
};

constexpr std::array<KindInfo, 4> kKinds = {{
    {RequirementKind::kOvershoot, "overshoot", "overshoot", "%"},
    {RequirementKind::kSettlingTime, "settling_time", "settling", "s"},
    {RequirementKind::kPeakTorque, "peak_torque", "peak |tau|", "tau_max"},
    {RequirementKind::kFinalError, "final_error", "final |theta_d - q|", "rad"},
}};

const KindInfo& Info(RequirementKind kind) {
  return *std::find_if(kKinds.begin(), kKinds.end(),
                       [kind](const KindInfo& info) { return info.kind == kind; });
}

bool Stopped(const SimResult& result) {
  return result.diagnostics.diverged || result.diagnostics.stiff;
}

// The penalty scale of a run stopped at t_stop: 1 at T, 2 at 0.
double Earliness(const SimResult& result, double duration) {
  return 2.0 - result.diagnostics.t_stop / duration;
}

}  // namespace

absl::Status ValidateObjectiveWeights(const ObjectiveWeights& w) {
  for (const auto& [name, value] : {std::pair<const char*, double>{"tracking", w.tracking},
                                    {"effort", w.effort},
                                    {"torque_rate", w.torque_rate},
                                    {"saturation", w.saturation}}) {
    if (!(std::isfinite(value) && value >= 0)) {
      return absl::InvalidArgumentError(
          absl::StrFormat("%s: must be finite and >= 0, got %g", name, value));
    }
  }
  if (w.tracking + w.effort + w.torque_rate + w.saturation == 0) {
    return absl::InvalidArgumentError("tracking: at least one term needs a weight > 0");
  }
  return absl::OkStatus();
}

double Objective(const ObjectiveWeights& w, const SimResult& result) {
  if (Stopped(result)) return result.J;
  const Diagnostics& d = result.diagnostics;
  return w.tracking * result.J + w.effort * d.effort + w.torque_rate * d.torque_rate +
         w.saturation * d.saturation_time;
}

absl::StatusOr<RequirementKind> ParseRequirementKind(absl::string_view name) {
  for (const KindInfo& info : kKinds) {
    if (name == info.name) return info.kind;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("unknown requirement '", name,
                   "'; expected overshoot, settling_time, peak_torque or "
                   "final_error"));
}

std::string RequirementKindName(RequirementKind kind) { return Info(kind).name; }

absl::Status ValidateRequirement(const Requirement& r) {
  if (!(std::isfinite(r.bound) && r.bound > 0)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("bound: must be finite and > 0 (%s), got %g", Info(r.kind).unit, r.bound));
  }
  if (!(std::isfinite(r.weight) && r.weight >= 0)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("weight: must be finite and >= 0, got %g", r.weight));
  }
  return absl::OkStatus();
}

double Violation(const Requirement& r, const SimResult& result, const Vector6& tau_norm,
                 double duration) {
  if (Stopped(result)) return kStoppedViolation * Earliness(result, duration);
  const Diagnostics& d = result.diagnostics;
  Vector6 value = Vector6::Zero();
  switch (r.kind) {
    case RequirementKind::kOvershoot:
      value = d.overshoot;
      break;
    case RequirementKind::kSettlingTime:
      value = d.settling_time;
      break;
    case RequirementKind::kPeakTorque:
      value = d.max_tau.cwiseQuotient(tau_norm);
      break;
    case RequirementKind::kFinalError:
      value = d.final_error;
      break;
  }
  return ((value.array() - r.bound).max(0.0) / r.bound).sum();
}

std::string RequirementName(const Requirement& r) {
  const KindInfo& info = Info(r.kind);
  std::string name = absl::StrFormat("%s <= %g %s", info.symbol, r.bound, info.unit);
  if (!r.hard) absl::StrAppendFormat(&name, " (soft, weight %g)", r.weight);
  return name;
}

}  // namespace pumatune::sim
