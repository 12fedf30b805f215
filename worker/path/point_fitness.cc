#include "worker/path/point_fitness.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_format.h"
#include "worker/robot/data.h"
#include "worker/robot/dynamics.h"
#include "worker/robot/kinematics.h"

namespace pumatune::path {
namespace {

absl::Status Invalid(absl::string_view field, absl::string_view reason) {
  return absl::InvalidArgumentError(absl::StrFormat("%s: %s", field, reason));
}

// Σ_i max(0, ratio_i − 1)².
double ExcessSquared(const Vector6& ratio) { return (ratio.array() - 1.0).max(0.0).square().sum(); }

}  // namespace

absl::Status ValidatePointProblem(const PointProblem& p) {
  if (!p.target.allFinite()) return Invalid("target", "not finite");
  if (!p.previous.allFinite()) return Invalid("previous", "not finite");
  if (!(std::isfinite(p.tolerance) && p.tolerance > 0)) {
    return Invalid("tolerance_m", absl::StrFormat("must be > 0, got %g", p.tolerance));
  }
  if (!(std::isfinite(p.lambda) && p.lambda >= 0)) {
    return Invalid("lambda", absl::StrFormat("must be finite and >= 0, got %g", p.lambda));
  }
  for (int i = 0; i < robot::kDof; ++i) {
    if (!(std::isfinite(p.step_bound[i]) && p.step_bound[i] > 0)) {
      return Invalid(absl::StrFormat("step_bound[%d]", i),
                     absl::StrFormat("must be finite and > 0, got %g", p.step_bound[i]));
    }
  }
  if (!(std::isfinite(p.segment_time) && p.segment_time > 0)) {
    return Invalid("segment_time_s",
                   absl::StrFormat("must be finite and > 0, got %g", p.segment_time));
  }
  return absl::OkStatus();
}

PointEvaluation EvaluatePoint(const robot::Model& model, const PointProblem& problem,
                              const Vector6& theta) {
  robot::Data data;
  PointEvaluation e;
  e.reached = robot::FlangePose(model, theta).p;
  e.position_error = (e.reached - problem.target).norm();

  const Vector6 dtheta = theta - problem.previous;
  const double dt = problem.segment_time;
  const robot::Matrix6& M = robot::Crba(model, data, problem.previous);
  e.kinetic_energy = 0.5 * dtheta.dot(M * dtheta) / (dt * dt);

  // The cubic θ(s) = θ_{k−1} + Δθ (3s² − 2s³): θ̇ = Δθ (6s − 6s²) / Δt, θ̈ = Δθ (6 − 12s) / Δt².
  // s = 0: at rest at θ_{k−1}, θ̈ = 6Δθ/Δt²; s = ½: θ̇ = 1.5Δθ/Δt, θ̈ = 0; s = 1: at θ, −6Δθ/Δt².
  const Vector6 qdd_start = 6.0 * dtheta / (dt * dt);
  const Vector6 zero = Vector6::Zero();
  const Vector6 mid = problem.previous + 0.5 * dtheta;
  Vector6 tau_ratio = robot::Rnea(model, data, problem.previous, zero, qdd_start)
                          .cwiseAbs()
                          .cwiseQuotient(model.tau_max());
  tau_ratio = tau_ratio.cwiseMax(robot::Rnea(model, data, mid, 1.5 * dtheta / dt, zero)
                                     .cwiseAbs()
                                     .cwiseQuotient(model.tau_max()));
  tau_ratio = tau_ratio.cwiseMax(
      robot::Rnea(model, data, theta, zero, -qdd_start).cwiseAbs().cwiseQuotient(model.tau_max()));
  const Vector6 step_ratio = dtheta.cwiseAbs().cwiseQuotient(problem.step_bound);
  e.max_torque_ratio = tau_ratio.maxCoeff();
  e.max_step_ratio = step_ratio.maxCoeff();

  const double tol = problem.tolerance;
  e.fitness = e.position_error * e.position_error / (tol * tol) +
              problem.lambda * e.kinetic_energy +
              kPenaltyWeight * (ExcessSquared(step_ratio) + ExcessSquared(tau_ratio));
  return e;
}

}  // namespace pumatune::path
