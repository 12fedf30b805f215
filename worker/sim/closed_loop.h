// The MRAC closed loop as one ODE ẋ = f(t, x) over the robot, the reference model, the fitness
// integral and the gain integrals (SPEC 2–4). State layout:
//   [q (6), qd (6), xm (6), ẋm (6), ∫‖x_ref − q‖² dt (1), ∫ r sᵀ dt for s = ε, ε̇, θd, θ̇d, θ̈d]
// where the gain integrals are 5 × 6 values (diagonal) or 5 × 36 (full, column-major 6×6).
#pragma once

#include <Eigen/Core>
#include <array>

#include "worker/control/gains.h"
#include "worker/control/reference_model.h"
#include "worker/robot/data.h"
#include "worker/robot/model.h"
#include "worker/sim/scenario.h"

namespace pumatune::sim {

using control::kGainCount;

inline constexpr int kQ = 0, kQd = 6, kXm = 12, kXmd = 18, kCost = 24, kGainIntegrals = 25;
inline constexpr int kMaxStates = kGainIntegrals + kGainCount * robot::kDof * robot::kDof;
// Fixed capacity, run-time size: no heap allocation.
using State = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStates, 1>;

// What the fitness measures the joint error against (SPEC 4): the reference model xm (default)
// or the desired trajectory θd.
enum class FitnessReference { kReferenceModel, kDesired };

// The signals of the loop at one instant, for diagnostics and traces.
struct Signals {
  Desired desired;
  Vector6 tau_cmd;                            // the control law's output, N·m
  Vector6 tau;                                // after saturation, N·m
  Vector6 error;                              // x_ref − q, rad
  std::array<Vector6, kGainCount> gain_diag;  // diagonals of Kp(t), Kv(t), Mp(t), Mv(t), Ma(t)
};

class ClosedLoop {
 public:
  ClosedLoop(const robot::Model& model, const Scenario& scenario, const control::MracGains& gains,
             const control::ReferenceModel& reference, FitnessReference fitness_reference);

  int size() const { return size_; }

  // x(0): q(0), qd(0) from the scenario, xm(0) = q(0), ẋm(0) = 0, all integrals 0.
  State Initial() const;

  // ẋ = f(t, x). Fills `signals` when it is not null.
  void Derivative(double t, const State& x, State& xdot, Signals* signals);

 private:
  const robot::Model& model_;
  const Scenario& scenario_;
  const control::MracGains& gains_;
  const control::ReferenceModel& reference_;
  const FitnessReference fitness_reference_;
  const bool full_;
  const int size_;
  const Vector6 tau_limit_;
  const Vector6 p12_, p22_;
  robot::Data data_;
};

}  // namespace pumatune::sim
