// Path jobs (issue 6, SPEC 6) through the real coordinator and workers: every waypoint of a
// built-in path lands within the tolerance (checked here by the robot library's own forward
// kinematics) and within the step and torque bounds; the result is bit for bit the same whatever
// the worker count, a worker killed or the coordinator restarted mid-path; a point out of reach
// is reported for that point; bad input is refused with the field named.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "tests/integration/cluster.h"
#include "tests/integration/database.h"
#include "tests/integration/free_port.h"
#include "tests/integration/status_macros.h"
#include "worker/path/shapes.h"
#include "worker/robot/kinematics.h"
#include "worker/robot/puma560.h"

namespace pumatune::integration {
namespace {

// The bound of the tracked path with the hand-set gains, from worker/path/tracking.h: the arm
// sags under gravity, which the control law (paper eq. 13) leaves to the adaptation.
constexpr double kHandSetTrackingBound = 0.060;  // m

v1::JobSpec PathJob(uint64_t seed, v1::PathShape shape, uint32_t points) {
  v1::JobSpec spec;
  spec.set_name("path");
  spec.set_seed(seed);
  spec.mutable_path()->set_shape(shape);
  spec.mutable_path()->set_points(points);
  return spec;
}

struct PathResult {
  v1::Job job;
  v1::GetPathResponse path;
};

absl::StatusOr<PathResult> FetchPath(CoordinatorClient& client, int64_t job_id) {
  PathResult result;
  absl::StatusOr<v1::Job> job = client.GetJob(job_id);
  if (!job.ok()) return job.status();
  result.job = *job;
  v1::GetPathRequest request;
  request.set_job_id(job_id);
  for (uint32_t k = 1; k <= job->path().points(); ++k) request.add_history_points(k);
  absl::StatusOr<v1::GetPathResponse> path = client.GetPath(request);
  if (!path.ok()) return path.status();
  result.path = *std::move(path);
  return result;
}

// Bit for bit, but for wall times and job ids.
void ExpectSamePath(const PathResult& expected, const PathResult& actual) {
  EXPECT_EQ(actual.job.state(), expected.job.state());
  EXPECT_EQ(actual.job.reason(), expected.job.reason());
  auto without_times = [](v1::GetPathResponse path) {
    path.mutable_summary()->clear_planning_time_s();
    for (v1::Waypoint& w : *path.mutable_waypoints()) w.clear_wall_time_s();
    return path;
  };
  const v1::GetPathResponse a = without_times(expected.path), b = without_times(actual.path);
  ASSERT_EQ(a.waypoints_size(), b.waypoints_size());
  for (int k = 0; k < a.waypoints_size(); ++k) {
    ASSERT_EQ(a.waypoints(k).SerializeAsString(), b.waypoints(k).SerializeAsString())
        << "waypoint " << k + 1 << ":\n"
        << a.waypoints(k).DebugString() << "vs\n"
        << b.waypoints(k).DebugString();
  }
  EXPECT_EQ(a.start().SerializeAsString(), b.start().SerializeAsString());
  ASSERT_EQ(a.history_size(), b.history_size());
  for (int i = 0; i < a.history_size(); ++i) {
    ASSERT_EQ(a.history(i).SerializeAsString(), b.history(i).SerializeAsString()) << "row " << i;
  }
  ASSERT_EQ(a.track_size(), b.track_size());
  for (int i = 0; i < a.track_size(); ++i) {
    ASSERT_EQ(a.track(i).SerializeAsString(), b.track(i).SerializeAsString()) << "sample " << i;
  }
  EXPECT_EQ(a.summary().SerializeAsString(), b.summary().SerializeAsString());
}

// Polls until `points` waypoints are committed; an error if the job ends first.
absl::Status WaitForPoints(CoordinatorClient& client, int64_t job_id, uint32_t points) {
  const absl::Time until = absl::Now() + kJobTimeout;
  while (absl::Now() < until) {
    absl::StatusOr<v1::Job> job = client.GetJob(job_id);
    if (job.ok() && job->path().planned() >= points) return absl::OkStatus();
    if (job.ok() && IsFinal(job->state())) {
      return absl::FailedPreconditionError(absl::StrCat("job ", job_id, " ended first"));
    }
    absl::SleepFor(absl::Milliseconds(20));
  }
  return absl::DeadlineExceededError(absl::StrCat("job ", job_id, " planned too slowly"));
}

class PathJobTest : public ClusterTest {
 protected:
  absl::StatusOr<PathResult> RunUndisturbedPath(const v1::JobSpec& spec, int workers,
                                                const std::string& db) {
    absl::StatusOr<int64_t> id = RunAlone(spec, workers, db);
    if (!id.ok()) return id.status();
    CoordinatorClient client = Client();
    absl::StatusOr<PathResult> result = FetchPath(client, *id);
    KillAll();
    return result;
  }
};

TEST_F(PathJobTest, ACircleOfTheDefault148PointsIsTheSameOnOneAndThreeWorkers) {
  const v1::JobSpec spec = PathJob(/*seed=*/3, v1::PATH_SHAPE_CIRCLE, 0);
  ASSERT_OK_AND_ASSIGN(const PathResult one, RunUndisturbedPath(spec, 1, "one.db"));
  ASSERT_OK_AND_ASSIGN(const PathResult three, RunUndisturbedPath(spec, 3, "three.db"));
  ExpectSamePath(one, three);

  ASSERT_EQ(one.job.state(), v1::JOB_STATE_SUCCEEDED) << one.job.reason();
  ASSERT_EQ(one.path.waypoints_size(), 148);
  EXPECT_EQ(one.path.history_size(), 148 * 31);  // generations 0..30 of every point
  const robot::Model model = *robot::MakeModel(robot::kPuma560Akb);
  const v1::Waypoint* previous = &one.path.start();
  for (const v1::Waypoint& w : one.path.waypoints()) {
    robot::Vector6 theta, step;
    for (int i = 0; i < 6; ++i) {
      theta[i] = w.theta(i);
      step[i] = w.theta(i) - previous->theta(i);
    }
    const robot::Vector3 target(w.target().x(), w.target().y(), w.target().z());
    const double error = (robot::FlangePose(model, theta).p - target).norm();
    EXPECT_LE(error, 1e-3) << "point " << w.index();
    EXPECT_NEAR(error, w.position_error_m(), 1e-12) << "point " << w.index();
    EXPECT_TRUE(w.within_tolerance());
    EXPECT_LE(step.cwiseAbs().maxCoeff(), 0.05) << "step bound, point " << w.index();
    EXPECT_LE(w.max_torque_ratio(), 1.0) << "torque bound, point " << w.index();
    previous = &w;
  }
  EXPECT_TRUE(one.job.path().tracked());
  EXPECT_FALSE(one.job.path().diverged());
  EXPECT_EQ(one.job.path().tracked_s(), 148 * 0.5);  // stepwise, each point held 0.5 s
  EXPECT_LT(one.job.path().max_deviation_m(), kHandSetTrackingBound);
  EXPECT_GT(one.path.track_size(), 100);
}

TEST_F(PathJobTest, AWorkerKilledMidPathChangesNothing) {
  const v1::JobSpec spec = PathJob(/*seed=*/8, v1::PATH_SHAPE_FIGURE8, 40);
  ASSERT_OK_AND_ASSIGN(const PathResult undisturbed, RunUndisturbedPath(spec, 2, "undisturbed.db"));

  ASSERT_OK(StartCoordinator());
  std::vector<Process*> workers(2);
  for (Process*& w : workers) {
    ASSERT_OK_AND_ASSIGN(w, StartWorker());
  }
  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(spec));
  for (uint32_t k : {5u, 15u, 25u}) {
    ASSERT_OK(WaitForPoints(client, job.id(), k));
    Process*& victim = workers[k % 2];
    victim->Kill();
    ASSERT_OK_AND_ASSIGN(victim, StartWorker());
  }
  ASSERT_OK(client.WaitForEnd(job.id(), kJobTimeout).status());
  ASSERT_OK_AND_ASSIGN(const PathResult disturbed, FetchPath(client, job.id()));
  ExpectSamePath(undisturbed, disturbed);
}

TEST_F(PathJobTest, ACoordinatorKilledMidPathResumesAfterItsLastWaypoint) {
  v1::JobSpec spec = PathJob(/*seed=*/11, v1::PATH_SHAPE_LINE, 60);
  spec.mutable_path()->set_mode(v1::TRACKING_MODE_SMOOTH);
  ASSERT_OK_AND_ASSIGN(const PathResult undisturbed, RunUndisturbedPath(spec, 2, "undisturbed.db"));

  CoordinatorConfig config;
  ASSERT_OK_AND_ASSIGN(config.client_port, FreePort());
  ASSERT_OK_AND_ASSIGN(config.worker_port, FreePort());
  ASSERT_OK(StartCoordinator(config));
  ASSERT_OK(StartWorker().status());
  ASSERT_OK(StartWorker().status());
  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(spec));
  ASSERT_OK(WaitForPoints(client, job.id(), 10));
  KillCoordinator();
  ASSERT_OK(StartCoordinator(config));
  ASSERT_OK(client.WaitForEnd(job.id(), kJobTimeout).status());
  ASSERT_OK_AND_ASSIGN(const PathResult resumed, FetchPath(client, job.id()));
  ExpectSamePath(undisturbed, resumed);
  // It was cut short, and resumed after a waypoint.
  ASSERT_OK_AND_ASSIGN(const Database db, Database::OpenReadOnly(db_path()));
  EXPECT_EQ(*db.QueryInt(absl::StrCat("SELECT COUNT(*) FROM job_events WHERE job_id = ", job.id(),
                                      " AND message LIKE 'resumed after point %'")),
            1);
}

