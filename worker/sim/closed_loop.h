// The MRAC closed loop as one ODE ẋ = f(t, x) over the robot, the reference model, the fitness
// integral and the gain integrals (SPEC 2–4), with the state layout of state.h.
#pragma once

#include <array>
#include <cmath>

#include "worker/control/adaptation.h"
#include "worker/control/gains.h"
#include "worker/control/reference_model.h"
#include "worker/robot/data.h"
#include "worker/robot/model.h"
#include "worker/sim/scenario.h"
#include "worker/sim/state.h"

namespace pumatune::sim {

// What the fitness measures the joint error against (SPEC 4): the reference model xm (default)
// or the desired trajectory θd.
enum class FitnessReference { kReferenceModel, kDesired };

struct SimOptions {
  control::ReferenceModel reference;
  FitnessReference fitness_reference = FitnessReference::kReferenceModel;
  control::AdaptationOptions adaptation;
};

// The signals of the loop at one instant, for diagnostics and traces.
struct Signals {
  Desired desired;
  Vector6 tau_cmd;                            // the control law's output, N·m
  Vector6 tau;                                // after saturation, N·m
  Vector6 error;                              // x_ref − q, rad
  std::array<Vector6, kGainCount> gain_diag;  // diagonals of Kp(t), Kv(t), Mp(t), Mv(t), Ma(t)
};

// Per joint, which side of its torque limit a step integrates: −1 saturated at −τmax, +1 at
// +τmax, 0 unsaturated (τ = τ_cmd, even past the limit until the crossing is located).
using SaturationModes = std::array<int, robot::kDof>;

class ClosedLoop {
 public:
  // Holds references to its arguments, which must outlive it.
  ClosedLoop(const robot::Model& model, const Scenario& scenario, const control::MracGains& gains,
             const SimOptions& options);

  int size() const { return size_; }

  // x(0): q(0), qd(0) from the scenario, xm(0) = q(0), ẋm(0) = 0, all integrals 0.
  State Initial() const;

  // ẋ = f(t, x). Fills `signals` when it is not null.
  void Derivative(double t, const State& x, State& xdot, Signals* signals);

  // The control law (eq. 13) and saturation at (t, x), without the dynamics.
  void Control(double t, const State& x, Signals& signals) const;

  // The scenario's piece in force (disturbances and trajectory piece) is the one at t_piece, for
  // an integrator that stops at the break points and passes a time inside the current segment;
  // NaN (the default) takes it at each t, as fixed-step RK4 does.
  void SetPiece(double t_piece) { t_piece_ = t_piece; }

  // Saturation by frozen modes (a step of an integrator that locates the crossings), or by
  // clipping at each evaluation when null (the default).
  void SetSaturationModes(const SaturationModes* modes) { modes_ = modes; }

  // The modes that clipping τ_cmd at the limits gives: sign(τ_cmd,i) where |τ_cmd,i| > τmax,i.
  SaturationModes ClipModes(const Vector6& tau_cmd) const;

  // τmax, the effort's torque scale (Actuators::Scale).
  const Vector6& tau_norm() const { return tau_norm_; }

  // Whether any joint has a finite torque limit.
  bool limited() const { return limited_; }

 private:
  // The gain-integral derivatives (eq. 26 and adaptation.h) go to `xdot` when it is not null.
  void Law(double t, const State& x, Signals& signals, State* xdot) const;
  void GainDerivatives(const State& x, const Vector6& r,
                       const std::array<const Vector6*, kGainCount>& signal, const Signals& s,
                       State& xdot) const;
  double Piece(double t) const { return std::isnan(t_piece_) ? t : t_piece_; }

  const robot::Model& model_;
  const Scenario& scenario_;
  const control::MracGains& gains_;
  const SimOptions& options_;
  const bool full_;
  const int size_;
  const Vector6 tau_limit_;
  const Vector6 tau_norm_;
  const bool limited_;
  const Vector6 p12_, p22_;
  double t_piece_;
  const SaturationModes* modes_ = nullptr;
  robot::Data data_;
  Signals signals_;
};

}  // namespace pumatune::sim
