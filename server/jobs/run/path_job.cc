#include "server/jobs/run/path_job.h"

#include <array>
#include <optional>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "server/jobs/run/attempt_records.h"
#include "server/path/point_planner.h"
#include "server/pool/remote_evaluator.h"
#include "worker/path/point_fitness.h"
#include "worker/path/tracking.h"
#include "worker/robot/kinematics.h"

namespace pumatune::server {
namespace {

// Points listed by name in a job's reason when they miss the tolerance; the rest are counted.
constexpr size_t kListedPoints = 10;

std::array<double, 6> ToArray(const robot::Vector6& v) {
  std::array<double, 6> a;
  for (int i = 0; i < 6; ++i) a[i] = v[i];
  return a;
}

robot::Vector6 ThetaOf(const v1::Waypoint& w) {
  robot::Vector6 theta;
  for (int i = 0; i < 6; ++i) theta[i] = w.theta(i);
  return theta;
}

void SetPoint(const robot::Vector3& p, v1::Point3* out) {
  out->set_x(p.x());
  out->set_y(p.y());
  out->set_z(p.z());
}

v1::PathPointProblem PointProto(const CompiledPath& path, int k, const robot::Vector6& previous) {
  v1::PathPointProblem p;
  p.set_model(path.model.name());
  SetPoint(path.path[k], p.mutable_target());
  p.mutable_previous()->Add(previous.data(), previous.data() + 6);
  p.set_tolerance_m(path.point.tolerance);
  p.set_lambda(path.point.lambda);
  p.mutable_step_bound()->Add(path.point.step_bound.data(), path.point.step_bound.data() + 6);
  p.set_segment_time_s(path.point.segment_time);
  return p;
}

// The waypoint of point k at θ, with the fitness terms computed here as the workers do.
v1::Waypoint MakeWaypoint(const CompiledPath& path, int k, const robot::Vector6& previous,
                          const robot::Vector6& theta) {
  path::PointProblem problem = path.point;
  problem.target = path.path[k];
  problem.previous = previous;
  const path::PointEvaluation e = path::EvaluatePoint(path.model, problem, theta);
  v1::Waypoint w;
  w.set_index(k);
  SetPoint(problem.target, w.mutable_target());
  w.mutable_theta()->Add(theta.data(), theta.data() + 6);
  SetPoint(e.reached, w.mutable_reached());
  w.set_position_error_m(e.position_error);
  w.set_kinetic_energy(e.kinetic_energy);
  w.set_max_torque_ratio(e.max_torque_ratio);
  w.set_fitness(e.fitness);
  w.set_within_tolerance(e.position_error <= path.point.tolerance);
  return w;
}

std::string WaypointLine(const v1::Waypoint& w, int n) {
  return absl::StrFormat("point %d/%d: error %.3g mm%s, KE %.3g J, %d generations", w.index(), n,
                         1e3 * w.position_error_m(),
                         w.within_tolerance() ? "" : " (outside the tolerance)", w.kinetic_energy(),
                         w.generations());
}

// The start configuration as waypoint 0.
v1::Waypoint StartWaypoint(const CompiledPath& path) {
  v1::Waypoint w;
  w.set_index(0);
  SetPoint(path.path[0], w.mutable_target());
  w.mutable_theta()->Add(path.start.data(), path.start.data() + 6);
  SetPoint(path.path[0], w.mutable_reached());
  w.set_within_tolerance(true);
  return w;
}

// Commits `waypoint` with its history, the `pending` events and a WAYPOINT event, and publishes
// them; `pending` is cleared.
absl::Status CommitAndPublish(int64_t job_id, const v1::Waypoint& waypoint,
                              absl::Span<const v1::PathPointGeneration> history,
                              const std::string& message, std::vector<v1::JobEvent>& pending,
                              const RunContext& context) {
  const std::vector<Attempt> attempts = context.pool->TakeAttempts(job_id);
  for (v1::JobEvent& e : AttemptEvents(attempts)) pending.push_back(std::move(e));
  v1::JobEvent& event = pending.emplace_back();
  event.set_kind(v1::JOB_EVENT_KIND_WAYPOINT);
  event.set_message(message);
  *event.mutable_waypoint() = waypoint;
  if (absl::Status s = context.store->paths().CommitWaypoint(
          job_id, waypoint, history, absl::MakeSpan(pending), AttemptRows(attempts));
      !s.ok()) {
    return WithContext("recording failed: ", s);
  }
  for (const v1::JobEvent& e : pending) context.hub->Publish(e);
  pending.clear();
  return absl::OkStatus();
}

// Plans point k from θ_{k−1} (and θ_{k−2}) on the workers and commits it.
absl::StatusOr<v1::Waypoint> PlanAndCommit(int64_t job_id, const CompiledJob& compiled, int k,
                                           const std::vector<v1::Waypoint>& done,
                                           std::vector<v1::JobEvent>& pending,
                                           const RunContext& context) {
  const CompiledPath& path = *compiled.path;
  const robot::Vector6 previous = ThetaOf(done[k - 1]);
  planner::PointSearch search;
  search.index = k;
  search.previous = ToArray(previous);
  if (k >= 2) search.before_previous = ToArray(ThetaOf(done[k - 2]));
  search.step_bound = ToArray(path.point.step_bound);
  search.q_min = ToArray(path.model.q_min());
  search.q_max = ToArray(path.model.q_max());
  search.options = compiled.options;

  v1::ProblemSpec problem;
  problem.set_problem_id(absl::StrCat("job-", job_id, "-point-", k));
  *problem.mutable_path_point() = PointProto(path, k, previous);
  RemoteEvaluator evaluator(context.pool, job_id, problem, compiled.check, context.stop);
  absl::StatusOr<planner::PointResult> result =
      planner::PlanPoint(search, &evaluator, context.stop);
  context.pool->Forget(problem.problem_id());
  for (v1::JobEvent& e : MessageEvents(evaluator.TakeNotes())) pending.push_back(std::move(e));
  if (!result.ok()) return result.status();

  robot::Vector6 theta;
  for (int i = 0; i < 6; ++i) theta[i] = result->theta[i];
  v1::Waypoint waypoint = MakeWaypoint(path, k, previous, theta);
  waypoint.set_generations(result->generations);
  waypoint.set_evaluations(static_cast<uint32_t>(result->evaluations));
  waypoint.set_wall_time_s(result->wall_time_s);
  std::vector<v1::PathPointGeneration> history;
  for (const planner::PointGeneration& g : result->history) {
    v1::PathPointGeneration& row = history.emplace_back();
    row.set_point(k);
    row.set_generation(g.generation);
    row.set_best(g.best);
    row.set_mean(g.mean);
    row.set_evaluations(static_cast<uint32_t>(g.evaluations));
  }
  const int n = static_cast<int>(path.path.size()) - 1;
  if (absl::Status s =
          CommitAndPublish(job_id, waypoint, history, WaypointLine(waypoint, n), pending, context);
      !s.ok()) {
    return s;
  }
  return waypoint;
}

// The closed loop along θ_0..θ_N; returns its summary line.
absl::StatusOr<std::string> TrackAndCommit(int64_t job_id, const CompiledPath& path,
                                           const std::vector<v1::Waypoint>& waypoints,
                                           const RunContext& context) {
  std::vector<robot::Vector6> theta;
  for (const v1::Waypoint& w : waypoints) theta.push_back(ThetaOf(w));
  absl::StatusOr<control::MracGains> gains =
      path::TrackingGains(path.model, path.parameterization, path.gains, path.start);
  if (!gains.ok()) return gains.status();
  absl::StatusOr<path::TrackingResult> tracked =
      path::TrackPath(path.model, path.path, theta, *gains, path.tracking);
  if (!tracked.ok()) return tracked.status();
  std::vector<v1::TrackedSample> samples;
  samples.reserve(tracked->samples.size());
  for (const path::TrackedSample& s : tracked->samples) {
    v1::TrackedSample& out = samples.emplace_back();
    out.set_t(s.t);
    SetPoint(s.desired, out.mutable_desired());
    SetPoint(s.actual, out.mutable_actual());
    out.set_deviation_m(s.deviation);
  }
  const std::string line = absl::StrFormat(
      "tracked %s: max deviation %.3g mm, RMS %.3g mm%s",
      path.tracking.mode == path::TrackingMode::kStepwise ? "stepwise" : "smoothly",
      1e3 * tracked->max_deviation, 1e3 * tracked->rms_deviation,
      tracked->diverged
          ? absl::StrFormat(" (the closed loop diverged at t = %g s)", tracked->t_stop)
          : "");
  v1::JobEvent event;
  event.set_kind(v1::JOB_EVENT_KIND_MESSAGE);
  event.set_message(line);
  if (absl::Status s = context.store->paths().CommitTrack(
          job_id, samples, tracked->diverged, tracked->t_stop, absl::MakeSpan(&event, 1));
      !s.ok()) {
    return WithContext("recording failed: ", s);
  }
  context.hub->Publish(event);
  return line;
}

}  // namespace

absl::StatusOr<std::string> RunPathJob(int64_t job_id, const CompiledJob& compiled,
                                       const RunContext& context) {
  const CompiledPath& path = *compiled.path;
  absl::StatusOr<std::vector<v1::Waypoint>> done = context.store->paths().GetWaypoints(job_id);
  if (!done.ok()) return done.status();
  const int n = static_cast<int>(path.path.size()) - 1;
  // Events that go into the next waypoint's transaction, ahead of its WAYPOINT event.
  std::vector<v1::JobEvent> pending;
  if (done->empty()) {
    const v1::Waypoint start = StartWaypoint(path);
    if (absl::Status s = CommitAndPublish(
            job_id, start, {}, absl::StrCat("planning ", n, " points"), pending, context);
        !s.ok()) {
      return s;
    }
    done->push_back(start);
  } else if (static_cast<int>(done->size()) <= n) {
    v1::JobEvent& resumed = pending.emplace_back();
    resumed.set_kind(v1::JOB_EVENT_KIND_MESSAGE);
    resumed.set_message(absl::StrCat("resumed after point ", done->size() - 1));
  }
  for (int k = static_cast<int>(done->size()); k <= n; ++k) {
    if (context.stop()) return absl::CancelledError("stopped");
    absl::StatusOr<v1::Waypoint> waypoint =
        PlanAndCommit(job_id, compiled, k, *done, pending, context);
    if (!waypoint.ok()) return waypoint.status();
    done->push_back(*std::move(waypoint));
  }
  if (context.stop()) return absl::CancelledError("stopped");

  std::vector<std::string> outside;
  int n_outside = 0;
  for (const v1::Waypoint& w : *done) {
    if (w.within_tolerance()) continue;
    if (++n_outside <= static_cast<int>(kListedPoints)) outside.push_back(absl::StrCat(w.index()));
  }
  absl::StatusOr<std::string> tracked = TrackAndCommit(job_id, path, *done, context);
  if (!tracked.ok()) return tracked.status();
  const std::string planned =
      n_outside == 0
          ? absl::StrFormat("planned %d points, all within %g mm", n, 1e3 * path.point.tolerance)
          : absl::StrFormat("planned %d points, %d outside the %g mm tolerance (%s%s)", n,
                            n_outside, 1e3 * path.point.tolerance, absl::StrJoin(outside, ", "),
                            n_outside > static_cast<int>(kListedPoints) ? ", ..." : "");
  return absl::StrCat(planned, "; ", *tracked);
}

}  // namespace pumatune::server