TEST_F(PathJobTest, APointOutOfReachIsReportedForThatPointAndTheJobGoesOn) {
  const robot::Model model = *robot::MakeModel(robot::kPuma560Akb);
  const robot::Vector3 p0 = robot::FlangePose(model, *path::DefaultStart(robot::kPuma560Akb)).p;
  v1::JobSpec spec;
  spec.set_name("out of reach");
  for (const robot::Vector3& p :
       {robot::Vector3(p0 + robot::Vector3(0, 0.002, 0)), robot::Vector3(3.0, 0, 0.7),
        robot::Vector3(p0 + robot::Vector3(0, 0.004, 0))}) {
    v1::Point3* point = spec.mutable_path()->add_waypoints();
    point->set_x(p.x());
    point->set_y(p.y());
    point->set_z(p.z());
  }
  ASSERT_OK(StartCoordinator());
  ASSERT_OK(StartWorker().status());
  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(spec));
  ASSERT_OK_AND_ASSIGN(const v1::Job end, client.WaitForEnd(job.id(), kJobTimeout));
  EXPECT_EQ(end.state(), v1::JOB_STATE_SUCCEEDED) << end.reason();
  EXPECT_NE(end.reason().find("outside the 1 mm tolerance (2"), std::string::npos) << end.reason();
  ASSERT_OK_AND_ASSIGN(const PathResult result, FetchPath(client, job.id()));
  ASSERT_EQ(result.path.waypoints_size(), 3);
  EXPECT_TRUE(result.path.waypoints(0).within_tolerance());
  EXPECT_FALSE(result.path.waypoints(1).within_tolerance());
  EXPECT_GT(result.path.waypoints(1).position_error_m(), 1.5);
  // The coordinator keeps serving.
  ASSERT_OK_AND_ASSIGN(const v1::Job again, client.Submit(PathJob(1, v1::PATH_SHAPE_LINE, 3)));
  EXPECT_EQ(client.WaitForEnd(again.id(), kJobTimeout)->state(), v1::JOB_STATE_SUCCEEDED);
}

