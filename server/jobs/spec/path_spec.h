// A path job's pumatune.v1.PathPlanning checked and compiled into what its runner needs
// (SPEC 6): the model, the start configuration, the desired points, each point's GA fitness
// settings and the tracking simulation, from a PathPlanning with its defaults filled in
// (problems::FillDefaults, as CompileJob does).
#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "pumatune/v1/job.pb.h"
#include "worker/control/gains.h"
#include "worker/path/point_fitness.h"
#include "worker/path/tracking.h"
#include "worker/robot/model.h"

namespace pumatune::server {

inline constexpr int kMaxPathPoints = 10000;
// Integration steps of the tracking simulation: 1e7 is 10^4 s of simulated time at 1 ms, about
// 30 s of the coordinator's CPU.
inline constexpr double kMaxTrackingSteps = 1e7;

struct CompiledPath {
  robot::Model model;
  robot::Vector6 start;              // θ_0, rad
  std::vector<robot::Vector3> path;  // p_0 = FK(θ_0), then p_1..p_N, m
  path::PointProblem point;          // tolerance, λ, ε, Δt; target and previous per point
  path::TrackingOptions tracking;
  control::Parameterization parameterization = control::Parameterization::kDiagonal;
  std::vector<double> gains;  // problem units; empty: the hand-set gains
};

// `path` filled by problems::FillDefaults; INVALID_ARGUMENT naming the field below the spec
// ("spec.path.tolerance_m: ..."). A spec whose gains_from_job has not been resolved into gains yet
// compiles with the hand-set gains.
absl::StatusOr<CompiledPath> CompilePath(const v1::PathPlanning& path);

}  // namespace pumatune::server
