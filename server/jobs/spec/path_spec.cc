#include "server/jobs/spec/path_spec.h"

#include <cassert>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "worker/path/shapes.h"
#include "worker/problems/proto_mapping.h"
#include "worker/robot/kinematics.h"
#include "worker/robot/puma560.h"

namespace pumatune::server {
namespace {

constexpr double kMaxCoordinate = 10.0;  // m, |x|, |y|, |z| of a given point
constexpr double kMaxTime = 100.0;       // s, a segment or a hold

absl::Status InvalidPath(absl::string_view field, absl::string_view reason) {
  return absl::InvalidArgumentError(absl::StrCat("spec.path.", field, ": ", reason));
}

absl::Status CheckPositive(absl::string_view field, double value, double hi) {
  if (!std::isfinite(value) || value <= 0 || value > hi) {
    return InvalidPath(field, absl::StrFormat("must be in (0, %g], got %g", hi, value));
  }
  return absl::OkStatus();
}

absl::StatusOr<robot::Vector6> SixValues(absl::string_view field,
                                         const google::protobuf::RepeatedField<double>& values,
                                         absl::string_view unit) {
  if (values.size() != robot::kDof) {
    return InvalidPath(field, absl::StrCat("needs 6 values (", unit, "), got ", values.size()));
  }
  robot::Vector6 v;
  for (int i = 0; i < robot::kDof; ++i) {
    if (!std::isfinite(values[i]))
      return InvalidPath(absl::StrCat(field, "[", i, "]"), "not finite");
    v[i] = values[i];
  }
  return v;
}

absl::StatusOr<std::vector<robot::Vector3>> DesiredPoints(const v1::PathPlanning& path,
                                                          const robot::Vector3& p0) {
  if (path.waypoints_size() > kMaxPathPoints) {
    return InvalidPath(
        "waypoints", absl::StrFormat("at most %d, got %d", kMaxPathPoints, path.waypoints_size()));
  }
  std::vector<robot::Vector3> points;
  if (path.waypoints_size() > 0) {
    for (int k = 0; k < path.waypoints_size(); ++k) {
      const v1::Point3& p = path.waypoints(k);
      const robot::Vector3 v(p.x(), p.y(), p.z());
      if (!v.allFinite() || v.cwiseAbs().maxCoeff() > kMaxCoordinate) {
        return InvalidPath(absl::StrCat("waypoints[", k, "]"),
                           absl::StrFormat("coordinates must be finite and within ±%g m, got "
                                           "(%g, %g, %g)",
                                           kMaxCoordinate, v.x(), v.y(), v.z()));
      }
      points.push_back(v);
    }
    return points;
  }
  path::Shape shape = path::Shape::kCircle;
  switch (path.shape()) {
    case v1::PATH_SHAPE_UNSPECIFIED:
    case v1::PATH_SHAPE_CIRCLE:
      break;
    case v1::PATH_SHAPE_LINE:
      shape = path::Shape::kLine;
      break;
    case v1::PATH_SHAPE_FIGURE8:
      shape = path::Shape::kFigure8;
      break;
    default:
      return InvalidPath("shape", absl::StrCat("unknown value ", path.shape()));
  }
  const int n = static_cast<int>(path.points());
  if (n < 1 || n > kMaxPathPoints) {
    return InvalidPath("points", absl::StrFormat("must be in [1, %d], got %d", kMaxPathPoints, n));
  }
  const double size = path.size_m();
  if (absl::Status s = CheckPositive("size_m", size, 1.0); !s.ok()) return s;
  return path::BuiltinPath(shape, p0, size, n);
}

absl::Status TrackingFromProto(const v1::PathPlanning& path, int n_points,
                               path::TrackingOptions& out) {
  switch (path.mode()) {
    case v1::TRACKING_MODE_UNSPECIFIED:
    case v1::TRACKING_MODE_STEPWISE:
      out.mode = path::TrackingMode::kStepwise;
      break;
    case v1::TRACKING_MODE_SMOOTH:
      out.mode = path::TrackingMode::kSmooth;
      break;
    default:
      return InvalidPath("mode", absl::StrCat("unknown value ", path.mode()));
  }
  out.hold = path.hold_s();
  if (absl::Status s = CheckPositive("hold_s", out.hold, kMaxTime); !s.ok()) return s;
  out.dt = path.dt_s();
  if (absl::Status s = CheckPositive("dt_s", out.dt, 0.01); !s.ok()) return s;
  absl::StatusOr<sim::Actuators> actuators =
      problems::ActuatorsFromProto(path.actuators(), path.tau_limit());
  if (!actuators.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("spec.path.", actuators.status().message()));
  }
  out.actuators = *actuators;
  // Stepwise: each waypoint held for `hold`; smooth: N segments, then the last point held.
  const double duration = out.mode == path::TrackingMode::kStepwise
                              ? n_points * out.hold
                              : n_points * out.segment_time + out.hold;
  absl::StatusOr<sim::SolverOptions> solver = problems::SolverFromProto(path);
  if (!solver.ok())
    return absl::InvalidArgumentError(absl::StrCat("spec.path.", solver.status().message()));
  out.solver = *solver;
  if (absl::Status s = problems::ValidateSolverAs(out.solver, duration, "spec.path."); !s.ok()) {
    return s;
  }
  if (duration / out.dt > kMaxTrackingSteps) {
    return InvalidPath("hold_s", absl::StrFormat("the tracking simulation may integrate at most %g "
                                                 "steps (its duration / dt_s), got %g",
                                                 kMaxTrackingSteps, duration / out.dt));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<CompiledPath> CompilePath(const v1::PathPlanning& path) {
  assert(path.has_lambda());  // filled, as every field with a default
  CompiledPath out;
  const std::string& model_name = path.model();
  absl::StatusOr<robot::Model> model = robot::MakeModel(model_name);
  if (!model.ok()) {
    return InvalidPath("model", absl::StrCat("unknown '", model_name, "'; expected one of ",
                                             absl::StrJoin(robot::ModelNames(), ", ")));
  }
  out.model = *std::move(model);

  if (path.start_size() == 0) {
    absl::StatusOr<robot::Vector6> start = path::DefaultStart(model_name);
    if (!start.ok()) return InvalidPath("start", start.status().message());
    out.start = *start;
  } else {
    absl::StatusOr<robot::Vector6> start = SixValues("start", path.start(), "rad");
    if (!start.ok()) return start.status();
    for (int i = 0; i < robot::kDof; ++i) {
      const double lo = out.model.q_min()[i], hi = out.model.q_max()[i];
      if ((*start)[i] < lo || (*start)[i] > hi) {
        return InvalidPath(absl::StrCat("start[", i, "]"),
                           absl::StrFormat("joint %d limits are [%g, %g] rad, got %g", i + 1, lo,
                                           hi, (*start)[i]));
      }
    }
    out.start = *start;
  }
  const robot::Vector3 p0 = robot::FlangePose(out.model, out.start).p;
  absl::StatusOr<std::vector<robot::Vector3>> points = DesiredPoints(path, p0);
  if (!points.ok()) return points.status();
  out.path.push_back(p0);
  out.path.insert(out.path.end(), points->begin(), points->end());

  out.point.tolerance = path.tolerance_m();
  if (absl::Status s = CheckPositive("tolerance_m", out.point.tolerance, 1.0); !s.ok()) return s;
  out.point.lambda = path.lambda();
  if (!std::isfinite(out.point.lambda) || out.point.lambda < 0) {
    return InvalidPath("lambda",
                       absl::StrFormat("must be finite and >= 0, got %g", out.point.lambda));
  }
  absl::StatusOr<robot::Vector6> epsilon = SixValues("step_bound", path.step_bound(), "rad");
  if (!epsilon.ok()) return epsilon.status();
  for (int i = 0; i < robot::kDof; ++i) {
    if (absl::Status s = CheckPositive(absl::StrCat("step_bound[", i, "]"), (*epsilon)[i], 3.2);
        !s.ok()) {
      return s;
    }
  }
  out.point.step_bound = *epsilon;
  out.point.segment_time = path.segment_time_s();
  if (absl::Status s = CheckPositive("segment_time_s", out.point.segment_time, kMaxTime); !s.ok()) {
    return s;
  }
  out.point.previous = out.start;
  out.point.target = out.path[1];
  if (absl::Status s = path::ValidatePointProblem(out.point); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("spec.path.", s.message()));
  }

  out.tracking.segment_time = out.point.segment_time;
  if (absl::Status s = TrackingFromProto(path, static_cast<int>(points->size()), out.tracking);
      !s.ok()) {
    return s;
  }

  absl::StatusOr<control::Parameterization> parameterization =
      problems::ParameterizationFromProto(path.parameterization());
  if (!parameterization.ok())
    return InvalidPath("parameterization", parameterization.status().message());
  out.parameterization = *parameterization;
  out.gains.assign(path.gains().begin(), path.gains().end());
  if (!out.gains.empty()) {
    if (absl::StatusOr<control::MracGains> gains =
            control::GainsFromGenome(out.parameterization, out.gains);
        !gains.ok()) {
      return InvalidPath("gains", gains.status().message());
    }
  }
  return out;
}

}  // namespace pumatune::server
