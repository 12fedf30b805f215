// The MRAC closed loop's state vector (SPEC 2–4) and its layout:
//   [q (6), qd (6), xm (6), ẋm (6), ∫‖x_ref − q‖² dt (1), ∫‖τ ⊘ τmax‖² dt (1),
//    ∫ r sᵀ dt for s = ε, ε̇, θd, θ̇d, θ̈d]
// where the gain integrals are 5 × 6 values (diagonal) or 5 × 36 (full, column-major 6×6).
#pragma once

#include <Eigen/Core>

#include "worker/control/gains.h"
#include "worker/robot/types.h"

namespace pumatune::sim {

using control::kGainCount;

inline constexpr int kQ = 0, kQd = 6, kXm = 12, kXmd = 18, kCost = 24, kEffort = 25,
                     kGainIntegrals = 26;
inline constexpr int kMaxStates = kGainIntegrals + kGainCount * robot::kDof * robot::kDof;
// Fixed capacity, run-time size: no heap allocation.
using State = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStates, 1>;

}  // namespace pumatune::sim
