// The MRAC closed loop along a planned path (SPEC 6, paper Fig. 21): the joint waypoints
// θ_0..θ_N drive the controller of SPEC 2, and the flange path achieved is compared with the
// desired polyline p_0..p_N. Units: m, rad, s.
//
// Stepwise (the paper's way) holds each waypoint θ_1..θ_N for `hold` s; smooth follows a natural
// cubic spline through θ_0..θ_N at times k·segment_time, then holds θ_N for `hold` s.
//
// With the hand-set gains the arm sags under gravity: the control law (eq. 13) has no gravity
// term and those gains do not adapt (α…μ = 0), so each joint settles where Kp ε = g(q). The
// worker/path/README.md ("Path planning") gives the deviations measured; bench_plan prints them.
#pragma once

#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "worker/control/gains.h"
#include "worker/robot/model.h"
#include "worker/robot/types.h"
#include "worker/sim/scenario.h"

namespace pumatune::path {

using robot::Vector3;
using robot::Vector6;

enum class TrackingMode { kStepwise, kSmooth };

struct TrackingOptions {
  TrackingMode mode = TrackingMode::kStepwise;
  double hold = 0.5;              // s each waypoint is held (stepwise), or the last one (smooth)
  double segment_time = 0.1;      // s between waypoints (smooth)
  double dt = 1e-3;               // RK4's step, and the sample period of the simulation, s
  double sample_interval = 0.01;  // s between recorded samples
  sim::Actuators actuators;       // as the tuning scenarios
  sim::SolverOptions solver;      // as the tuning scenarios: dopri5 by default
};

struct TrackedSample {
  double t = 0;                       // s
  Vector3 desired = Vector3::Zero();  // the flange at θd(t), m
  Vector3 actual = Vector3::Zero();   // the flange at q(t), m
  double deviation = 0;               // distance of `actual` from the polyline p_0..p_N, m
};

struct TrackingResult {
  std::vector<TrackedSample> samples;  // every sample_interval from t = 0, and the end
  double max_deviation = 0;            // m
  double rms_deviation = 0;            // m
  bool diverged = false;               // the run left the limits of SPEC 4 and was stopped
  double t_stop = 0;                   // s: the duration, or where a diverging run was stopped
};

// The gains that drive the arm: `genes` (problem units of `p`) through control::GainsFromGenome,
// or, when `genes` is empty, control::HandTunedGains(M(start), ζ, ω) of the default reference
// model. INVALID_ARGUMENT for a genome GainsFromGenome rejects.
absl::StatusOr<control::MracGains> TrackingGains(const robot::Model& model,
                                                 control::Parameterization p,
                                                 absl::Span<const double> genes,
                                                 const Vector6& start);

// The distance of `point` from the polyline through `path` (at least one point), m.
double PolylineDistance(absl::Span<const Vector3> path, const Vector3& point);

// Simulates the closed loop from rest at θ_0 along `waypoints` θ_0..θ_N, with `path` p_0..p_N
// their flange targets (p_0 = FK(θ_0)). INVALID_ARGUMENT for sizes that differ, fewer than 2
// points, non-finite values, or options out of range (hold, segment_time, sample_interval > 0;
// dt in [1e-5, 1e-2] s; per-joint torque limits > 0; solver options as sim::ValidateScenario).
absl::StatusOr<TrackingResult> TrackPath(const robot::Model& model, absl::Span<const Vector3> path,
                                         absl::Span<const Vector6> waypoints,
                                         const control::MracGains& gains,
                                         const TrackingOptions& options);

}  // namespace pumatune::path
