#include "worker/sim/simulator.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "worker/sim/no_malloc.h"

namespace pumatune::sim {

using robot::kDof;

// Smaller changes of θd than this between t = 0 and T count as no step for the overshoot, rad.
constexpr double kMinStepChange = 1e-9;
// A saturation edge is located to this fraction of the step over which a mode changed.
constexpr int kEdgeBisections = 48;

namespace {

// 0, the scenario's break points inside (0, T) in increasing order without repeats, and T.
std::vector<double> BreakPoints(const Scenario& s) {
  std::vector<double> b = {0.0};
  for (const Disturbance& d : s.disturbances) {
    for (double t : {d.t_start, d.t_end}) {
      if (t > 0 && t < s.duration) b.push_back(t);
    }
  }
  s.trajectory->AppendBreakPoints(s.duration, b);
  b.push_back(s.duration);
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end()), b.end());
  return b;
}

}  // namespace

Simulator::Simulator(const robot::Model& model, const Scenario& scenario,
                     const control::MracGains& gains, const SimOptions& options)
    : model_(model),
      scenario_(scenario),
      gains_(gains),
      options_(options),
      loop_(model_, scenario_, gains_, options_),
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

  if (scenario_.solver.kind == SolverKind::kDopri5) {
    breaks_ = BreakPoints(scenario_);
    max_attempts_ =
        std::lround(std::ceil(scenario_.solver.max_steps_per_second * scenario_.duration));
    const double atol = scenario_.solver.atol;
    atol_ = State::Constant(loop_.size(), atol);
    atol_[kCost] = atol * atol;
    atol_[kEffort] = atol;
    const int per_gain =
        gains_.parameterization == control::Parameterization::kFull ? kDof * kDof : kDof;
    for (int k = 0; k < kGainCount; ++k) {
      const double rate = std::abs(gains_.rate[k]);
      const double a = rate > 0 ? kGainAtol * atol / rate : std::numeric_limits<double>::infinity();
      atol_.segment(kGainIntegrals + k * per_gain, per_gain).setConstant(a);
    }
    work1_ = State::Zero(loop_.size());
    work2_ = State::Zero(loop_.size());
  }
}

const State& Simulator::state() const {
  return scenario_.solver.kind == SolverKind::kDopri5 && started_ ? dopri_.x() : x_;
}

double Simulator::time() const {
  if (scenario_.solver.kind == SolverKind::kRk4) return step_ * scenario_.dt;
  return started_ ? dopri_.t() : 0.0;
}

double Simulator::SampleTime(long k) const {
  return k >= steps_ ? scenario_.duration : k * scenario_.dt;
}

void Simulator::Sample(double t, const State& x, const Signals& s, TraceSink* trace) {
  const Vector6 q = x.segment<kDof>(kQ);
  const Vector6 abs_error = s.error.cwiseAbs();
  sum_sq_error_ += s.error.cwiseAbs2();
  max_error_ = max_error_.cwiseMax(abs_error);
  max_tau_ = max_tau_.cwiseMax(s.tau_cmd.cwiseAbs());
  for (int i = 0; i < kDof; ++i) {
    if (std::abs(s.desired.theta[i] - q[i]) > band_[i]) settling_[i] = t;
    if (std::abs(s.tau_cmd[i]) > tau_limit_[i]) saturated_[i] += 1;
    if (std::abs(delta_[i]) > kMinStepChange) {
      const double past = std::copysign(1.0, delta_[i]) * (q[i] - theta_final_[i]);
      overshoot_[i] = std::max(overshoot_[i], 100.0 * past / std::abs(delta_[i]));
    }
  }
  const Vector6 tau_scaled = s.tau.cwiseQuotient(loop_.tau_norm());
  if (samples_ > 0 && t > t_prev_)
    torque_rate_ += (tau_scaled - tau_prev_).squaredNorm() / (t - t_prev_);
  tau_prev_ = tau_scaled;
  t_prev_ = t;
  final_error_ = (s.desired.theta - q).cwiseAbs();
  ++samples_;
  if (trace != nullptr) {
    trace->Record({t, x.segment<kDof>(kXm), q, x.segment<kDof>(kQd), s});
  }
}

