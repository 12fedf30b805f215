// Fixed-step RK4 over the whole MRAC closed-loop state, with the fitness and diagnostics of
// SPEC 4. Units: s, rad, N·m.
#pragma once

#include "absl/status/statusor.h"
#include "worker/sim/closed_loop.h"
#include "worker/sim/trace.h"

namespace pumatune::sim {

struct SimOptions {
  control::ReferenceModel reference;
  FitnessReference fitness_reference = FitnessReference::kReferenceModel;
};

// Per-joint figures over the samples at every integration step.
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
  bool diverged = false;
  double t_stop = 0;     // s: the duration, or where a diverging run was stopped
  double wall_time = 0;  // s
};

struct SimResult {
  // J = sqrt(∫0^T ‖x_ref − q‖² dt), or the divergence penalty 1e6 · (2 − t_stop / T).
  double J = 0;
  Diagnostics diagnostics;
};

// Limits beyond which a run counts as diverged (SPEC 4).
inline constexpr double kMaxAbsQ = 4 * 3.14159265358979323846;  // rad
inline constexpr double kMaxAbsQd = 50.0;                       // rad/s

// A closed-loop simulation advanced one RK4 step at a time. Allocation-free after construction.
// Holds its own copies of the scenario, gains and options; `model` must outlive it.
class Simulator {
 public:
  Simulator(const robot::Model& model, const Scenario& scenario, const control::MracGains& gains,
            const SimOptions& options = {});

  // Advances one step of dt, sampling the signals at its start into the diagnostics (and into
  // `trace`, when given). Returns false once the run has ended (duration reached or diverged); the
  // final call also samples the end state.
  bool Step(TraceSink* trace = nullptr);

  const State& state() const { return x_; }
  double time() const { return step_ * scenario_.dt; }

  // Runs the remaining steps and returns J and the diagnostics.
  SimResult Run(TraceSink* trace = nullptr);

 private:
  void Sample(double t, const Signals& signals, TraceSink* trace);
  SimResult Result() const;

  const robot::Model& model_;
  const Scenario scenario_;
  const control::MracGains gains_;
  const SimOptions options_;
  ClosedLoop loop_;
  const long steps_;
  const Vector6 tau_limit_;
  long step_ = 0;
  bool done_ = false;
  State x_, k1_, k2_, k3_, k4_, tmp_;
  Signals signals_;

  // Diagnostics accumulators.
  Vector6 band_, delta_, theta_final_;
  Vector6 sum_sq_error_ = Vector6::Zero(), max_error_ = Vector6::Zero();
  Vector6 settling_ = Vector6::Zero(), overshoot_ = Vector6::Zero(), max_tau_ = Vector6::Zero();
  Vector6 saturated_ = Vector6::Zero();
  long samples_ = 0;
  bool diverged_ = false;
  double t_stop_ = 0;
  double wall_time_ = 0;
};

// Validates the scenario and the gains (all finite), then simulates.
absl::StatusOr<SimResult> Simulate(const robot::Model& model, const Scenario& scenario,
                                   const control::MracGains& gains, const SimOptions& options = {},
                                   TraceSink* trace = nullptr);

}  // namespace pumatune::sim
