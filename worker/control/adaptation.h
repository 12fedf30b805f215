// Robust modifications of the adaptation law (SPEC 2, eq. 26), all off by default so that eq. 26
// holds unchanged. With K(t) = K(0) + rate · I(t), each modification acts on İ:
//   σ-modification (Ioannou & Kokotovic 1983; Ioannou & Sun, Robust Adaptive Control, 1996,
//     §8.5.2, "fixed σ" leakage toward the initial value):
//       K̇ = rate · r sᵀ − σ (K − K(0)),   i.e.  İ = r sᵀ − σ I;
//   projection (Ioannou & Sun 1996, §4.4.2 and §8.5.4): each diagonal entry K_ii stays in
//     [lo_K, hi_K]; İ_ii = 0 while K_ii is on or past a bound and K̇_ii points outward, and the
//     control law uses K_ii clamped to the box;
//   anti-windup (conditional integration, Åström & Hägglund, Advanced PID Control, 2006, §3.5,
//     made continuous at the limit): the row of İ that drives joint i's torque is scaled by
//     τ_i / τ_cmd,i, 1 while joint i is within its limit and → 0 as the command winds up past it.
//     Stopping it outright (a factor 0 past the limit) makes the right-hand side jump at the
//     limit, and with fast adaptation the loop then slides along |τ_cmd,i| = τmax,i, switching
//     at every step (a Filippov sliding mode the solver can only chatter through); the
//     continuous factor leaves no jump, so the limit is crossed, not slid along.
#pragma once

#include <array>
#include <limits>
#include <string>

#include "absl/status/status.h"
#include "worker/control/gains.h"

namespace pumatune::control {

inline constexpr double kMaxSigma = 1e3;  // 1/s

struct AdaptationOptions {
  double sigma = 0;  // leakage rate, 1/s, in [0, 1e3]
  bool project = false;
  // The box of each adapted gain's diagonal entries, in GainIndex order, in the gain's units.
  std::array<double, kGainCount> lo = {
      -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
      -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
      -std::numeric_limits<double>::infinity()};
  std::array<double, kGainCount> hi = {
      std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
      std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
      std::numeric_limits<double>::infinity()};
  bool freeze_on_saturation = false;  // anti-windup
};

// INVALID_ARGUMENT naming the field: sigma not in [0, 1e3] (NaN fails), a box with lo > hi or a
// NaN bound ("lo[Kp]: ...").
absl::Status ValidateAdaptationOptions(const AdaptationOptions& options);

// "eq. 26", or the modifications in force, e.g. "sigma 0.1/s, projection, anti-windup".
std::string AdaptationName(const AdaptationOptions& options);

}  // namespace pumatune::control