TEST_F(PathJobTest, GainsFromATuningJobAreCopiedIntoTheSpec) {
  ASSERT_OK(StartCoordinator());
  ASSERT_OK(StartWorker().status());
  CoordinatorClient client = Client();
  v1::JobSpec tuning;
  tuning.mutable_mrac();
  tuning.mutable_ga()->set_islands(1);
  tuning.mutable_ga()->set_population_size(8);
  tuning.mutable_stopping()->set_generations(2);
  ASSERT_OK_AND_ASSIGN(const v1::Job tuned, client.Submit(tuning));
  ASSERT_OK(client.WaitForEnd(tuned.id(), kJobTimeout).status());
  ASSERT_OK_AND_ASSIGN(const v1::GetBestResponse best, client.GetBest(tuned.id()));

  v1::JobSpec spec = PathJob(2, v1::PATH_SHAPE_CIRCLE, 12);
  spec.mutable_path()->set_gains_from_job(tuned.id());
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(spec));
  ASSERT_EQ(job.spec().path().gains_size(), best.gains_size());
  for (int g = 0; g < best.gains_size(); ++g) {
    EXPECT_EQ(job.spec().path().gains(g), best.gains(g)) << best.gene_names(g);
  }
  EXPECT_EQ(client.WaitForEnd(job.id(), kJobTimeout)->state(), v1::JOB_STATE_SUCCEEDED);
  // A path job has waypoints, not a best genome.
  EXPECT_EQ(client.GetBest(job.id()).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST_F(PathJobTest, BadPathSpecsAndRequestsAreRefusedNamingTheField) {
  ASSERT_OK(StartCoordinator());
  CoordinatorClient client = Client();
  struct Case {
    std::function<void(v1::PathPlanning&)> edit;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](v1::PathPlanning& p) { p.set_tolerance_m(-1); }, "spec.path.tolerance_m: "},
      {[](v1::PathPlanning& p) { p.set_lambda(std::nan("")); }, "spec.path.lambda: "},
      {[](v1::PathPlanning& p) { p.add_step_bound(0.1); }, "spec.path.step_bound: "},
      {[](v1::PathPlanning& p) { p.set_points(20000); }, "spec.path.points: "},
      {[](v1::PathPlanning& p) { p.set_model("puma"); }, "spec.path.model: "},
      {[](v1::PathPlanning& p) { p.set_rtol(0); }, "spec.path.rtol: "},
      {[](v1::PathPlanning& p) { p.set_atol(-1); }, "spec.path.atol: "},
      {[](v1::PathPlanning& p) { p.set_max_step_s(1e6); }, "spec.path.max_step_s: "},
      {[](v1::PathPlanning& p) { p.set_solver(static_cast<v1::Solver>(9)); }, "spec.path.solver: "},
      {[](v1::PathPlanning& p) { p.add_gains(1); }, "spec.path.gains: "},
      {[](v1::PathPlanning& p) { p.set_gains_from_job(99); }, "spec.path.gains_from_job: "},
      {[](v1::PathPlanning& p) {
         for (double q : {0.0, 0.0, 0.0, 0.0, 0.0, 100.0}) p.add_start(q);
       },
       "spec.path.start[5]: "},
      {[](v1::PathPlanning& p) { p.add_waypoints()->set_x(std::nan("")); },
       "spec.path.waypoints[0]: "},
  };
  for (const Case& c : cases) {
    v1::JobSpec spec = PathJob(1, v1::PATH_SHAPE_CIRCLE, 10);
    c.edit(*spec.mutable_path());
    absl::StatusOr<v1::Job> job = client.Submit(spec);
    EXPECT_EQ(job.status().code(), absl::StatusCode::kInvalidArgument) << c.message;
    EXPECT_EQ(job.status().message().substr(0, c.message.size()), c.message)
        << job.status().message();
  }

  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(PathJob(1, v1::PATH_SHAPE_LINE, 4)));
  v1::GetPathRequest request;
  request.set_job_id(job.id());
  request.add_history_points(5);
  const absl::Status past_the_end = client.GetPath(request).status();
  EXPECT_EQ(past_the_end.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(past_the_end.message(), "history_points[0]: points are 1..4, got 5");
  request.set_job_id(job.id() + 100);
  EXPECT_EQ(client.GetPath(request).status().code(), absl::StatusCode::kNotFound);
}

