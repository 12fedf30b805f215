// server/path: the per-point GA (SPEC 6, eq. 28) over the worker's fitness, in process: every
// built-in path planned to the 1 mm tolerance within the step and torque constraints, a point out
// of reach reported by its error, results independent of the evaluator's threads, cancellation,
// and the hand-set gains tracking the planned circle.
#include "server/path/point_planner.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "server/ga/thread_pool_evaluator.h"
#include "worker/path/point_fitness.h"
#include "worker/path/shapes.h"
#include "worker/path/tracking.h"
#include "worker/robot/kinematics.h"
#include "worker/robot/puma560.h"

namespace pumatune::path {
namespace {

using planner::DefaultPointOptions;
using planner::PlanPoint;
using planner::PointResult;
using planner::PointSearch;
using planner::PointSeed;

// The tracking bound of the hand-set gains on the 148-point circle, m: measured 0.047 m stepwise
// and smooth, the static gravity sag of gains without a gravity term (tracking.h).
constexpr double kTrackingBound = 0.06;

const robot::Model& Akb() {
  static const robot::Model model = *robot::MakeModel(robot::kPuma560Akb);
  return model;
}

std::array<double, 6> ToArray(const Vector6& v) {
  std::array<double, 6> a;
  for (int i = 0; i < 6; ++i) a[i] = v[i];
  return a;
}

// The GA of point k of a path, with the fitness of `problem` on `threads` threads.
class PointPlanner {
 public:
  explicit PointPlanner(int threads)
      : evaluator_(*ga::ThreadPoolEvaluator::Create(threads, [this](absl::Span<const double> x) {
          const PointEvaluation e = EvaluatePoint(Akb(), problem_, Vector6(x.data()));
          return ga::Evaluation{
              e.fitness,
              {e.position_error, e.kinetic_energy, e.max_torque_ratio, e.max_step_ratio}};
        })) {}

  // θ_k for `target` from θ_{k−1} (and θ_{k−2}), with the default options and seed 7.
  absl::StatusOr<PointResult> Plan(int k, const Vector3& target, const Vector6& previous,
                                   const Vector6* before_previous,
                                   std::function<bool()> cancelled = nullptr) {
    problem_.target = target;
    problem_.previous = previous;
    PointSearch search;
    search.index = k;
    search.previous = ToArray(previous);
    if (before_previous != nullptr) search.before_previous = ToArray(*before_previous);
    search.step_bound = ToArray(problem_.step_bound);
    search.q_min = ToArray(Akb().q_min());
    search.q_max = ToArray(Akb().q_max());
    search.options = DefaultPointOptions();
    search.options.seed = 7;
    return PlanPoint(search, &evaluator_, std::move(cancelled));
  }

  const PointProblem& problem() const { return problem_; }

