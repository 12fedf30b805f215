// worker/path: the built-in shapes, the fitness of one path point (eq. 28, SPEC 6) against
// independent computations, its validation, and the tracking loop.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "absl/strings/match.h"
#include "worker/control/gains.h"
#include "worker/path/point_fitness.h"
#include "worker/path/shapes.h"
#include "worker/path/tracking.h"
#include "worker/robot/data.h"
#include "worker/robot/dynamics.h"
#include "worker/robot/kinematics.h"
#include "worker/robot/puma560.h"

namespace pumatune::path {
namespace {

const robot::Model& Akb() {
  static const robot::Model model = *robot::MakeModel(robot::kPuma560Akb);
  return model;
}

TEST(ShapesTest, NamesRoundTrip) {
  for (Shape shape : {Shape::kCircle, Shape::kLine, Shape::kFigure8}) {
    EXPECT_EQ(*ParseShape(ShapeName(shape)), shape);
  }
  absl::StatusOr<Shape> bad = ParseShape("square");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("circle, line, figure8"), std::string::npos);
}

TEST(ShapesTest, PointsLieInTheVerticalPlaneAndClosedShapesEndAtTheStart) {
  const Vector3 p0(0.6, 0.15, 0.7);
  for (Shape shape : {Shape::kCircle, Shape::kLine, Shape::kFigure8}) {
    const std::vector<Vector3> points = BuiltinPath(shape, p0, 0.1, 148);
    ASSERT_EQ(points.size(), 148u) << ShapeName(shape);
    for (const Vector3& p : points) {
      EXPECT_EQ(p.x(), p0.x()) << ShapeName(shape);
      EXPECT_LE((p - p0).norm(), 0.2 + 1e-12) << ShapeName(shape);
    }
    if (shape != Shape::kLine) {
      EXPECT_NEAR((points.back() - p0).norm(), 0, 1e-15);
    }
  }
  const std::vector<Vector3> circle = BuiltinPath(Shape::kCircle, p0, 0.1, 4);
  EXPECT_NEAR((circle[0] - Vector3(0.6, 0.05, 0.8)).norm(), 0, 1e-15);  // s = 1/4
  EXPECT_NEAR((circle[1] - Vector3(0.6, -0.05, 0.7)).norm(), 0, 1e-15);
  EXPECT_NEAR((BuiltinPath(Shape::kLine, p0, 0.1, 4)[3] - Vector3(0.6, 0.05, 0.7)).norm(), 0,
              1e-15);
}

// Every point of every shape (size 0.1 m) from the default start is within the arm's reach with
// margin: with the wrist centre (the flange of both models) at horizontal distance r from the base
// axis, height z above the shoulder and the shoulder offset d = 0.15 m sideways, the arm's plane
// holds h = √(r² − d²) (> 0.1 m: away from the shoulder singularity h = 0) and the shoulder-wrist
// distance D = √(h² + z²), which must lie 0.1 m inside |a2 − l3| … a2 + l3 (a2 the upper arm, l3
// the forearm from the elbow to the wrist).
TEST(ShapesTest, TheShapesAreReachableFromTheDefaultStart) {
  struct Arm {
    absl::string_view model;
    double a2, l3, d;
  };
  for (const Arm& arm : {Arm{robot::kPuma560Akb, 0.4318, std::hypot(0.4331, 0.0203), 0.1501},
                         Arm{robot::kPuma560Rtb, 0.4318, std::hypot(0.4318, 0.0203), 0.15005}}) {
    const robot::Model model = *robot::MakeModel(arm.model);
    const Vector6 start = *DefaultStart(arm.model);
    EXPECT_TRUE((start.array() >= model.q_min().array()).all()) << arm.model;
    EXPECT_TRUE((start.array() <= model.q_max().array()).all()) << arm.model;
    robot::Data data;
    robot::ForwardKinematics(model, data, start);
    const Vector3 shoulder = data.oMi[0].p;  // on joint 1's axis, at joint 2's height
    for (Shape shape : {Shape::kCircle, Shape::kLine, Shape::kFigure8}) {
      for (const Vector3& p : BuiltinPath(shape, data.oMf.p, 0.1, 148)) {
        const Vector3 v = p - shoulder;
        const double h = std::sqrt(v.head<2>().squaredNorm() - arm.d * arm.d);
        const double D = std::hypot(h, v.z());
        EXPECT_GT(h, 0.1) << arm.model << " " << ShapeName(shape);
        EXPECT_GT(D, std::abs(arm.a2 - arm.l3) + 0.1) << arm.model << " " << ShapeName(shape);
        EXPECT_LT(D, arm.a2 + arm.l3 - 0.1) << arm.model << " " << ShapeName(shape);
      }
    }
  }
  EXPECT_FALSE(DefaultStart("puma600").ok());
}

PointProblem ProblemAt(const Vector6& previous, const Vector3& target) {
  PointProblem problem;
  problem.previous = previous;
  problem.target = target;
  return problem;
}

TEST(PointFitnessTest, ReachingTheTargetWithoutMovingScoresZero) {
  const Vector6 start = *DefaultStart(robot::kPuma560Akb);
  const PointProblem problem = ProblemAt(start, robot::FlangePose(Akb(), start).p);
  const PointEvaluation e = EvaluatePoint(Akb(), problem, start);
  EXPECT_EQ(e.position_error, 0);
  EXPECT_EQ(e.kinetic_energy, 0);
  EXPECT_EQ(e.max_step_ratio, 0);
  EXPECT_GT(e.max_torque_ratio, 0.1);  // gravity holds the arm
  EXPECT_LT(e.max_torque_ratio, 1);
  EXPECT_EQ(e.fitness, 0);
}

TEST(PointFitnessTest, TermsMatchIndependentComputations) {
  const Vector6 start = *DefaultStart(robot::kPuma560Akb);
  const Vector6 dtheta(0.01, -0.02, 0.015, 0.03, -0.01, 0.02);
  const Vector6 theta = start + dtheta;
  PointProblem problem = ProblemAt(start, Vector3(0.6, 0.1, 0.7));
  problem.lambda = 2.0;
  problem.segment_time = 0.2;
  const PointEvaluation e = EvaluatePoint(Akb(), problem, theta);

  const Vector3 reached = robot::FlangePose(Akb(), theta).p;
  EXPECT_EQ(e.reached, reached);
  EXPECT_DOUBLE_EQ(e.position_error, (reached - problem.target).norm());
  // KE = ½ Δθᵀ M Δθ / Δt² with M = Σ_j (columns of RNEA minus gravity): by hand.
  robot::Data data;
  const robot::Matrix6 M = robot::MassMatrixByRnea(Akb(), data, start);
  double ke = 0;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) ke += 0.5 * dtheta[i] * M(i, j) * dtheta[j];
  }
  ke /= 0.2 * 0.2;
  EXPECT_NEAR(e.kinetic_energy, ke, 1e-12 * ke);
  // The cubic move: rest at both ends with θ̈ = ±6Δθ/Δt², θ̇ = 1.5Δθ/Δt halfway.
  const Vector6 zero = Vector6::Zero();
  const Vector6 a = 6 * dtheta / (0.2 * 0.2);
  Vector6 ratio = zero;
  const Vector6 mid = start + 0.5 * dtheta, qd_mid = 1.5 * dtheta / 0.2, a_end = -a;
  for (const auto& [q, qd, qdd] : {std::tuple{start, zero, a}, std::tuple{mid, qd_mid, zero},
                                   std::tuple{theta, zero, a_end}}) {
    ratio = ratio.cwiseMax(
        robot::Rnea(Akb(), data, q, qd, qdd).cwiseAbs().cwiseQuotient(Akb().tau_max()));
  }
  EXPECT_DOUBLE_EQ(e.max_torque_ratio, ratio.maxCoeff());
  EXPECT_DOUBLE_EQ(e.max_step_ratio, 0.03 / 0.05);
  ASSERT_LT(e.max_torque_ratio, 1);
  EXPECT_NEAR(e.fitness, e.position_error * e.position_error / 1e-6 + 2.0 * ke, 1e-9 * e.fitness);
}