TEST_F(PathJobTest, TheCliPlansShowsAndListsTheHistoryOfAPathJob) {
  ASSERT_OK(StartCoordinator());
  ASSERT_OK(StartWorker().status());
  ASSERT_OK_AND_ASSIGN(const CliRun plan,
                       RunCli({"plan", "--path", "figure8", "--points", "60", "--watch"}));
  EXPECT_EQ(plan.exit_code, 0) << plan.err;
  EXPECT_NE(plan.out.find("SUCCEEDED: planned 60 points, all within 1 mm"), std::string::npos)
      << plan.out;
  EXPECT_NE(plan.out.find("60/60 points, 0 outside the tolerance"), std::string::npos) << plan.out;
  const std::string id = plan.out.substr(0, plan.out.find('\n'));

  ASSERT_OK_AND_ASSIGN(const CliRun show, RunCli({"show", id}));
  EXPECT_EQ(show.exit_code, 0) << show.err;
  EXPECT_NE(show.out.find("path planning: figure8 of 60 points"), std::string::npos) << show.out;
  ASSERT_OK_AND_ASSIGN(const CliRun history, RunCli({"history", id, "--csv"}));
  EXPECT_EQ(history.exit_code, 0) << history.err;
  EXPECT_EQ(std::count(history.out.begin(), history.out.end(), '\n'), 61) << history.out;
  EXPECT_EQ(history.out.substr(0, history.out.find('\n')),
            "point,target_x,target_y,target_z,theta1,theta2,theta3,theta4,theta5,theta6,error_mm,"
            "kinetic_energy,max_torque_ratio,fitness,generations,evaluations,within_tolerance,"
            "wall_time_s");
  ASSERT_OK_AND_ASSIGN(const CliRun point, RunCli({"history", id, "--point", "60", "--csv"}));
  EXPECT_EQ(point.exit_code, 0) << point.err;
  EXPECT_EQ(point.out.substr(0, point.out.find('\n')), "point,generation,best,mean,evaluations");
  EXPECT_EQ(std::count(point.out.begin(), point.out.end(), '\n'), 32) << point.out;

  // A gains file drives the closed loop.
  ASSERT_OK_AND_ASSIGN(
      const CliRun gains,
      RunCli({"plan", "--path", "line", "--points", "5", "--gains",
              std::string(PUMATUNE_SOURCE_DIR) + "/client/examples/hand-tuned.json", "--watch"}));
  EXPECT_EQ(gains.exit_code, 0) << gains.err;
  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job job,
                       client.GetJob(std::stoll(gains.out.substr(0, gains.out.find('\n')))));
  EXPECT_EQ(job.spec().path().gains_size(), 35);
  EXPECT_EQ(job.spec().path().parameterization(), v1::PARAMETERIZATION_DIAGONAL);

  const std::string csv = dir() + "/bad.csv";
  std::ofstream(csv) << "x,y,z\n0.5,0.1,0.6\n0.5,0.1,oops\n";
  ASSERT_OK_AND_ASSIGN(const CliRun bad, RunCli({"plan", "--path", csv}));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("bad.csv line 3: field z: 'oops' is not a finite number"),
            std::string::npos)
      << bad.err;
  ASSERT_OK_AND_ASSIGN(const CliRun shape, RunCli({"plan", "--path", "spiral"}));
  EXPECT_EQ(shape.exit_code, 2);
  EXPECT_NE(shape.err.find("--path: expected circle, line, figure8 or a FILE.csv"),
            std::string::npos)
      << shape.err;
}

}  // namespace
}  // namespace pumatune::integration
