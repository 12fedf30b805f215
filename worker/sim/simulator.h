// The MRAC closed-loop simulation with the fitness and diagnostics of SPEC 4, integrated by the
// error-controlled Dormand–Prince 5(4) pair (default) or fixed-step RK4 (SPEC 9). Diagnostics
// and traces are sampled at the fixed period dt: RK4's steps, or dopri5's dense output.
// Units: s, rad, N·m.
//
// dopri5 integrates segment by segment between the scenario's break points (the start and end
// of each disturbance, the trajectory's switches), evaluating each segment's piece on both of
// its ends, and locates every saturation edge: a step integrates with each joint's saturation
// mode frozen, and a step over which a mode changes is retaken to end at the crossing, found by
// bisection on the dense output (as Simulink's zero-crossing detection of its Saturation block).
// The absolute tolerance of each part of the state (state.h), from the scenario's atol:
//   q, qd, xm, ẋm:       atol (rad, rad/s)
//   ∫‖x_ref − q‖² dt:    atol² (rad²·s), so that J = √(∫…) gets about atol's relative accuracy
//   ∫‖τ ⊘ τmax‖² dt:     atol (s), a dimensionless integrand
//   gain integral of K:  kGainAtol · atol / rate_K (excluded when rate_K = 0), so that K(t) is
//                        accurate to kGainAtol · atol in its own units.
#pragma once

#include <limits>
#include <vector>

#include "absl/status/statusor.h"
#include "worker/sim/closed_loop.h"
#include "worker/sim/dopri5.h"
#include "worker/sim/trace.h"

namespace pumatune::sim {

// dopri5's guard against stiffness and cost (issue "A simulation the GA cannot fool"): a run
// stops as `stiff` when the error control asks for a step below kMinStep, or when it has tried
// more than SolverOptions::max_steps_per_second steps per simulated second (kMaxStepsPerSecond
// by default, scenario.h). It scores the divergence penalty.
inline constexpr double kMinStep = 1e-10;  // s
inline constexpr double kGainAtol = 1e5;   // gain units per rad of atol

struct SolverStats {
  long steps_accepted = 0;
  long steps_rejected = 0;
  // The smallest step the error control chose, s (steps cut short to land on a break point or a
  // saturation edge not counted); RK4: dt.
  double min_step = std::numeric_limits<double>::infinity();
  long saturation_edges = 0;  // located crossings of a torque limit
};

// Per-joint figures over the samples at the fixed period dt.
struct Diagnostics {
  Vector6 rms_error = Vector6::Zero();  // RMS of x_ref − q, rad
  Vector6 max_error = Vector6::Zero();  // max |x_ref − q|, rad
  // Last time |θd − q| exceeds 2 % of the largest |θd − q(0)| (1 mrad if that is 0); the
  // duration if it is still outside at the end, s.
  Vector6 settling_time = Vector6::Zero();
  // max(0, max_t sign(Δ) (q − θd(T))) / |Δ| with Δ = θd(T) − q(0), in %; 0 when |Δ| < 1e-9.
  Vector6 overshoot = Vector6::Zero();
  Vector6 max_tau = Vector6::Zero();              // max |commanded tau|, N·m
  Vector6 saturation_fraction = Vector6::Zero();  // fraction of samples with |tau_cmd| > limit
  Vector6 final_error = Vector6::Zero();          // |θd − q| at t_stop, rad
  // The objective's terms besides J (objective.h), with τmax the actuator limit where finite and
  // the model's Table 4 tau_max elsewhere:
  double effort = 0;  // ∫0^T ‖τ ⊘ τmax‖² dt of the applied τ, s
  // Σ_k ‖(τ_k − τ_(k−1)) ⊘ τmax‖² / (t_k − t_(k−1)) over the samples, ≈ ∫‖τ̇ ⊘ τmax‖² dt, 1/s
  double torque_rate = 0;
  double saturation_time = 0;  // Σ_i saturation_fraction_i · T, s
  bool diverged = false;       // non-finite, |q| > 4π or |qd| > 50 rad/s (SPEC 4)
  bool stiff = false;          // stopped by the step floor or the step budget
  double t_stop = 0;           // s: the duration, or where a diverging or stiff run was stopped
  SolverStats solver;
  double wall_time = 0;  // s
};

struct SimResult {
  // J = sqrt(∫0^T ‖x_ref − q‖² dt), or the penalty 1e6 · (2 − t_stop / T) of a diverged or stiff
  // run: worse than any finished run, and worse the earlier it stopped.
  double J = 0;
  Diagnostics diagnostics;
};

// Limits beyond which a run counts as diverged (SPEC 4).
inline constexpr double kMaxAbsQ = 4 * 3.14159265358979323846;  // rad
inline constexpr double kMaxAbsQd = 50.0;                       // rad/s

// A closed-loop simulation advanced one accepted step at a time. Allocation-free after
// construction. Holds its own copies of the scenario, gains and options; `model` must outlive it.
class Simulator {
 public:
  Simulator(const robot::Model& model, const Scenario& scenario, const control::MracGains& gains,
            const SimOptions& options = {});