TEST(PointFitnessTest, ViolatedConstraintsArePenalised) {
  const Vector6 start = *DefaultStart(robot::kPuma560Akb);
  const PointProblem problem = ProblemAt(start, robot::FlangePose(Akb(), start).p);
  // Joint 4 moves 0.06 rad: 1.2 ε. The move's torque stays inside Table 4's.
  Vector6 theta = start;
  theta[3] += 0.06;
  PointEvaluation e = EvaluatePoint(Akb(), problem, theta);
  ASSERT_LT(e.max_torque_ratio, 1);
  EXPECT_DOUBLE_EQ(e.max_step_ratio, 1.2);
  const double free = e.position_error * e.position_error / 1e-6 + e.kinetic_energy;
  EXPECT_NEAR(e.fitness - free, kPenaltyWeight * 0.2 * 0.2, 1e-6 * kPenaltyWeight * 0.04);

  // Joint 2 within its step bound, but 0.04 rad in 0.02 s needs far more than 180.4 N·m.
  PointProblem fast = problem;
  fast.segment_time = 0.02;
  theta = start;
  theta[1] += 0.04;
  e = EvaluatePoint(Akb(), fast, theta);
  EXPECT_LE(e.max_step_ratio, 1);
  ASSERT_GT(e.max_torque_ratio, 1.5);
  EXPECT_GT(e.fitness, kPenaltyWeight * 0.25);
}