 private:
  PointProblem problem_;
  ga::ThreadPoolEvaluator evaluator_;
};

struct PlannedPath {
  std::vector<Vector3> targets;    // p_0..p_N
  std::vector<Vector6> waypoints;  // θ_0..θ_N
  std::vector<PointResult> results;
};

PlannedPath PlanPath(Shape shape, int n, int threads) {
  PointPlanner planner(threads);
  const Vector6 start = *DefaultStart(robot::kPuma560Akb);
  PlannedPath planned;
  planned.targets = {robot::FlangePose(Akb(), start).p};
  for (const Vector3& p : BuiltinPath(shape, planned.targets[0], 0.1, n)) {
    planned.targets.push_back(p);
  }
  planned.waypoints = {start};
  for (int k = 1; k <= n; ++k) {
    absl::StatusOr<PointResult> result =
        planner.Plan(k, planned.targets[k], planned.waypoints[k - 1],
                     k >= 2 ? &planned.waypoints[k - 2] : nullptr);
    if (!result.ok()) throw std::runtime_error(result.status().ToString());
    planned.waypoints.push_back(Vector6(result->theta.data()));
    planned.results.push_back(*std::move(result));
  }
  return planned;
}

TEST(PointPlannerTest, EveryBuiltinPathIsPlannedWithinToleranceAndConstraints) {
  const PointProblem defaults;
  for (Shape shape : {Shape::kCircle, Shape::kLine, Shape::kFigure8}) {
    const PlannedPath planned = PlanPath(shape, 148, 2);
    for (int k = 1; k <= 148; ++k) {
      const Vector6& theta = planned.waypoints[k];
      const PointResult& result = planned.results[k - 1];
      const double error = (robot::FlangePose(Akb(), theta).p - planned.targets[k]).norm();
      EXPECT_LE(error, defaults.tolerance) << ShapeName(shape) << " point " << k;
      EXPECT_TRUE(
          ((theta - planned.waypoints[k - 1]).array().abs() <= defaults.step_bound.array()).all())
          << ShapeName(shape) << " point " << k;
      ASSERT_EQ(result.diagnostics.size(), static_cast<size_t>(kPointDiagnostics));
      EXPECT_EQ(result.diagnostics[0], error);
      EXPECT_LE(result.diagnostics[2], 1.0) << ShapeName(shape) << " point " << k;
      EXPECT_EQ(result.generations, 30);
      ASSERT_EQ(result.history.size(), 31u);
      EXPECT_EQ(result.history.back().best, result.fitness);
      EXPECT_LE(result.history.back().best, result.history.front().best);
      EXPECT_GE(result.history.back().mean, result.history.back().best);
    }
  }
}

TEST(PointPlannerTest, APointOutOfReachIsPlannedAndReportedByItsError) {
  PointPlanner planner(2);
  const Vector6 start = *DefaultStart(robot::kPuma560Akb);
  const Vector3 far = robot::FlangePose(Akb(), start).p + Vector3(3, 0, 0);
  const PointResult result = *planner.Plan(1, far, start, nullptr);
  EXPECT_GT(result.diagnostics[0], planner.problem().tolerance);
  EXPECT_GT(result.diagnostics[0], 2.0);
  for (int i = 0; i < 6; ++i) EXPECT_LE(std::abs(result.theta[i] - start[i]), 0.05);
  EXPECT_TRUE(std::isfinite(result.fitness));
}

TEST(PointPlannerTest, TheResultDoesNotDependOnTheEvaluatorsThreads) {
  const PlannedPath one = PlanPath(Shape::kFigure8, 12, 1);
  const PlannedPath two = PlanPath(Shape::kFigure8, 12, 2);
  for (size_t k = 0; k < one.results.size(); ++k) {
    EXPECT_EQ(one.results[k].theta, two.results[k].theta) << "point " << k + 1;
    EXPECT_EQ(one.results[k].fitness, two.results[k].fitness);
    EXPECT_EQ(one.results[k].evaluations, two.results[k].evaluations);
    ASSERT_EQ(one.results[k].history.size(), two.results[k].history.size());
    for (size_t g = 0; g < one.results[k].history.size(); ++g) {
      EXPECT_EQ(one.results[k].history[g].best, two.results[k].history[g].best);
      EXPECT_EQ(one.results[k].history[g].mean, two.results[k].history[g].mean);
    }
  }
  EXPECT_NE(PointSeed(7, 1), PointSeed(7, 2));
  EXPECT_NE(PointSeed(7, 1), PointSeed(8, 1));
}

TEST(PointPlannerTest, CancellationStopsThePoint) {
  PointPlanner planner(1);
  const Vector6 start = *DefaultStart(robot::kPuma560Akb);
  int calls = 0;
  absl::StatusOr<PointResult> result = planner.Plan(1, robot::FlangePose(Akb(), start).p, start,
                                                    nullptr, [&] { return ++calls > 3; });
  EXPECT_EQ(result.status().code(), absl::StatusCode::kCancelled);
}

TEST(PointPlannerTest, EmptyBoundsAreRejected) {
  PointPlanner planner(1);
  Vector6 outside = *DefaultStart(robot::kPuma560Akb);
  outside[2] = Akb().q_max()[2] + 0.1;  // more than ε beyond joint 3's limit
  EXPECT_EQ(planner.Plan(1, Vector3::Zero(), outside, nullptr).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(PointPlannerTest, TheHandSetGainsTrackThePlannedCircle) {
  const PlannedPath planned = PlanPath(Shape::kCircle, 148, 2);
  const control::MracGains gains =
      *TrackingGains(Akb(), control::Parameterization::kDiagonal, {}, planned.waypoints[0]);
  for (TrackingMode mode : {TrackingMode::kStepwise, TrackingMode::kSmooth}) {
    TrackingOptions options;
    options.mode = mode;
    const TrackingResult tracked =
        *TrackPath(Akb(), planned.targets, planned.waypoints, gains, options);
    EXPECT_FALSE(tracked.diverged);
    EXPECT_LT(tracked.max_deviation, kTrackingBound);
    EXPECT_LE(tracked.rms_deviation, tracked.max_deviation);
    EXPECT_GT(tracked.max_deviation, 0);
  }
}

}  // namespace
}  // namespace pumatune::path
