// bench_plan: plans a built-in path of SPEC 6 in process (puma560-akb from its default start,
// size 0.1 m, the default PointProblem, planner::DefaultPointOptions per point, seed 1 by default),
// then tracks it with the hand-set MRAC gains. Prints the mean GA time per point, the total
// planning time, the maximum and RMS waypoint position error, the points outside the tolerance,
// and the maximum and RMS deviation of the tracked flange path from the desired polyline.
//   bench_plan [--shape circle|line|figure8] [--points N] [--threads T]
//              [--mode stepwise|smooth] [--seed N] [--json]
#include <time.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "CLI/CLI.hpp"
#include "nlohmann/json.hpp"
#include "server/ga/thread_pool_evaluator.h"
#include "server/path/point_planner.h"
#include "worker/flags/flag_or_env.h"
#include "worker/path/point_fitness.h"
#include "worker/path/shapes.h"
#include "worker/path/tracking.h"
#include "worker/robot/kinematics.h"
#include "worker/robot/puma560.h"
#include "worker/sim/portable_libm.h"

namespace {

using namespace pumatune;

struct Flags {
  path::Shape shape = path::Shape::kCircle;
  int points = 148;
  int threads = 2;
  uint64_t seed = 1;
  path::TrackingMode mode = path::TrackingMode::kStepwise;
  bool json = false;
};

// Flags from argv into `flags`; the exit code when the process should exit now (2 for a bad flag
// or value, with a message naming it).
std::optional<int> ParseFlags(int argc, char** argv, Flags& flags) {
  CLI::App app(
      "Plans a built-in path of SPEC 6 in process, then tracks it with the hand-set MRAC "
      "gains.",
      "bench_plan");
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  std::string shape = path::ShapeName(flags.shape), mode = "stepwise";
  app.add_option("--shape", shape, "Built-in path (size 0.1 m) from the default start")
      ->capture_default_str()
      ->check(CLI::IsMember({"circle", "line", "figure8"}));
  app.add_option("--points", flags.points, "Path points, each planned by its own GA")
      ->type_name("N")
      ->capture_default_str()
      ->transform(pumatune::flags::IntegerAtLeast(1));
  app.add_option("--threads", flags.threads, "Threads evaluating each point's GA")
      ->type_name("T")
      ->capture_default_str()
      ->transform(pumatune::flags::IntegerAtLeast(1));
  app.add_option("--mode", mode, "Tracking along the waypoints")
      ->capture_default_str()
      ->check(CLI::IsMember({"stepwise", "smooth"}));
  app.add_option("--seed", flags.seed, "Seed of every point's GA")
      ->type_name("N")
      ->capture_default_str()
      ->transform(pumatune::flags::IntegerAtLeast<uint64_t>(0));
  app.add_flag("--json", flags.json, "Print one JSON object");
  if (std::optional<int> exit_code = pumatune::flags::Parse(app, argc, argv)) return exit_code;
  flags.shape = *path::ParseShape(shape);
  flags.mode = mode == "smooth" ? path::TrackingMode::kSmooth : path::TrackingMode::kStepwise;
  return std::nullopt;
}

double WallSeconds() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

std::array<double, 6> ToArray(const robot::Vector6& v) {
  std::array<double, 6> a;
  for (int i = 0; i < 6; ++i) a[i] = v[i];
  return a;
}

int Run(const Flags& flags) {
  const robot::Model model = *robot::MakeModel(robot::kPuma560Akb);
  const robot::Vector6 start = *path::DefaultStart(robot::kPuma560Akb);
  std::vector<robot::Vector3> targets = {robot::FlangePose(model, start).p};
  for (const robot::Vector3& p : path::BuiltinPath(flags.shape, targets[0], 0.1, flags.points)) {
    targets.push_back(p);
  }

  path::PointProblem point;  // the defaults of job.proto; target and previous set per point
  absl::StatusOr<ga::ThreadPoolEvaluator> evaluator =
      ga::ThreadPoolEvaluator::Create(flags.threads, [&](absl::Span<const double> genome) {
        const path::PointEvaluation e =
            path::EvaluatePoint(model, point, robot::Vector6(genome.data()));
        return ga::Evaluation{
            e.fitness, {e.position_error, e.kinetic_energy, e.max_torque_ratio, e.max_step_ratio}};
      });
  if (!evaluator.ok()) {
    std::fprintf(stderr, "bench_plan: %s\n", evaluator.status().ToString().c_str());
    return 1;
  }

  std::vector<robot::Vector6> waypoints = {start};
  std::vector<double> errors, ga_times;
  const double planning_start = WallSeconds();
  for (int k = 1; k <= flags.points; ++k) {
    point.target = targets[k];
    point.previous = waypoints[k - 1];
    planner::PointSearch search;
    search.index = k;
    search.previous = ToArray(waypoints[k - 1]);
    if (k >= 2) search.before_previous = ToArray(waypoints[k - 2]);
    search.step_bound = ToArray(point.step_bound);
    search.q_min = ToArray(model.q_min());
    search.q_max = ToArray(model.q_max());
    search.options = planner::DefaultPointOptions();
    search.options.seed = flags.seed;
    absl::StatusOr<planner::PointResult> result = planner::PlanPoint(search, &*evaluator, nullptr);
    if (!result.ok()) {
      std::fprintf(stderr, "bench_plan: %s\n", result.status().ToString().c_str());
      return 1;
    }
    waypoints.push_back(robot::Vector6(result->theta.data()));
    errors.push_back(result->diagnostics[0]);
    ga_times.push_back(result->wall_time_s);
  }
  const double planning_time = WallSeconds() - planning_start;

  const control::MracGains gains =
      *path::TrackingGains(model, control::Parameterization::kDiagonal, {}, start);
  path::TrackingOptions tracking;
  tracking.mode = flags.mode;
  const double tracking_start = WallSeconds();
  absl::StatusOr<path::TrackingResult> tracked =
      path::TrackPath(model, targets, waypoints, gains, tracking);
  const double tracking_time = WallSeconds() - tracking_start;
  if (!tracked.ok()) {
    std::fprintf(stderr, "bench_plan: %s\n", tracked.status().ToString().c_str());
    return 1;
  }

  double max_error = 0, sum_sq = 0, ga_sum = 0;
  int outside = 0;
  for (size_t k = 0; k < errors.size(); ++k) {
    max_error = std::max(max_error, errors[k]);
    sum_sq += errors[k] * errors[k];
    ga_sum += ga_times[k];
    if (errors[k] > point.tolerance) ++outside;
  }
  const double rms_error = std::sqrt(sum_sq / errors.size());
  const double mean_ga = ga_sum / errors.size();
  const std::string mode = flags.mode == path::TrackingMode::kStepwise ? "stepwise" : "smooth";

  if (flags.json) {
    nlohmann::ordered_json j;
    j["shape"] = path::ShapeName(flags.shape);
    j["points"] = flags.points;
    j["threads"] = flags.threads;
    j["seed"] = flags.seed;
    j["mode"] = mode;
    j["mean_ga_time_per_point_s"] = mean_ga;
    j["planning_time_s"] = planning_time;
    j["max_position_error_m"] = max_error;
    j["rms_position_error_m"] = rms_error;
    j["outside_tolerance"] = outside;
    j["max_deviation_m"] = tracked->max_deviation;
    j["rms_deviation_m"] = tracked->rms_deviation;
    j["diverged"] = tracked->diverged;
    j["tracking_time_s"] = tracking_time;
    std::printf("%s\n", j.dump().c_str());
    return 0;
  }
  std::printf("%s, %d points, %d threads, %s tracking\n", path::ShapeName(flags.shape).c_str(),
              flags.points, flags.threads, mode.c_str());
  std::printf("GA time per point %.4f s (mean), planning %.2f s\n", mean_ga, planning_time);
  std::printf("waypoint position error max %.4g m, RMS %.4g m; %d of %d outside %.3g m\n",
              max_error, rms_error, outside, flags.points, point.tolerance);
  std::printf("tracked deviation max %.4g m, RMS %.4g m%s (simulated in %.2f s)\n",
              tracked->max_deviation, tracked->rms_deviation, tracked->diverged ? ", DIVERGED" : "",
              tracking_time);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  pumatune::sim::UsePortableLibm(argv);  // libm as on every other machine (portable_libm.h)
  Flags flags;
  if (std::optional<int> exit_code = ParseFlags(argc, argv, flags)) return *exit_code;
  return Run(flags);
}