TEST(PointFitnessTest, ValidationNamesTheField) {
  const std::vector<std::pair<std::string, std::function<void(PointProblem&)>>> cases = {
      {"target: not finite", [](PointProblem& p) { p.target.x() = NAN; }},
      {"previous: not finite", [](PointProblem& p) { p.previous[5] = INFINITY; }},
      {"tolerance_m: must be > 0, got 0", [](PointProblem& p) { p.tolerance = 0; }},
      {"lambda: must be finite and >= 0, got -0.5", [](PointProblem& p) { p.lambda = -0.5; }},
      {"step_bound[1]: must be finite and > 0, got -1",
       [](PointProblem& p) { p.step_bound[1] = -1; }},
      {"segment_time_s: must be finite and > 0, got 0",
       [](PointProblem& p) { p.segment_time = 0; }},
  };
  EXPECT_TRUE(ValidatePointProblem(PointProblem{}).ok());
  for (const auto& [expected, spoil] : cases) {
    PointProblem problem;
    spoil(problem);
    const absl::Status status = ValidatePointProblem(problem);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << expected;
    EXPECT_EQ(status.message(), expected);
  }
}

TEST(TrackingTest, HeldWaypointsStayOnThePath) {
  // No motion commanded: the arm stays at rest at θ0 and on the path, provided gravity is
  // balanced from the start.
  // Joints 2, 3 and 5 away from 0, so that Mp θd can balance gravity there.
  const Vector6 start(0, -std::numbers::pi / 4, std::numbers::pi, 0, -std::numbers::pi / 4, 0);
  const Vector3 p0 = robot::FlangePose(Akb(), start).p;
  const control::MracGains gains =
      *TrackingGains(Akb(), control::Parameterization::kDiagonal, {}, start);
  // The hand-set gains alone hold it with the static sag ε = g/Kp (see tracking.h); Mp θd = g(θ0)
  // per joint balances gravity, so that this tests the loop rather than the gains. Joints 1, 4 and
  // 6 start at 0, where g is 0 (joint 1) or does not move the flange (the wrist).
  control::MracGains compensated = gains;
  robot::Data data;
  const Vector6 g = robot::Gravity(Akb(), data, start);
  for (int i = 0; i < 6; ++i) {
    if (std::abs(start[i]) > 1e-9) compensated.initial[control::kMp](i, i) = g[i] / start[i];
  }
  const std::vector<Vector3> path = {p0, p0, p0};
  const std::vector<Vector6> waypoints = {start, start, start};
  for (TrackingMode mode : {TrackingMode::kStepwise, TrackingMode::kSmooth}) {
    TrackingOptions options;
    options.mode = mode;
    const TrackingResult result = *TrackPath(Akb(), path, waypoints, compensated, options);
    EXPECT_FALSE(result.diverged);
    EXPECT_LT(result.max_deviation, 1e-9);
    const double duration = mode == TrackingMode::kStepwise ? 2 * 0.5 : 2 * 0.1 + 0.5;
    EXPECT_NEAR(result.samples.back().t, duration, 1e-9);
    EXPECT_EQ(result.samples.size(), static_cast<size_t>(std::lround(duration / 0.01)) + 1);
  }
}

TEST(TrackingTest, BadInputsAreRejected) {
  // Joints 2, 3 and 5 away from 0, so that Mp θd can balance gravity there.
  const Vector6 start(0, -std::numbers::pi / 4, std::numbers::pi, 0, -std::numbers::pi / 4, 0);
  const Vector3 p0 = robot::FlangePose(Akb(), start).p;
  const control::MracGains gains =
      *TrackingGains(Akb(), control::Parameterization::kDiagonal, {}, start);
  const std::vector<Vector3> path = {p0, p0};
  const std::vector<Vector6> waypoints = {start, start};
  EXPECT_FALSE(TrackPath(Akb(), path, {start}, gains, {}).ok());
  EXPECT_FALSE(TrackPath(Akb(), {p0}, {start}, gains, {}).ok());
  TrackingOptions options;
  options.dt = 0.1;
  absl::StatusOr<TrackingResult> bad = TrackPath(Akb(), path, waypoints, gains, options);
  EXPECT_TRUE(absl::StartsWith(bad.status().message(), "dt_s:")) << bad.status();
  options = {};
  options.hold = 0;
  EXPECT_FALSE(TrackPath(Akb(), path, waypoints, gains, options).ok());
  EXPECT_FALSE(TrackingGains(Akb(), control::Parameterization::kDiagonal, {1, 2}, start).ok());
}

TEST(TrackingTest, PolylineDistance) {
  const std::vector<Vector3> path = {Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(1, 1, 0)};
  EXPECT_DOUBLE_EQ(PolylineDistance(path, Vector3(0.5, 0.3, 0)), 0.3);
  EXPECT_DOUBLE_EQ(PolylineDistance(path, Vector3(1.2, 0.5, 0)), 0.2);
  EXPECT_DOUBLE_EQ(PolylineDistance(path, Vector3(-3, 4, 0)), 5);
}

}  // namespace
}  // namespace pumatune::path
