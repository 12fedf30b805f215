// Desired joint trajectories θd(t) with their first two derivatives (SPEC 3). Units: s, rad.
#pragma once

#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "worker/robot/types.h"

namespace pumatune::sim {

using robot::Vector6;

struct Desired {
  Vector6 theta = Vector6::Zero();     // θd, rad
  Vector6 theta_d = Vector6::Zero();   // θ̇d, rad/s
  Vector6 theta_dd = Vector6::Zero();  // θ̈d, rad/s²
};

// A trajectory may be piecewise: θd, θ̇d or θ̈d may jump at its break points. An integrator
// that stops at the break points evaluates one piece over a whole segment, both ends included,
// by naming a time t_piece inside the segment.
class Trajectory {
 public:
  virtual ~Trajectory() = default;

  // θd(t) and its derivatives, right-continuous at the break points.
  Desired At(double t) const { return Evaluate(t, t); }

  // The formula of the piece in force at t_piece, evaluated at t.
  virtual Desired Evaluate(double t, double t_piece) const = 0;

  // Appends the break points in (0, t_end) in increasing order.
  virtual void AppendBreakPoints(double /*t_end*/, std::vector<double>& /*out*/) const {}
};

// θd(t) = target for t ≥ 0: a step at t = 0 from wherever the arm starts (Figs. 5–10). The
// impulses of θ̇d and θ̈d at t = 0 are not applied.
class StepTrajectory final : public Trajectory {
 public:
  explicit StepTrajectory(const Vector6& target) : target_(target) {}
  Desired Evaluate(double, double) const override {
    return {target_, Vector6::Zero(), Vector6::Zero()};
  }

 private:
  Vector6 target_;
};

// θd(t) = q0 + A sin(2π f t) per joint (Figs. 11–15).
class SinusoidTrajectory final : public Trajectory {
 public:
  SinusoidTrajectory(const Vector6& q0, const Vector6& amplitude, const Vector6& frequency_hz)
      : q0_(q0), A_(amplitude), f_(frequency_hz) {}
  Desired Evaluate(double t, double t_piece) const override;

 private:
  Vector6 q0_, A_, f_;
};

// θd(t) through samples (t_k, θ_k) by a natural cubic spline per joint; θd holds the last sample
// (at rest) after the last time and the first before the first. θ̇d jumps at both ends: they are
// its break points.
class SplineTrajectory final : public Trajectory {
 public:
  // Times strictly increasing, at least two samples, all finite; INVALID_ARGUMENT otherwise.
  static absl::StatusOr<SplineTrajectory> Create(std::vector<double> t, std::vector<Vector6> theta);
  Desired Evaluate(double t, double t_piece) const override;
  void AppendBreakPoints(double t_end, std::vector<double>& out) const override;

 private:
  SplineTrajectory(std::vector<double> t, std::vector<Vector6> theta, std::vector<Vector6> m)
      : t_(std::move(t)), theta_(std::move(theta)), m_(std::move(m)) {}
  std::vector<double> t_;
  std::vector<Vector6> theta_;
  std::vector<Vector6> m_;  // second derivatives at the knots
};

// θd(t) = θ_j for j·hold ≤ t < (j + 1)·hold, and the last θ from (n − 1)·hold on: each of the
// given positions held in turn, at rest (the stepwise path tracking of SPEC 6, Fig. 21). The
// impulses of θ̇d and θ̈d at the switches are not applied. The switches are its break points.
class HoldTrajectory final : public Trajectory {
 public:
  // At least one position, all finite, hold > 0 and finite; INVALID_ARGUMENT otherwise.
  static absl::StatusOr<HoldTrajectory> Create(std::vector<Vector6> theta, double hold);
  Desired Evaluate(double t, double t_piece) const override;
  void AppendBreakPoints(double t_end, std::vector<double>& out) const override;

 private:
  HoldTrajectory(std::vector<Vector6> theta, double hold) : theta_(std::move(theta)), hold_(hold) {}
  std::vector<Vector6> theta_;
  double hold_;
};

}  // namespace pumatune::sim