  // Advances one accepted step, sampling the signals at the sample times it covers into the
  // diagnostics (and into `trace`, when given). Returns false once the run has ended (duration
  // reached, diverged or stiff); the final call also samples the end state.
  bool Step(TraceSink* trace = nullptr);

  const State& state() const;
  double time() const;

  // Runs the remaining steps and returns J and the diagnostics.
  SimResult Run(TraceSink* trace = nullptr);

 private:
  bool StepRk4(TraceSink* trace);
  bool StepDopri5(TraceSink* trace);
  void StartDopri5();
  // Whether a saturation mode changes over the trial step [t0, t1]; if so, `t_edge` gets the
  // first crossing (to kEdgeBisections halvings of the step) and `next_modes` the modes after it.
  bool FindSaturationEdge(double t0, double t1, double& t_edge, SaturationModes& next_modes);
  void SampleDense(double t_end, TraceSink* trace);
  void Sample(double t, const State& x, const Signals& signals, TraceSink* trace);
  bool Diverged(const State& x) const;
  void Stop(double t, bool stiff, bool diverged);
  double SampleTime(long k) const;
  SimResult Result() const;

  const robot::Model& model_;
  const Scenario scenario_;
  const control::MracGains gains_;
  const SimOptions options_;
  ClosedLoop loop_;
  const long steps_;  // sample periods (RK4 steps) in the duration
  const Vector6 tau_limit_;
  long step_ = 0;
  bool done_ = false;
  State x_, k1_, k2_, k3_, k4_, tmp_;
  Signals signals_;

  // dopri5.
  Dopri5 dopri_;
  StepController controller_;
  State atol_, work1_, work2_;
  std::vector<double> breaks_;  // 0, the break points, duration
  size_t segment_ = 0;
  double h_ = 0;
  long attempts_ = 0, max_attempts_ = 0;
  long next_sample_ = 0;
  SaturationModes modes_{};
  bool started_ = false;

  // Diagnostics accumulators.
  Vector6 band_, delta_, theta_final_;
  Vector6 sum_sq_error_ = Vector6::Zero(), max_error_ = Vector6::Zero();
  Vector6 settling_ = Vector6::Zero(), overshoot_ = Vector6::Zero(), max_tau_ = Vector6::Zero();
  Vector6 saturated_ = Vector6::Zero();
  Vector6 tau_prev_ = Vector6::Zero(), final_error_ = Vector6::Zero();
  double torque_rate_ = 0, t_prev_ = 0;
  long samples_ = 0;
  bool diverged_ = false, stiff_ = false;
  double t_stop_ = 0;
  SolverStats stats_;
  double wall_time_ = 0;
};

// Validates the scenario and the gains (all finite), then simulates.
absl::StatusOr<SimResult> Simulate(const robot::Model& model, const Scenario& scenario,
                                   const control::MracGains& gains, const SimOptions& options = {},
                                   TraceSink* trace = nullptr);

}  // namespace pumatune::sim
