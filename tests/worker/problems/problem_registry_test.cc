// The worker's problems: ProblemSpec conversion (defaults, each bad field named), MRAC evaluation
// identical to sim::Evaluate, the benchmark functions, path points as path::EvaluatePoint, genome
// errors in the Result, and forgotten problems.
#include "worker/problems/problem_registry.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "worker/control/gains.h"
#include "worker/path/point_fitness.h"
#include "worker/path/shapes.h"
#include "worker/problems/benchmark.h"
#include "worker/problems/path_point_from_proto.h"
#include "worker/problems/tuning_from_proto.h"
#include "worker/robot/dynamics.h"
#include "worker/robot/kinematics.h"
#include "worker/robot/puma560.h"

namespace pumatune::problems {
namespace {

// Hand-tuned diagonal gains with adaptation on, as in tuning_test.
std::vector<double> HandTunedGenome() {
  const robot::Model model = *robot::MakeModel(robot::kPuma560Akb);
  robot::Data data;
  const control::ReferenceModel ref;
  control::MracGains gains =
      control::HandTunedGains(robot::Crba(model, data, robot::Qz()), ref.zeta, ref.omega);
  gains.rate = {50, 100, 150, 200, 250};
  return control::GenomeFromGains(gains);
}

v1::Task TaskFor(const std::string& problem_id, const std::vector<double>& genome) {
  v1::Task task;
  task.set_task_id(42);
  task.set_attempt(3);
  task.set_problem_id(problem_id);
  task.mutable_genome()->Assign(genome.begin(), genome.end());
  return task;
}

TEST(TuningFromProtoTest, AnEmptySpecTakesTheDocumentedDefaults) {
  const Tuning mrac = *TuningFromProto(v1::MracTuning());
  const sim::TuningProblem& p = mrac.problem;
  EXPECT_EQ(p.model, robot::kPuma560Akb);
  EXPECT_EQ(mrac.model.name(), p.model);
  EXPECT_EQ(p.parameterization, control::Parameterization::kDiagonal);
  EXPECT_EQ(p.options.fitness_reference, sim::FitnessReference::kReferenceModel);
  ASSERT_EQ(p.scenarios.size(), 1u);
  EXPECT_EQ(p.scenarios[0].scenario.name, "step");
  EXPECT_EQ(p.scenarios[0].weight, 1.0);
  EXPECT_EQ(p.scenarios[0].scenario.duration, 5.0);
  EXPECT_EQ(p.scenarios[0].scenario.dt, 1e-3);
  EXPECT_EQ(p.scenarios[0].scenario.actuators.mode, sim::ActuatorMode::kUnlimited);
}

TEST(TuningFromProtoTest, FieldsAreCarriedOver) {
  v1::MracTuning spec;
  spec.set_model("puma560-rtb");
  spec.set_parameterization(v1::PARAMETERIZATION_FULL);
  spec.set_fitness_reference(v1::FITNESS_REFERENCE_DESIRED);
  v1::WeightedScenario* disturbance = spec.add_scenarios();
  disturbance->set_name("disturbance");
  disturbance->set_weight(0.25);
  disturbance->set_duration_s(3);
  disturbance->set_dt_s(2e-3);
  disturbance->set_actuators(v1::ACTUATOR_MODE_PER_JOINT);
  for (double limit : {1, 2, 3, 4, 5, 6}) disturbance->add_tau_limit(limit);
  v1::WeightedScenario* custom = spec.add_scenarios();
  custom->set_name("custom");
  custom->set_actuators(v1::ACTUATOR_MODE_TABLE4);
  for (double t : {0.0, 1.0, 2.0}) {
    v1::TrajectorySample* sample = custom->add_samples();
    sample->set_t(t);
    for (int i = 0; i < 6; ++i) sample->add_theta(0.1 * t + 0.01 * i);
  }

  const Tuning mrac = *TuningFromProto(spec);
  const sim::TuningProblem& p = mrac.problem;
  EXPECT_EQ(p.model, "puma560-rtb");
  EXPECT_EQ(p.parameterization, control::Parameterization::kFull);
  EXPECT_EQ(p.options.fitness_reference, sim::FitnessReference::kDesired);
  ASSERT_EQ(p.scenarios.size(), 2u);
  const sim::Scenario& d = p.scenarios[0].scenario;
  EXPECT_EQ(p.scenarios[0].weight, 0.25);
  EXPECT_EQ(d.duration, 3.0);
  EXPECT_EQ(d.dt, 2e-3);
  EXPECT_EQ(d.actuators.mode, sim::ActuatorMode::kPerJoint);
  EXPECT_EQ(d.actuators.tau_limit, (robot::Vector6() << 1, 2, 3, 4, 5, 6).finished());
  ASSERT_EQ(d.disturbances.size(), 1u);
  EXPECT_EQ(d.disturbances[0].wrench.force.z(), -10.0 * mrac.model.gravity().norm());
  const sim::Scenario& c = p.scenarios[1].scenario;
  EXPECT_EQ(c.name, "custom");
  EXPECT_EQ(c.actuators.mode, sim::ActuatorMode::kTable4);
  EXPECT_EQ(c.duration, 5.0);
  EXPECT_DOUBLE_EQ(c.q0[5], 0.05);
  EXPECT_DOUBLE_EQ(c.trajectory->At(1.0).theta[0], 0.1);
}

// A spec with one bad field, and the field its error must name.
struct BadSpec {
  std::string field;
  v1::ProblemSpec spec;
};

std::vector<BadSpec> BadSpecs() {
  std::vector<BadSpec> cases;
  auto mrac = [&](const std::string& field, auto edit) {
    BadSpec c{field, {}};
    c.spec.mutable_mrac()->add_scenarios()->set_name("step");
    edit(*c.spec.mutable_mrac());
    cases.push_back(c);
  };
  auto scenario = [&](const std::string& field, auto edit) {
    mrac("mrac.scenarios[0]." + field, [&](v1::MracTuning& m) { edit(*m.mutable_scenarios(0)); });
  };
  auto custom = [&](const std::string& field, auto edit) {
    scenario(field, [&](v1::WeightedScenario& s) {
      s.set_name("custom");
      for (double t : {0.0, 1.0}) {
        v1::TrajectorySample* sample = s.add_samples();
        sample->set_t(t);
        for (int i = 0; i < 6; ++i) sample->add_theta(0);
      }
      edit(s);
    });
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  cases.push_back({"problem", {}});
  mrac("mrac.model", [](v1::MracTuning& m) { m.set_model("puma600"); });
  mrac("mrac.parameterization",
       [](v1::MracTuning& m) { m.set_parameterization(static_cast<v1::Parameterization>(9)); });
  mrac("mrac.fitness_reference",
       [](v1::MracTuning& m) { m.set_fitness_reference(static_cast<v1::FitnessReference>(9)); });
  scenario("name", [](v1::WeightedScenario& s) { s.set_name("circle"); });
  scenario("weight", [](v1::WeightedScenario& s) { s.set_weight(0); });
  scenario("weight", [&](v1::WeightedScenario& s) { s.set_weight(nan); });
  scenario("duration_s", [](v1::WeightedScenario& s) { s.set_duration_s(-1); });
  scenario("duration_s", [](v1::WeightedScenario& s) { s.set_duration_s(1e4); });
  scenario("dt_s", [](v1::WeightedScenario& s) { s.set_dt_s(1); });
  scenario("dt_s", [&](v1::WeightedScenario& s) { s.set_dt_s(nan); });
  scenario("actuators",
           [](v1::WeightedScenario& s) { s.set_actuators(static_cast<v1::ActuatorMode>(9)); });
  scenario("tau_limit", [](v1::WeightedScenario& s) {
    s.set_actuators(v1::ACTUATOR_MODE_PER_JOINT);
    s.add_tau_limit(1);
  });
  scenario("tau_limit", [](v1::WeightedScenario& s) {
    s.set_actuators(v1::ACTUATOR_MODE_PER_JOINT);
    for (double limit : {1, 1, 1, 1, 1, 0}) s.add_tau_limit(limit);
  });
  scenario("tau_limit", [](v1::WeightedScenario& s) { s.add_tau_limit(1); });
  scenario("samples", [](v1::WeightedScenario& s) { s.add_samples(); });
  custom("samples", [](v1::WeightedScenario& s) { s.mutable_samples()->RemoveLast(); });
  custom("samples[1].t", [](v1::WeightedScenario& s) { s.mutable_samples(1)->set_t(0); });
  custom("samples[0].t", [](v1::WeightedScenario& s) { s.mutable_samples(0)->set_t(-1); });
  custom("samples[1].theta", [](v1::WeightedScenario& s) { s.mutable_samples(1)->add_theta(0); });
  custom("samples[0].theta",
         [&](v1::WeightedScenario& s) { s.mutable_samples(0)->set_theta(2, nan); });
  BadSpec benchmark{"benchmark.function", {}};
  benchmark.spec.mutable_benchmark()->set_function(static_cast<v1::BenchmarkFunction>(9));
  cases.push_back(benchmark);
  return cases;
}

TEST(ProblemRegistryTest, EachBadFieldIsNamed) {
  for (const BadSpec& c : BadSpecs()) {
    const absl::StatusOr<std::shared_ptr<const Problem>> problem = BuildProblem(c.spec);
    EXPECT_EQ(problem.status().code(), absl::StatusCode::kInvalidArgument) << c.field;
    EXPECT_EQ(problem.status().message().rfind(c.field + ":", 0), 0u)
        << c.field << ": " << problem.status();
  }
}

TEST(ProblemRegistryTest, MracEvaluationIsSimEvaluateBitForBit) {
  v1::ProblemSpec spec;
  spec.set_problem_id("mrac-1");
  v1::WeightedScenario* step = spec.mutable_mrac()->add_scenarios();
  step->set_name("step");
  step->set_weight(2.0);
  step->set_duration_s(0.5);
  step->set_actuators(v1::ACTUATOR_MODE_TABLE4);
  v1::WeightedScenario* sinusoid = spec.mutable_mrac()->add_scenarios();
  sinusoid->set_name("sinusoid");
  sinusoid->set_weight(0.5);
  sinusoid->set_duration_s(0.5);

  sim::TuningProblem expected;
  expected.scenarios = {{*sim::BuiltinScenario("step"), 2.0, {}, {}},
                        {*sim::BuiltinScenario("sinusoid"), 0.5, {}, {}}};
  for (sim::WeightedScenario& ws : expected.scenarios) ws.scenario.duration = 0.5;
  expected.scenarios[0].scenario.actuators.mode = sim::ActuatorMode::kTable4;
  const robot::Model model = *robot::MakeModel(expected.model);
  const std::vector<double> genome = HandTunedGenome();
  const sim::TuningEvaluation direct = *sim::Evaluate(expected, {model}, genome);

  ProblemRegistry registry;
  ASSERT_TRUE(registry.Add(spec).ok());
  const v1::Result result = registry.Evaluate(TaskFor("mrac-1", genome));
  EXPECT_EQ(result.error(), "");
  EXPECT_EQ(result.task_id(), 42u);
  EXPECT_EQ(result.attempt(), 3u);
  EXPECT_EQ(std::bit_cast<uint64_t>(result.fitness()), std::bit_cast<uint64_t>(direct.fitness));
  ASSERT_EQ(result.diagnostics_size(), static_cast<int>(direct.diagnostics.size()));
  for (int i = 0; i < result.diagnostics_size(); ++i) {
    EXPECT_EQ(std::bit_cast<uint64_t>(result.diagnostics(i)),
              std::bit_cast<uint64_t>(direct.diagnostics[i]))
        << i;
  }
  EXPECT_GT(result.wall_time_s(), 0.0);
}

TEST(BenchmarkTest, ValuesAtKnownPoints) {
  EXPECT_EQ(Rastrigin(std::vector<double>(10, 0.0)), 0.0);
  EXPECT_EQ(Sphere(std::vector<double>(10, 0.0)), 0.0);
  // cos(2π·1) = 1: each unit coordinate adds 1; at 0.5, cos(π) = −1 adds 0.25 + 20.
  EXPECT_NEAR(Rastrigin(std::vector<double>{1, -1, 1}), 3.0, 1e-12);
  EXPECT_NEAR(Rastrigin(std::vector<double>{0.5, 0}), 20.25, 1e-12);
  EXPECT_EQ(Sphere(std::vector<double>{1, -2, 3}), 14.0);
}

TEST(ProblemRegistryTest, BenchmarkDefaultsToTenGeneRastrigin) {
  v1::ProblemSpec spec;
  spec.set_problem_id("b");
  spec.mutable_benchmark();
  ProblemRegistry registry;
  ASSERT_TRUE(registry.Add(spec).ok());
  const std::vector<double> x = {0.5, 1, 0, 0, 0, 0, 0, 0, 0, 0};
  const v1::Result result = registry.Evaluate(TaskFor("b", x));
  EXPECT_EQ(result.error(), "");
  EXPECT_EQ(result.fitness(), Rastrigin(x));
  EXPECT_EQ(result.diagnostics_size(), 0);

  spec.mutable_benchmark()->set_function(v1::BENCHMARK_FUNCTION_SPHERE);
  spec.mutable_benchmark()->set_dimension(3);
  ASSERT_TRUE(registry.Add(spec).ok());
  EXPECT_EQ(registry.Evaluate(TaskFor("b", {1, 2, 3})).fitness(), 14.0);
}

TEST(ProblemRegistryTest, ErrorsGoInTheResult) {
  ProblemRegistry registry;
  v1::ProblemSpec mrac;
  mrac.set_problem_id("m");
  mrac.mutable_mrac();
  v1::ProblemSpec sphere;
  sphere.set_problem_id("s");
  sphere.mutable_benchmark()->set_function(v1::BENCHMARK_FUNCTION_SPHERE);
  v1::ProblemSpec bad;
  bad.set_problem_id("bad");
  bad.mutable_mrac()->set_model("puma600");
  ASSERT_TRUE(registry.Add(mrac).ok());
  ASSERT_TRUE(registry.Add(sphere).ok());
  EXPECT_FALSE(registry.Add(bad).ok());

  const v1::Result short_genome = registry.Evaluate(TaskFor("m", {1, 2, 3}));
  EXPECT_NE(short_genome.error().find("35"), std::string::npos) << short_genome.error();
  EXPECT_EQ(short_genome.task_id(), 42u);
  EXPECT_NE(registry.Evaluate(TaskFor("s", {1, 2})).error().find("10 genes"), std::string::npos);
  EXPECT_NE(registry.Evaluate(TaskFor("s", std::vector<double>(10, NAN))).error(), "");
  EXPECT_NE(registry.Evaluate(TaskFor("bad", {})).error().find("mrac.model"), std::string::npos);
  EXPECT_NE(registry.Evaluate(TaskFor("unknown", {})).error().find("problem_id"),
            std::string::npos);
}

// A path point 5 mm beside the flange at the default start, with the default fields.
v1::ProblemSpec PathPointSpec(const std::string& problem_id) {
  const robot::Model model = *robot::MakeModel(robot::kPuma560Akb);
  const robot::Vector6 start = *path::DefaultStart(robot::kPuma560Akb);
  const robot::Vector3 p = robot::FlangePose(model, start).p;
  v1::ProblemSpec spec;
  spec.set_problem_id(problem_id);
  v1::PathPointProblem* point = spec.mutable_path_point();
  point->mutable_target()->set_x(p.x());
  point->mutable_target()->set_y(p.y() - 0.005);
  point->mutable_target()->set_z(p.z());
  for (int i = 0; i < 6; ++i) {
    point->add_previous(start[i]);
    point->add_step_bound(0.05);
  }
  point->set_tolerance_m(1e-3);
  point->set_lambda(1);
  point->set_segment_time_s(0.1);
  return spec;
}

TEST(PathPointProblemTest, AGenomeScoresAsEvaluatePoint) {
  const v1::ProblemSpec spec = PathPointSpec("p");
  const PathPoint point = *PathPointFromProto(spec.path_point());
  EXPECT_EQ(point.model.name(), robot::kPuma560Akb);
  ProblemRegistry registry;
  ASSERT_TRUE(registry.Add(spec).ok());
  const robot::Vector6 theta = point.problem.previous + robot::Vector6::Constant(0.01);
  const std::vector<double> genome(theta.data(), theta.data() + 6);
  const v1::Result result = registry.Evaluate(TaskFor("p", genome));
  ASSERT_EQ(result.error(), "");
  const path::PointEvaluation e = path::EvaluatePoint(point.model, point.problem, theta);
  EXPECT_EQ(result.fitness(), e.fitness);
  ASSERT_EQ(result.diagnostics_size(), path::kPointDiagnostics);
  EXPECT_EQ(result.diagnostics(0), e.position_error);
  EXPECT_EQ(result.diagnostics(1), e.kinetic_energy);
  EXPECT_EQ(result.diagnostics(2), e.max_torque_ratio);
  EXPECT_EQ(result.diagnostics(3), e.max_step_ratio);
  EXPECT_NE(registry.Evaluate(TaskFor("p", {1, 2, 3})).error().find("6 genes"), std::string::npos);
}

TEST(PathPointProblemTest, EachBadFieldIsNamed) {
  struct Case {
    std::string expected;
    std::function<void(v1::PathPointProblem&)> spoil;
  };
  const std::vector<Case> cases = {
      {"path_point.model: unknown 'puma600'", [](auto& p) { p.set_model("puma600"); }},
      {"path_point.target: not finite", [](auto& p) { p.mutable_target()->set_z(NAN); }},
      {"path_point.previous: needs 6 values (rad), got 5",
       [](auto& p) { p.mutable_previous()->RemoveLast(); }},
      {"path_point.previous: not finite", [](auto& p) { p.set_previous(2, INFINITY); }},
      {"path_point.tolerance_m: must be > 0, got 0", [](auto& p) { p.set_tolerance_m(0); }},
      {"path_point.lambda: must be finite and >= 0, got -1", [](auto& p) { p.set_lambda(-1); }},
      {"path_point.step_bound: needs 6 values (rad), got 0", [](auto& p) { p.clear_step_bound(); }},
      {"path_point.step_bound[3]: must be finite and > 0, got 0",
       [](auto& p) { p.set_step_bound(3, 0); }},
      {"path_point.segment_time_s: must be finite and > 0, got -0.1",
       [](auto& p) { p.set_segment_time_s(-0.1); }},
  };
  for (const Case& c : cases) {
    v1::ProblemSpec spec = PathPointSpec("bad");
    c.spoil(*spec.mutable_path_point());
    absl::StatusOr<PathPoint> point = PathPointFromProto(spec.path_point());
    ASSERT_FALSE(point.ok()) << c.expected;
    EXPECT_EQ(point.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_TRUE(absl::StartsWith(point.status().message(), c.expected)) << point.status();
    ProblemRegistry registry;
    EXPECT_FALSE(registry.Add(spec).ok());
    EXPECT_NE(registry.Evaluate(TaskFor("bad", std::vector<double>(6, 0))).error().find(c.expected),
              std::string::npos);
  }
}

TEST(ProblemRegistryTest, AForgottenProblemIsUnknown) {
  ProblemRegistry registry;
  ASSERT_TRUE(registry.Add(PathPointSpec("p1")).ok());
  ASSERT_TRUE(registry.Add(PathPointSpec("p2")).ok());
  const std::vector<double> genome(6, 0.0);
  registry.Forget("p1");
  registry.Forget("never added");
  EXPECT_NE(registry.Evaluate(TaskFor("p1", genome)).error().find("has no ProblemSpec"),
            std::string::npos);
  EXPECT_EQ(registry.Evaluate(TaskFor("p2", genome)).error(), "");
  ASSERT_TRUE(registry.Add(PathPointSpec("p1")).ok());
  EXPECT_EQ(registry.Evaluate(TaskFor("p1", genome)).error(), "");
}

}  // namespace
}  // namespace pumatune::problems
