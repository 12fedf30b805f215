// pumatune.v1.PathPointProblem (proto/pumatune/v1/worker.proto) as a path::PointProblem on its
// robot model. No gRPC here.
#pragma once

#include "absl/status/statusor.h"
#include "pumatune/v1/worker.pb.h"
#include "worker/path/point_fitness.h"
#include "worker/robot/model.h"

namespace pumatune::problems {

struct PathPoint {
  path::PointProblem problem;  // passed path::ValidatePointProblem
  robot::Model model;          // robot::MakeModel(model name) with the tuning's features
};

// Model "" is "puma560-akb"; previous and step_bound need 6 values; every other field is taken
// as given (the coordinator fills the PathPlanning defaults). INVALID_ARGUMENT names the field
// below the spec, e.g. "path_point.tolerance_m: must be > 0, got 0".
absl::StatusOr<PathPoint> PathPointFromProto(const v1::PathPointProblem& point);

}  // namespace pumatune::problems
