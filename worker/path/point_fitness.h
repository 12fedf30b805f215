// The fitness of one path point's GA inverse kinematics (SPEC 6; paper eq. 28): for the next
// flange position p_k from the previous joint solution θ_{k−1}, over θ (6 genes, rad),
//   f(θ) = ‖p(θ) − p_k‖² / tol² + λ KE + w (Σ_i max(0, |Δθ_i| / ε_i − 1)²
//                                          + Σ_i max(0, |τ_i| / τmax_i − 1)²),
// with Δθ = θ − θ_{k−1}, the kinetic energy of the move in the segment time Δt
//   KE = ½ Δθᵀ M(θ_{k−1}) Δθ / Δt²,
// and eq. 28's constraints |Δθ_i| ≤ ε_i and |τ_i| ≤ τmax_i (Table 4) as penalties of weight w.
// τ is the torque of the rest-to-rest cubic move θ(s) = θ_{k−1} + Δθ (3s² − 2s³), s = t / Δt,
// by inverse dynamics (RNEA, with gravity and the model's friction and armature) at s = 0, ½ and 1.
// Units: m, rad, s, J, N·m.
#pragma once

#include "absl/status/status.h"
#include "worker/robot/model.h"
#include "worker/robot/types.h"

namespace pumatune::path {

using robot::Vector3;
using robot::Vector6;

struct PointProblem {
  Vector3 target = Vector3::Zero();              // p_k, m
  Vector6 previous = Vector6::Zero();            // θ_{k−1}, rad
  double tolerance = 1e-3;                       // tol, m, > 0
  double lambda = 1.0;                           // λ, 1/J, ≥ 0
  Vector6 step_bound = Vector6::Constant(0.05);  // ε_i, rad, > 0
  double segment_time = 0.1;                     // Δt, s, > 0
};

// INVALID_ARGUMENT naming the proto field (target, previous, tolerance_m, lambda, step_bound,
// segment_time_s) and the reason, for non-finite or out-of-range values.
absl::Status ValidatePointProblem(const PointProblem& problem);

// The penalty weight w: a constraint violated by 1 % costs w · 1e-4 = 1e4, as much as a position
// error of 100 tol, so any violation outweighs the position and energy terms of a feasible θ.
inline constexpr double kPenaltyWeight = 1e8;

// Diagnostics of an evaluation, in this order: position_error (m), kinetic_energy (J),
// max_torque_ratio, max_step_ratio.
inline constexpr int kPointDiagnostics = 4;

struct PointEvaluation {
  double fitness = 0;
  Vector3 reached = Vector3::Zero();  // p(θ), the flange position at θ, m
  double position_error = 0;          // ‖p(θ) − p_k‖, m
  double kinetic_energy = 0;          // KE, J
  double max_torque_ratio = 0;        // max_i |τ_i| / τmax_i over the three samples of the move
  double max_step_ratio = 0;          // max_i |Δθ_i| / ε_i
};

// f(θ) and its terms for a problem that passed ValidatePointProblem. Deterministic and
// allocation-free; thread-safe on a shared model.
PointEvaluation EvaluatePoint(const robot::Model& model, const PointProblem& problem,
                              const Vector6& theta);

}  // namespace pumatune::path
