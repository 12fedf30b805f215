// `pumatune plan --path circle|line|figure8|FILE.csv [--points 148] [--gains FILE | --from-job ID]
// [--mode stepwise|smooth] [--watch] ...`: submits a path job (SPEC 6: GA inverse kinematics for
// each point, then the MRAC closed loop along the waypoints) and prints its id; --watch then
// follows it to its end and prints its result.
#include <iostream>
#include <memory>
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/args/vector_arg.h"
#include "client/commands/registry.h"
#include "client/files/gains_file.h"
#include "client/files/path_file.h"
#include "client/output/job_summary.h"
#include "client/rpc/connection.h"
#include "client/rpc/coordinator_client.h"
#include "client/rpc/job_submission.h"
#include "client/rpc/job_target.h"
#include "client/rpc/job_watch.h"
#include "worker/problems/proto_mapping.h"
#include "worker/problems/spec_defaults.h"

namespace pumatune::cli {
namespace {

namespace defaults = problems::defaults;

struct PlanOptions {
  std::string path;
  uint32_t points = 0;
  double size = 0;
  std::string model;
  std::string start;
  double tolerance = 0;
  double lambda = 0;
  std::string step_bound;
  double segment_time = 0;
  std::string gains;
  int64_t from_job = 0;
  std::string mode = "stepwise";
  double hold = 0;
  std::string actuators = "unlimited";
  uint32_t population = 0;
  uint32_t generations = 0;
  uint64_t seed = 0;
  std::string name;
  bool watch = false;
  bool json = false;
  ConnectionOptions connection;
  const CLI::Option* lambda_flag = nullptr;
};

absl::Status SetShapeOrPoints(const PlanOptions& o, v1::PathPlanning& path) {
  if (o.path == "circle") {
    path.set_shape(v1::PATH_SHAPE_CIRCLE);
  } else if (o.path == "line") {
    path.set_shape(v1::PATH_SHAPE_LINE);
  } else if (o.path == "figure8") {
    path.set_shape(v1::PATH_SHAPE_FIGURE8);
  } else if (absl::EndsWithIgnoreCase(o.path, ".csv")) {
    if (o.points != 0 || o.size != 0) {
      return absl::InvalidArgumentError(
          "--points and --size are for the built-in paths; a CSV path has its own points");
    }
    absl::StatusOr<std::vector<v1::Point3>> points = ReadPathCsv(o.path);
    if (!points.ok()) return points.status();
    for (v1::Point3& p : *points) *path.add_waypoints() = std::move(p);
    return absl::OkStatus();
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat("--path: expected circle, line, figure8 or a FILE.csv, got '", o.path, "'"));
  }
  path.set_points(o.points);
  path.set_size_m(o.size);
  return absl::OkStatus();
}

absl::StatusOr<v1::JobSpec> Spec(const PlanOptions& o) {
  v1::JobSpec spec;
  spec.set_name(o.name.empty() ? absl::StrCat("plan ", o.path) : o.name);
  spec.set_seed(o.seed);
  spec.mutable_ga()->set_population_size(o.population);
  spec.mutable_stopping()->set_generations(o.generations);
  v1::PathPlanning& path = *spec.mutable_path();
  if (absl::Status s = SetShapeOrPoints(o, path); !s.ok()) return s;
  path.set_model(o.model);
  if (!o.start.empty()) {
    absl::StatusOr<robot::Vector6> start = ParseVector6("--start", o.start);
    if (!start.ok()) return start.status();
    path.mutable_start()->Add(start->data(), start->data() + 6);
  }
  if (!o.step_bound.empty()) {
    absl::StatusOr<robot::Vector6> epsilon = ParseVector6("--step-bound", o.step_bound);
    if (!epsilon.ok()) return epsilon.status();
    path.mutable_step_bound()->Add(epsilon->data(), epsilon->data() + 6);
  }
  path.set_tolerance_m(o.tolerance);
  if (o.lambda_flag->count() > 0) path.set_lambda(o.lambda);
  path.set_segment_time_s(o.segment_time);
  path.set_hold_s(o.hold);
  path.set_mode(o.mode == "smooth" ? v1::TRACKING_MODE_SMOOTH : v1::TRACKING_MODE_STEPWISE);
  path.set_actuators(o.actuators == "table4" ? v1::ACTUATOR_MODE_TABLE4
                                             : v1::ACTUATOR_MODE_UNLIMITED);
  if (!o.gains.empty()) {
    absl::StatusOr<control::MracGains> gains = ReadGainsFile(o.gains);
    if (!gains.ok()) return gains.status();
    for (double g : control::GenomeFromGains(*gains)) path.add_gains(g);
    path.set_parameterization(problems::ParameterizationToProto(gains->parameterization));
  }
  path.set_gains_from_job(o.from_job);
  return spec;
}

absl::Status RunPlan(const PlanOptions& o) {
  absl::StatusOr<v1::JobSpec> spec = Spec(o);
  if (!spec.ok()) return spec.status();
  const absl::StatusOr<CoordinatorClient> client = CoordinatorClient::Open(o.connection);
  if (!client.ok()) return client.status();
  absl::StatusOr<v1::Job> submitted = SubmitJob(*client, *spec);
  if (!submitted.ok()) return submitted.status();
  v1::Job job = *std::move(submitted);
  PrintSubmitted(job, o.json, o.watch);
  if (!o.watch) return absl::OkStatus();
  absl::Status watched = WatchJobToEnd(*client, job.id(), ChooseWatchOutput(o.json), std::cout);
  if (!o.json) {
    if (absl::StatusOr<v1::Job> done = FetchJob(*client, job.id()); done.ok()) {
      std::cout << "job " << done->id() << ": " << PathResultSummary(done->path()) << "\n";
    }
  }
  return watched;
}

}  // namespace

