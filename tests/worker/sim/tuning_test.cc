// The tuning fitness: the weighted sum over scenarios, problem validation naming the field, and
// the diagnostics layout.
#include "worker/sim/tuning.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "worker/robot/dynamics.h"

namespace pumatune::sim {
namespace {

// A scenario cut to 1 s, to keep the tests quick.
Scenario Short(const std::string& name, ActuatorMode mode) {
  Scenario scenario = *BuiltinScenario(name);
  scenario.duration = 1.0;
  scenario.actuators.mode = mode;
  return scenario;
}

class TuningTest : public ::testing::Test {
 protected:
  TuningTest() {
    problem_.scenarios = {{Short("step", ActuatorMode::kUnlimited), 2.0},
                          {Short("sinusoid", ActuatorMode::kTable4), 0.5}};
    const control::ReferenceModel ref;
    gains_ = control::HandTunedGains(robot::Crba(model_, data_, robot::Qz()), ref.zeta, ref.omega);
    gains_.rate = {50, 100, 150, 200, 250};  // adaptation on
    genome_ = control::GenomeFromGains(gains_);
  }

  void ExpectRejected(const TuningProblem& problem, const std::string& field) {
    const absl::Status status = ValidateTuningProblem(problem);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << field;
    EXPECT_NE(status.message().find(field + ":"), absl::string_view::npos) << status;
  }

  robot::Model model_ = *robot::MakeModel(robot::kPuma560Akb);
  robot::Data data_;
  TuningProblem problem_;
  control::MracGains gains_;
  std::vector<double> genome_;
};

TEST_F(TuningTest, JIsTheWeightedSumOfTheSeparateSimulations) {
  ASSERT_TRUE(ValidateTuningProblem(problem_).ok());
  const double J_step = Simulate(model_, problem_.scenarios[0].scenario, gains_)->J;
  const double J_sin = Simulate(model_, problem_.scenarios[1].scenario, gains_)->J;
  const TuningEvaluation evaluation = *Evaluate(problem_, model_, genome_);
  EXPECT_DOUBLE_EQ(evaluation.J, 2.0 * J_step + 0.5 * J_sin);
  EXPECT_EQ(evaluation.diagnostics[0], J_step);
  EXPECT_EQ(evaluation.diagnostics[kDiagnosticsPerScenario], J_sin);
  EXPECT_GT(evaluation.wall_time, 0.0);
}

TEST_F(TuningTest, DiagnosticsFollowTheDocumentedLayout) {
  const std::vector<std::string> names = DiagnosticNames(problem_);
  const TuningEvaluation evaluation = *Evaluate(problem_, model_, genome_);
  ASSERT_EQ(names.size(), 2u * kDiagnosticsPerScenario);
  ASSERT_EQ(evaluation.diagnostics.size(), names.size());
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());

  const SimResult sin = *Simulate(model_, problem_.scenarios[1].scenario, gains_);
  const int base = kDiagnosticsPerScenario;
  EXPECT_EQ(names[base + 0], "sinusoid[1].J");
  EXPECT_EQ(names[base + 1], "sinusoid[1].diverged");
  EXPECT_EQ(names[base + 2], "sinusoid[1].stiff");
  EXPECT_EQ(names[base + 3], "sinusoid[1].t_stop");
  EXPECT_EQ(evaluation.diagnostics[base + 3], sin.diagnostics.t_stop);
  EXPECT_EQ(names[base + 4], "sinusoid[1].steps_accepted");
  EXPECT_EQ(evaluation.diagnostics[base + 4], sin.diagnostics.solver.steps_accepted);
  EXPECT_EQ(names[base + 5], "sinusoid[1].steps_rejected");
  EXPECT_EQ(evaluation.diagnostics[base + 5], sin.diagnostics.solver.steps_rejected);
  EXPECT_EQ(names[base + 6], "sinusoid[1].min_step");
  EXPECT_EQ(evaluation.diagnostics[base + 6], sin.diagnostics.solver.min_step);
  // Per-joint fields follow, six joints each: rms_error, max_error, settling_time, overshoot,
  // max_tau, saturation_fraction.
  const int max_tau3 = base + kScenarioFields + 4 * robot::kDof + 2;
  EXPECT_EQ(names[max_tau3], "sinusoid[1].max_tau3");
  EXPECT_EQ(evaluation.diagnostics[max_tau3], sin.diagnostics.max_tau[2]);
  const int saturation6 = base + kScenarioFields + 5 * robot::kDof + 5;
  EXPECT_EQ(names[saturation6], "sinusoid[1].saturation_fraction6");
  EXPECT_EQ(evaluation.diagnostics[saturation6], sin.diagnostics.saturation_fraction[5]);
  EXPECT_EQ(names[kScenarioFields], "step[0].rms_error1");
}

TEST_F(TuningTest, SameScenarioNameTwiceGivesDistinctDiagnosticNames) {
  problem_.scenarios[1].scenario.name = "step";
  const std::vector<std::string> names = DiagnosticNames(problem_);
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
}

TEST_F(TuningTest, BadFieldsAreRejectedByName) {
  TuningProblem p = problem_;
  p.model = "puma600";
  ExpectRejected(p, "model");

  p = problem_;
  p.scenarios.clear();
  ExpectRejected(p, "scenarios");

  for (double weight : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity()}) {
    p = problem_;
    p.scenarios[1].weight = weight;
    ExpectRejected(p, "scenarios[1].weight");
  }

  p = problem_;
  p.scenarios[0].scenario.dt = 0;
  ExpectRejected(p, "scenarios[0].scenario.dt");

  p = problem_;
  p.options.reference.omega[2] = 0;
  ExpectRejected(p, "options.reference.omega");
}

TEST_F(TuningTest, GenomeOfTheWrongSizeIsRejected) {
  genome_.pop_back();
  const absl::StatusOr<TuningEvaluation> evaluation = Evaluate(problem_, model_, genome_);
  EXPECT_EQ(evaluation.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(evaluation.status().message().find("genome"), absl::string_view::npos);
}

}  // namespace
}  // namespace pumatune::sim
