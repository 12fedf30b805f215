// The Dormand–Prince 5(4) Runge–Kutta pair (Dormand & Prince 1980; Hairer, Nørsett & Wanner,
// Solving Ordinary Differential Equations I, 2nd ed., II.5, Table 5.2 and the dense output of
// eq. 5.7, as in their code DOPRI5), the solver of Simulink's ode45. One step of size h from
// (t, x) with the FSAL derivative ẋ = f(t, x) gives the 5th-order solution x₁, its own
// derivative f(t + h, x₁) (the next step's first stage), and the error estimate x₁ − x̂₁ against
// the embedded 4th-order solution. The step is driven by its caller: Trial, then Accept or a
// new Trial with a smaller h. Allocation-free after construction.
#pragma once

#include "absl/functional/function_ref.h"
#include "worker/sim/state.h"

namespace pumatune::sim {

// ẋ = f(t, x): writes f(t, x) into its last argument.
using Rhs = absl::FunctionRef<void(double t, const State& x, State& xdot)>;

class Dopri5 {
 public:
  // Starts at (t, x) with ẋ = f(t, x) already evaluated (after a break point, evaluated anew).
  void Reset(double t, const State& x, const State& xdot);

  // Computes the step (t, x) → (t + h, x₁) into the trial buffers and returns its error norm
  // (SPEC 9): sqrt(mean_i ((x₁ − x̂₁)_i / (atol_i + rtol · max(|x_i|, |x₁_i|)))²) over the
  // components with a finite atol_i (an infinite atol_i leaves a component out of the test).
  double Trial(Rhs f, double h, const State& atol, double rtol);

  // Makes the last trial the current state, and its step the interval of DenseAt.
  void Accept();

  const State& trial_x() const { return x1_; }
  const State& trial_xdot() const { return k7_; }

  // The 4th-order dense output x(t₀ + θh) of the last trial (HNW eq. 5.7), for
  // t₀ ≤ τ ≤ t₀ + h; after Accept, of the step just accepted.
  void DenseAt(double tau, State& out);

  double t() const { return t_; }
  const State& x() const { return x_; }
  const State& xdot() const { return k1_; }

 private:
  void PrepareDense();

  double t_ = 0;
  double t0_ = 0, h_ = 0;  // the last trial's start and size
  bool dense_ready_ = false;
  State x_, x1_, k1_, k2_, k3_, k4_, k5_, k6_, k7_, tmp_;
  // Dense output coefficients of the last trial (HNW's rcont1..5).
  State r1_, r2_, r3_, r4_, r5_;
};

// The step-size controller of DOPRI5 (HNW II.4, eq. 4.13, and the PI control of
// Gustafsson 1991 as in DOPRI5: β = 0.04): h_new = h · clamp(0.9 · err^−(0.2 − 0.75 β) ·
// err_prev^β, 0.2, 10), with no growth right after a rejection.
class StepController {
 public:
  // The next step after a trial with error norm `err` (accepted when err ≤ 1).
  double Next(double h, double err, bool accepted);

 private:
  double err_prev_ = 1e-4;
  bool rejected_ = false;
};

// HNW II.4's starting step: h₀ from ‖x₀‖, ‖f(t₀, x₀)‖ and one explicit Euler step (one more
// evaluation of f), at most h_max.
double InitialStep(Rhs f, double t, const State& x, const State& xdot, const State& atol,
                   double rtol, double h_max, State& work1, State& work2);

}  // namespace pumatune::sim
