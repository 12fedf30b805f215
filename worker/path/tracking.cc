#include "worker/path/tracking.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "absl/strings/str_format.h"
#include "worker/control/reference_model.h"
#include "worker/robot/data.h"
#include "worker/robot/dynamics.h"
#include "worker/robot/kinematics.h"
#include "worker/sim/closed_loop.h"
#include "worker/sim/simulator.h"
#include "worker/sim/trajectory.h"

namespace pumatune::path {
namespace {

// The RK4 step range of sim::ValidateScenario, s.
constexpr double kMinDt = 1e-5, kMaxDt = 1e-2;

absl::Status ValidateOptions(const TrackingOptions& o) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(o.hold)) {
    return absl::InvalidArgumentError(absl::StrFormat("hold_s: must be > 0, got %g", o.hold));
  }
  if (!positive(o.segment_time)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("segment_time_s: must be > 0, got %g", o.segment_time));
  }
  if (!(o.dt >= kMinDt && o.dt <= kMaxDt)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("dt_s: must be in [%g, %g] s, got %g", kMinDt, kMaxDt, o.dt));
  }
  if (!positive(o.sample_interval)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("sample_interval: must be > 0, got %g", o.sample_interval));
  }
  if (o.actuators.mode == sim::ActuatorMode::kPerJoint &&
      !(o.actuators.tau_limit.array() > 0).all()) {
    return absl::InvalidArgumentError("tau_limit: every limit must be > 0");
  }
  return absl::OkStatus();
}

// θd(t) of the mode, and the duration of the run.
absl::StatusOr<std::shared_ptr<const sim::Trajectory>> DesiredTrajectory(
    absl::Span<const Vector6> waypoints, const TrackingOptions& o, double& duration) {
  const size_t n = waypoints.size() - 1;
  if (o.mode == TrackingMode::kStepwise) {
    absl::StatusOr<sim::HoldTrajectory> hold = sim::HoldTrajectory::Create(
        std::vector<Vector6>(waypoints.begin() + 1, waypoints.end()), o.hold);
    if (!hold.ok()) return hold.status();
    duration = n * o.hold;
    return std::make_shared<const sim::HoldTrajectory>(*std::move(hold));
  }
  std::vector<double> t(n + 1);
  for (size_t k = 0; k <= n; ++k) t[k] = k * o.segment_time;
  absl::StatusOr<sim::SplineTrajectory> spline = sim::SplineTrajectory::Create(
      std::move(t), std::vector<Vector6>(waypoints.begin(), waypoints.end()));
  if (!spline.ok()) return spline.status();
  duration = n * o.segment_time + o.hold;
  return std::make_shared<const sim::SplineTrajectory>(*std::move(spline));
}

// Every `every`-th sample of the simulation and the last one, as flange positions against the
// path.
class FlangeRecorder final : public sim::TraceSink {
 public:
  FlangeRecorder(const robot::Model& model, absl::Span<const Vector3> path, long every)
      : model_(model), path_(path), every_(every) {}

  void Record(const sim::TraceRow& row) override {
    if (!row.q.allFinite()) return;
    if (count_++ % every_ == 0) {
      Add(row);
    } else {
      last_ = row;
      pending_ = true;
    }
  }

  TrackingResult Finish() {
    if (pending_) Add(last_);
    result_.rms_deviation = result_.samples.empty()
                                ? 0.0
                                : std::sqrt(sum_sq_ / static_cast<double>(result_.samples.size()));
    return std::move(result_);
  }

 private:
  void Add(const sim::TraceRow& row) {
    TrackedSample sample;
    sample.t = row.t;
    sample.desired = robot::FlangePose(model_, row.signals.desired.theta).p;
    sample.actual = robot::FlangePose(model_, row.q).p;
    sample.deviation = PolylineDistance(path_, sample.actual);
    result_.max_deviation = std::max(result_.max_deviation, sample.deviation);
    sum_sq_ += sample.deviation * sample.deviation;
    result_.samples.push_back(sample);
    pending_ = false;
  }

  const robot::Model& model_;
  absl::Span<const Vector3> path_;
  const long every_;
  long count_ = 0;
  sim::TraceRow last_{};
  bool pending_ = false;
  double sum_sq_ = 0;
  TrackingResult result_;
};

}  // namespace

absl::StatusOr<control::MracGains> TrackingGains(const robot::Model& model,
                                                 control::Parameterization p,
                                                 absl::Span<const double> genes,
                                                 const Vector6& start) {
  if (!genes.empty()) return control::GainsFromGenome(p, genes);
  robot::Data data;
  const control::ReferenceModel reference;
  return control::HandTunedGains(robot::Crba(model, data, start), reference.zeta, reference.omega);
}

double PolylineDistance(absl::Span<const Vector3> path, const Vector3& point) {
  double d2 = (point - path.front()).squaredNorm();
  for (size_t k = 1; k < path.size(); ++k) {
    const Vector3& a = path[k - 1];
    const Vector3 ab = path[k] - a;
    const double length2 = ab.squaredNorm();
    const double s = length2 > 0 ? std::clamp((point - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
    d2 = std::min(d2, (point - (a + s * ab)).squaredNorm());
  }
  return std::sqrt(d2);
}

absl::StatusOr<TrackingResult> TrackPath(const robot::Model& model, absl::Span<const Vector3> path,
                                         absl::Span<const Vector6> waypoints,
                                         const control::MracGains& gains,
                                         const TrackingOptions& options) {
  if (path.size() != waypoints.size() || path.size() < 2) {
    return absl::InvalidArgumentError(
        absl::StrFormat("path: needs at least 2 points and one waypoint each, got %d points and "
                        "%d waypoints",
                        path.size(), waypoints.size()));
  }
  for (size_t k = 0; k < path.size(); ++k) {
    if (!path[k].allFinite() || !waypoints[k].allFinite()) {
      return absl::InvalidArgumentError(absl::StrFormat("path: point %d is not finite", k));
    }
  }
  if (absl::Status status = ValidateOptions(options); !status.ok()) return status;
  for (int k = 0; k < control::kGainCount; ++k) {
    if (!gains.initial[k].allFinite() || !std::isfinite(gains.rate[k])) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "gains: %s or %s is not finite", control::kGainNames[k], control::kRateNames[k]));
    }
  }

  sim::Scenario scenario;
  scenario.name = "path";
  scenario.q0 = waypoints.front();
  scenario.dt = options.dt;
  scenario.actuators = options.actuators;
  absl::StatusOr<std::shared_ptr<const sim::Trajectory>> trajectory =
      DesiredTrajectory(waypoints, options, scenario.duration);
  if (!trajectory.ok()) return trajectory.status();
  scenario.trajectory = *std::move(trajectory);

  scenario.solver = options.solver;
  if (absl::Status status = sim::ValidateSolverOptions(options.solver, scenario.duration);
      !status.ok()) {
    return status;
  }

  // Not sim::Simulate: a stepwise path is longer than the tuning scenarios' 60 s limit.
  sim::Simulator simulator(model, scenario, gains);
  const long every = std::max(1L, std::lround(options.sample_interval / options.dt));
  FlangeRecorder recorder(model, path, every);
  const sim::Diagnostics diagnostics = simulator.Run(&recorder).diagnostics;
  TrackingResult result = recorder.Finish();
  result.diverged = diagnostics.diverged || diagnostics.stiff;
  result.t_stop = diagnostics.t_stop;
  return result;
}

}  // namespace pumatune::path