Command AddPlanCommand(CLI::App& app) {
  CLI::App* plan = app.add_subcommand(
      "plan",
      "Submit a path job: GA inverse kinematics along a path, then the MRAC closed loop along it");
  auto o = std::make_shared<PlanOptions>();
  plan->add_option("--path", o->path,
                   "circle, line, figure8 (through the start's flange position, in the y-z "
                   "plane), or a CSV file of points with the header x,y,z (m)")
      ->required();
  plan->add_option(
      "--points", o->points,
      absl::StrFormat("Points of a built-in path (default %d)", defaults::kPathPoints));
  plan->add_option("--size", o->size,
                   absl::StrFormat("Radius, length or half-width of a built-in path, m (%g)",
                                   defaults::kPathSize));
  plan->add_option("--model", o->model, "puma560-akb (default) or puma560-rtb");
  plan->add_option("--start", o->start,
                   "Start configuration q1,...,q6, rad (default: the model's)");
  plan->add_option("--tolerance", o->tolerance,
                   absl::StrFormat("Flange position tolerance, m (%g)", defaults::kPathTolerance));
  o->lambda_flag =
      plan->add_option("--lambda", o->lambda,
                       absl::StrFormat("Weight of the move's KE, 1/J (%g)", defaults::kPathLambda));
  plan->add_option(
      "--step-bound", o->step_bound,
      absl::StrFormat("Largest move per point e1,...,e6, rad (%g)", defaults::kPathStepBound));
  plan->add_option("--segment-time", o->segment_time,
                   absl::StrFormat("Time of one move, s (%g)", defaults::kPathSegmentTime));
  CLI::Option* gains = plan->add_option("--gains", o->gains, "Gains file driving the closed loop");
  CLI::Option* from_job =
      plan->add_option("--from-job", o->from_job, "Use the best gains of this tuning job");
  gains->excludes(from_job);
  plan->add_option("--mode", o->mode, "Tracking: stepwise (hold each waypoint) or smooth (spline)")
      ->check(CLI::IsMember({"stepwise", "smooth"}));
  plan->add_option(
      "--hold", o->hold,
      absl::StrFormat("Stepwise: how long each waypoint is held, s (%g)", defaults::kPathHold));
  plan->add_option("--actuators", o->actuators, "unlimited (default) or table4")
      ->check(CLI::IsMember({"unlimited", "table4"}));
  plan->add_option(
      "--population", o->population,
      absl::StrFormat("Population of each point's GA (%d)", defaults::kPathPopulation));
  plan->add_option(
      "--generations", o->generations,
      absl::StrFormat("Generations of each point's GA (%d)", defaults::kPathGenerations));
  plan->add_option("--seed", o->seed, "Seed (0)");
  plan->add_option("--name", o->name, "Job name (default: \"plan <path>\")");
  plan->add_flag("--watch", o->watch, "Then watch the job to its end");
  plan->add_flag("--json", o->json,
                 "Print the Job as JSON (with --watch: JSON lines, the Job then the stream)");
  AddConnectionFlags(*plan, o->connection);
  return {plan, [o]() { return RunPlan(*o); }};
}

}  // namespace pumatune::cli