bool Simulator::Diverged(const State& x) const {
  // Divergence (SPEC 4): non-finite, |q| > 4π or |qd| > 50 rad/s stops the run here.
  return !x.allFinite() || x.segment<kDof>(kQ).cwiseAbs().maxCoeff() > kMaxAbsQ ||
         x.segment<kDof>(kQd).cwiseAbs().maxCoeff() > kMaxAbsQd;
}

void Simulator::Stop(double t, bool stiff, bool diverged) {
  done_ = true;
  t_stop_ = t;
  stiff_ = stiff;
  diverged_ = diverged;
}

bool Simulator::Step(TraceSink* trace) {
  if (done_) return false;
  const absl::Time start = absl::Now();
  [[maybe_unused]] NoMallocScope no_malloc;
  const bool more = scenario_.solver.kind == SolverKind::kRk4 ? StepRk4(trace) : StepDopri5(trace);
  wall_time_ += absl::ToDoubleSeconds(absl::Now() - start);
  return more;
}

bool Simulator::StepRk4(TraceSink* trace) {
  const double dt = scenario_.dt;
  const double t = step_ * dt;
  // Classical RK4: x += dt/6 (k1 + 2 k2 + 2 k3 + k4).
  loop_.Derivative(t, x_, k1_, &signals_);
  Sample(t, x_, signals_, trace);
  if (step_ == steps_) {
    Stop(t, false, false);
    return false;
  }
  tmp_ = x_ + (0.5 * dt) * k1_;
  loop_.Derivative(t + 0.5 * dt, tmp_, k2_, nullptr);
  tmp_ = x_ + (0.5 * dt) * k2_;
  loop_.Derivative(t + 0.5 * dt, tmp_, k3_, nullptr);
  tmp_ = x_ + dt * k3_;
  loop_.Derivative(t + dt, tmp_, k4_, nullptr);
  x_ += (dt / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
  ++step_;
  ++stats_.steps_accepted;
  stats_.min_step = dt;
  if (trace != nullptr) trace->RecordStep({t, dt, 0.0, true});
  if (Diverged(x_)) Stop(step_ * dt, false, true);
  return !done_;
}

void Simulator::StartDopri5() {
  started_ = true;
  segment_ = 0;
  loop_.SetPiece(0.5 * (breaks_[0] + breaks_[1]));
  const auto rhs = [this](double t, const State& x, State& xdot) {
    loop_.Derivative(t, x, xdot, nullptr);
  };
  loop_.Control(0.0, x_, signals_);
  modes_ = loop_.ClipModes(signals_.tau_cmd);
  loop_.SetSaturationModes(loop_.limited() ? &modes_ : nullptr);
  loop_.Derivative(0.0, x_, k1_, nullptr);
  dopri_.Reset(0.0, x_, k1_);
  h_ = InitialStep(rhs, 0.0, x_, k1_, atol_, scenario_.solver.rtol, MaxStep(scenario_), work1_,
                   work2_);
}

bool Simulator::FindSaturationEdge(double t0, double t1, double& t_edge,
                                   SaturationModes& next_modes) {
  loop_.Control(t1, dopri_.trial_x(), signals_);
  if (loop_.ClipModes(signals_.tau_cmd) == modes_) return false;
  // Bisection on the trial's dense output for the first time a mode differs.
  double lo = t0, hi = t1;
  for (int i = 0; i < kEdgeBisections; ++i) {
    const double mid = lo + 0.5 * (hi - lo);
    if (mid <= lo || mid >= hi) break;
    dopri_.DenseAt(mid, tmp_);
    loop_.Control(mid, tmp_, signals_);
    (loop_.ClipModes(signals_.tau_cmd) != modes_ ? hi : lo) = mid;
  }
  dopri_.DenseAt(hi, tmp_);
  loop_.Control(hi, tmp_, signals_);
  next_modes = loop_.ClipModes(signals_.tau_cmd);
  t_edge = hi;
  return true;
}

void Simulator::SampleDense(double t_end, TraceSink* trace) {
  // The samples in [t_prev, t_end) from the dense output of the step just accepted.
  while (next_sample_ < steps_ && SampleTime(next_sample_) < t_end) {
    const double t = SampleTime(next_sample_);
    dopri_.DenseAt(t, tmp_);
    loop_.Control(t, tmp_, signals_);
    Sample(t, tmp_, signals_, trace);
    ++next_sample_;
  }
}

bool Simulator::StepDopri5(TraceSink* trace) {
  if (!started_) StartDopri5();
  const auto rhs = [this](double t, const State& x, State& xdot) {
    loop_.Derivative(t, x, xdot, nullptr);
  };
  const double rtol = scenario_.solver.rtol;
  const double h_max = MaxStep(scenario_);
  const double t_end = breaks_[segment_ + 1];
  while (true) {
    const double t0 = dopri_.t();
    double h = std::min(h_, h_max);
    // Land on the segment's end rather than leave a sliver (DOPRI5's 1.01 rule).
    const bool to_end = t0 + 1.01 * h >= t_end;
    if (to_end) h = t_end - t0;
    if (++attempts_ > max_attempts_) {
      Stop(t0, true, false);
      return false;
    }
    double err = dopri_.Trial(rhs, h, atol_, rtol);
    const bool finite = std::isfinite(err);
    if (err > 1) {
      ++stats_.steps_rejected;
      if (trace != nullptr) trace->RecordStep({t0, h, err, false});
      h_ = controller_.Next(h, err, false);
      if (h_ < kMinStep) {
        // A non-finite trial at the floor is a solution that blew up, not a stiff one.
        Stop(t0, finite, !finite);
        return false;
      }
      continue;
    }
    if (!to_end) stats_.min_step = std::min(stats_.min_step, h);
    h_ = controller_.Next(h, err, true);

    // A saturation edge inside the step: retake it to end at the crossing (frozen modes keep
    // the integrand smooth up to there), then switch the modes.
    SaturationModes next_modes = modes_;
    double t_edge = t0 + h;
    const bool edge = loop_.limited() && FindSaturationEdge(t0, t0 + h, t_edge, next_modes);
    const bool cut = edge && t_edge < t0 + h;
    if (cut) {
      h = t_edge - t0;
      err = dopri_.Trial(rhs, h, atol_, rtol);
      if (err > 1) {
        // Only round-off can reject a shorter step of the same smooth solution: retry shorter.
        ++stats_.steps_rejected;
        h_ = controller_.Next(h, err, false);
        continue;
      }
    }
    if (trace != nullptr) trace->RecordStep({t0, h, err, true});
    dopri_.Accept();
    ++stats_.steps_accepted;
    const bool at_end = to_end && !cut;
    const double t1 = at_end ? t_end : dopri_.t();
    if (Diverged(dopri_.x())) {
      Stop(t1, false, true);
      return false;
    }
    SampleDense(t1, trace);
    if (edge) {
      modes_ = next_modes;
      ++stats_.saturation_edges;
      // The integrand changes at the edge: its FSAL derivative is evaluated anew.
      loop_.Derivative(dopri_.t(), dopri_.x(), k1_, nullptr);
      dopri_.Reset(dopri_.t(), dopri_.x(), k1_);
    }
    if (at_end) {
      ++segment_;
      if (segment_ + 1 == breaks_.size()) {
        const State& x = dopri_.x();
        loop_.Control(t_end, x, signals_);
        Sample(t_end, x, signals_, trace);
        Stop(t_end, false, false);
        return false;
      }
      // A new piece of the scenario from the break point on.
      loop_.SetPiece(0.5 * (breaks_[segment_] + breaks_[segment_ + 1]));
      loop_.Derivative(t_end, dopri_.x(), k1_, nullptr);
      dopri_.Reset(t_end, dopri_.x(), k1_);
    }
    return true;
  }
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
  d.stiff = stiff_;
  d.t_stop = t_stop_;
  d.solver = stats_;
  d.wall_time = wall_time_;
  const double n = static_cast<double>(std::max(samples_, 1L));
  d.rms_error = (sum_sq_error_ / n).cwiseSqrt();
  d.max_error = max_error_;
  d.overshoot = overshoot_;
  d.max_tau = max_tau_;
  d.saturation_fraction = saturated_ / n;
  d.settling_time = settling_;
  d.final_error = final_error_;
  d.effort = state()[kEffort];
  d.torque_rate = torque_rate_;
  d.saturation_time = d.saturation_fraction.sum() * T;
  const bool stopped = diverged_ || stiff_;
  if (!stopped) {
    for (int i = 0; i < kDof; ++i) {
      // Still outside the band at the end: not settled within the run.
      if (settling_[i] >= t_stop_) d.settling_time[i] = T;
    }
  }
  result.J = stopped ? 1e6 * (2.0 - t_stop_ / T) : std::sqrt(state()[kCost]);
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
