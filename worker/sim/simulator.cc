#include "worker/sim/simulator.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "worker/sim/no_malloc.h"

namespace pumatune::sim {

using robot::kDof;

// Smaller changes of θd than this between t = 0 and T count as no step for the overshoot, rad.
constexpr double kMinStep = 1e-9;

Simulator::Simulator(const robot::Model& model, const Scenario& scenario,
                     const control::MracGains& gains, const SimOptions& options)
    : model_(model),
      scenario_(scenario),
      gains_(gains),
      options_(options),
      loop_(model_, scenario_, gains_, options_.reference, options_.fitness_reference),
      steps_(std::lround(std::ceil(scenario.duration / scenario.dt - 1e-9))),
      tau_limit_(scenario.actuators.Limits(model)),
      x_(loop_.Initial()) {
  // The settling band and the overshoot reference come from the desired trajectory alone.
  Vector6 span = Vector6::Zero();
  for (long k = 0; k <= steps_; ++k) {
    span = span.cwiseMax((scenario.trajectory->At(k * scenario.dt).theta - scenario.q0).cwiseAbs());
  }
  band_ = (0.02 * span).unaryExpr([](double b) { return b > 0 ? b : 1e-3; });
  theta_final_ = scenario.trajectory->At(scenario.duration).theta;
  delta_ = theta_final_ - scenario.q0;
}

void Simulator::Sample(double t, const Signals& s, TraceSink* trace) {
  const Vector6 q = x_.segment<kDof>(kQ);
  const Vector6 abs_error = s.error.cwiseAbs();
  sum_sq_error_ += s.error.cwiseAbs2();
  max_error_ = max_error_.cwiseMax(abs_error);
  max_tau_ = max_tau_.cwiseMax(s.tau_cmd.cwiseAbs());
  for (int i = 0; i < kDof; ++i) {
    if (std::abs(s.desired.theta[i] - q[i]) > band_[i]) settling_[i] = t;
    if (std::abs(s.tau_cmd[i]) > tau_limit_[i]) saturated_[i] += 1;
    if (std::abs(delta_[i]) > kMinStep) {
      const double past = std::copysign(1.0, delta_[i]) * (q[i] - theta_final_[i]);
      overshoot_[i] = std::max(overshoot_[i], 100.0 * past / std::abs(delta_[i]));
    }
  }
  ++samples_;
  if (trace != nullptr) {
    trace->Record({t, x_.segment<kDof>(kXm), q, x_.segment<kDof>(kQd), s});
  }
}

bool Simulator::Step(TraceSink* trace) {
  if (done_) return false;
  const absl::Time start = absl::Now();
  [[maybe_unused]] NoMallocScope no_malloc;
  const double dt = scenario_.dt;
  const double t = step_ * dt;
  // Classical RK4: x += dt/6 (k1 + 2 k2 + 2 k3 + k4).
  loop_.Derivative(t, x_, k1_, &signals_);
  Sample(t, signals_, trace);
  if (step_ == steps_) {
    done_ = true;
    t_stop_ = t;
  } else {
    tmp_ = x_ + (0.5 * dt) * k1_;
    loop_.Derivative(t + 0.5 * dt, tmp_, k2_, nullptr);
    tmp_ = x_ + (0.5 * dt) * k2_;
    loop_.Derivative(t + 0.5 * dt, tmp_, k3_, nullptr);
    tmp_ = x_ + dt * k3_;
    loop_.Derivative(t + dt, tmp_, k4_, nullptr);
    x_ += (dt / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
    ++step_;
    // Divergence (SPEC 4): non-finite, |q| > 4π or |qd| > 50 rad/s stops the run here.
    if (!x_.allFinite() || x_.segment<kDof>(kQ).cwiseAbs().maxCoeff() > kMaxAbsQ ||
        x_.segment<kDof>(kQd).cwiseAbs().maxCoeff() > kMaxAbsQd) {
      diverged_ = true;
      done_ = true;
      t_stop_ = step_ * dt;
    }
  }
  wall_time_ += absl::ToDoubleSeconds(absl::Now() - start);
  return !done_;
}

SimResult Simulator::Run(TraceSink* trace) {
  while (Step(trace)) {
  }
  return Result();
}

SimResult Simulator::Result() const {
  SimResult result;
  Diagnostics& d = result.diagnostics;
  const double T = scenario_.duration;
  d.diverged = diverged_;
  d.t_stop = t_stop_;
  d.wall_time = wall_time_;
  d.rms_error = (sum_sq_error_ / static_cast<double>(samples_)).cwiseSqrt();
  d.max_error = max_error_;
  d.overshoot = overshoot_;
  d.max_tau = max_tau_;
  d.saturation_fraction = saturated_ / static_cast<double>(samples_);
  d.settling_time = settling_;
  if (!diverged_) {
    for (int i = 0; i < kDof; ++i) {
      // Still outside the band at the end: not settled within the run.
      if (settling_[i] >= t_stop_) d.settling_time[i] = T;
    }
  }
  result.J = diverged_ ? 1e6 * (2.0 - t_stop_ / T) : std::sqrt(x_[kCost]);
  return result;
}

absl::StatusOr<SimResult> Simulate(const robot::Model& model, const Scenario& scenario,
                                   const control::MracGains& gains, const SimOptions& options,
                                   TraceSink* trace) {
  if (absl::Status status = ValidateScenario(scenario); !status.ok()) return status;
  for (int k = 0; k < kGainCount; ++k) {
    if (!gains.initial[k].allFinite() || !std::isfinite(gains.rate[k])) {
      return absl::InvalidArgumentError(absl::StrCat("gains: ", control::kGainNames[k], " or ",
                                                     control::kRateNames[k], " is not finite"));
    }
  }
  Simulator simulator(model, scenario, gains, options);
  return simulator.Run(trace);
}

}  // namespace pumatune::sim
