// The tuning fitness: the weighted sum over scenarios, objective terms, requirements and the
// feasibility rule, plant variants and their aggregation, problem validation naming the field,
// and the diagnostics layout.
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
    problem_.scenarios = {{Short("step", ActuatorMode::kUnlimited), 2.0, {}, {}},
                          {Short("sinusoid", ActuatorMode::kTable4), 0.5, {}, {}}};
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
  std::vector<robot::Model> plants_ = {model_};
  control::MracGains gains_;
  std::vector<double> genome_;
};

TEST_F(TuningTest, JIsTheWeightedSumOfTheSeparateSimulations) {
  ASSERT_TRUE(ValidateTuningProblem(problem_).ok());
  const double J_step = Simulate(model_, problem_.scenarios[0].scenario, gains_)->J;
  const double J_sin = Simulate(model_, problem_.scenarios[1].scenario, gains_)->J;
  const TuningEvaluation evaluation = *Evaluate(problem_, plants_, genome_);
  EXPECT_DOUBLE_EQ(evaluation.fitness, 2.0 * J_step + 0.5 * J_sin);
  EXPECT_EQ(evaluation.diagnostics[0], J_step);
  EXPECT_EQ(evaluation.diagnostics[kDiagnosticsPerRun], J_sin);
  EXPECT_GT(evaluation.wall_time, 0.0);
}

TEST_F(TuningTest, DiagnosticsFollowTheDocumentedLayout) {
  const std::vector<std::string> names = DiagnosticNames(problem_);
  const TuningEvaluation evaluation = *Evaluate(problem_, plants_, genome_);
  ASSERT_EQ(names.size(), 2u * kDiagnosticsPerRun + 2);
  ASSERT_EQ(evaluation.diagnostics.size(), names.size());
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());

  const SimResult sin = *Simulate(model_, problem_.scenarios[1].scenario, gains_);
  const int base = kDiagnosticsPerRun;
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
  EXPECT_EQ(names[base + 7], "sinusoid[1].effort");
  EXPECT_EQ(evaluation.diagnostics[base + 7], sin.diagnostics.effort);
  EXPECT_EQ(names[base + 8], "sinusoid[1].torque_rate");
  EXPECT_EQ(evaluation.diagnostics[base + 8], sin.diagnostics.torque_rate);
  EXPECT_EQ(names[base + 9], "sinusoid[1].saturation_time");
  EXPECT_EQ(evaluation.diagnostics[base + 9], sin.diagnostics.saturation_time);
  EXPECT_EQ(names[base + 10], "sinusoid[1].objective");
  EXPECT_EQ(evaluation.diagnostics[base + 10], sin.J);
  // Per-joint fields follow, six joints each: rms_error, max_error, settling_time, overshoot,
  // max_tau, saturation_fraction, final_error.
  const int max_tau3 = base + kScenarioFields + 4 * robot::kDof + 2;
  EXPECT_EQ(names[max_tau3], "sinusoid[1].max_tau3");
  EXPECT_EQ(evaluation.diagnostics[max_tau3], sin.diagnostics.max_tau[2]);
  const int saturation6 = base + kScenarioFields + 5 * robot::kDof + 5;
  EXPECT_EQ(names[saturation6], "sinusoid[1].saturation_fraction6");
  EXPECT_EQ(evaluation.diagnostics[saturation6], sin.diagnostics.saturation_fraction[5]);
  const int final_error1 = base + kScenarioFields + 6 * robot::kDof;
  EXPECT_EQ(names[final_error1], "sinusoid[1].final_error1");
  EXPECT_EQ(evaluation.diagnostics[final_error1], sin.diagnostics.final_error[0]);
  EXPECT_EQ(names[kScenarioFields], "step[0].rms_error1");
  EXPECT_EQ(names[names.size() - 2], "objective");
  EXPECT_EQ(names.back(), "hard_violation");
  EXPECT_EQ(evaluation.diagnostics[names.size() - 2], evaluation.fitness);
  EXPECT_EQ(evaluation.diagnostics.back(), 0.0);
}

TEST_F(TuningTest, TermsAreWeightedIntoTheObjective) {
  problem_.scenarios.resize(1);
  const SimResult step = *Simulate(model_, problem_.scenarios[0].scenario, gains_);
  ASSERT_GT(step.diagnostics.effort, 0.0);
  ASSERT_GT(step.diagnostics.torque_rate, 0.0);
  problem_.scenarios[0].terms = {0.5, 2.0, 1e-3, 7.0};
  const TuningEvaluation evaluation = *Evaluate(problem_, plants_, genome_);
  const Diagnostics& d = step.diagnostics;
  EXPECT_DOUBLE_EQ(evaluation.fitness, 2.0 * (0.5 * step.J + 2.0 * d.effort + 1e-3 * d.torque_rate +
                                              7.0 * d.saturation_time));
}

TEST_F(TuningTest, EffortIsTheIntegralOfTheScaledTorqueSquared) {
  // Second method: the trapezoid rule over the samples every 1 ms of the trace.
  class Torques final : public TraceSink {
   public:
    void Record(const TraceRow& row) override {
      const double f = row.signals.tau.cwiseQuotient(scale).squaredNorm();
      if (!t.empty()) integral += 0.5 * (f + f_prev) * (row.t - t.back());
      t.push_back(row.t);
      f_prev = f;
    }
    Vector6 scale;
    std::vector<double> t;
    double f_prev = 0, integral = 0;
  } torques;
  const Scenario& sin = problem_.scenarios[1].scenario;
  torques.scale = sin.actuators.Scale(model_);
  const SimResult result = *Simulate(model_, sin, gains_, {}, &torques);
  EXPECT_NEAR(result.diagnostics.effort, torques.integral, 1e-4 * torques.integral);
}

TEST_F(TuningTest, HardRequirementsRankEveryFeasibleGenomeFirst) {
  problem_.scenarios.resize(1);
  const SimResult step = *Simulate(model_, problem_.scenarios[0].scenario, gains_);
  const double settling = step.diagnostics.settling_time.maxCoeff();
  ASSERT_GT(settling, 0.0);
  // Met: the fitness is the objective.
  problem_.scenarios[0].requirements = {{RequirementKind::kSettlingTime, 2 * settling}};
  const TuningEvaluation met = *Evaluate(problem_, plants_, genome_);
  EXPECT_DOUBLE_EQ(met.fitness, 2.0 * step.J);
  EXPECT_LT(met.fitness, kInfeasible);
  // Violated: above every feasible fitness, by the violation Σ_i max(0, t_i − b) / b.
  const double bound = settling / 2;
  problem_.scenarios[0].requirements = {{RequirementKind::kSettlingTime, bound}};
  const TuningEvaluation violated = *Evaluate(problem_, plants_, genome_);
  const double H = ((step.diagnostics.settling_time.array() - bound).max(0.0) / bound).sum();
  EXPECT_GE(H, 1.0);  // the slowest joint alone is 1 over
  EXPECT_DOUBLE_EQ(violated.fitness, kInfeasible * (1 + H));
  EXPECT_DOUBLE_EQ(violated.diagnostics.back(), H);
  EXPECT_DOUBLE_EQ(violated.diagnostics[violated.diagnostics.size() - 3], H);
  // A tighter bound violates more and ranks worse.
  problem_.scenarios[0].requirements[0].bound = settling / 4;
  EXPECT_GT(Evaluate(problem_, plants_, genome_)->fitness, violated.fitness);
}

TEST_F(TuningTest, SoftRequirementsAddTheirWeightedViolation) {
  problem_.scenarios.resize(1);
  const SimResult step = *Simulate(model_, problem_.scenarios[0].scenario, gains_);
  const Vector6 peak = step.diagnostics.max_tau.cwiseQuotient(model_.tau_max());
  ASSERT_GT(peak.maxCoeff(), 1.0);  // the hand-set gains ask for more than Table 4 at t = 0
  problem_.scenarios[0].requirements = {{RequirementKind::kPeakTorque, 1.0, false, 0.25}};
  const TuningEvaluation evaluation = *Evaluate(problem_, plants_, genome_);
  const double violation = (peak.array() - 1.0).max(0.0).sum();
  EXPECT_DOUBLE_EQ(evaluation.fitness, 2.0 * (step.J + 0.25 * violation));
  EXPECT_EQ(evaluation.diagnostics.back(), 0.0);
}

TEST_F(TuningTest, DivergedRunsViolateEveryRequirementAndPayNoLessThanThePenalty) {
  problem_.scenarios.resize(1);
  gains_.rate = {0, 0, 0, 0, 0};
  for (int k = 0; k < control::kGainCount; ++k) gains_.initial[k].setZero();
  gains_.initial[control::kKp].diagonal().setConstant(-5e3);  // positive feedback
  genome_ = control::GenomeFromGains(gains_);
  problem_.scenarios[0].terms = {0, 1, 0, 0};  // effort only: stopping early must not pay
  const TuningEvaluation free = *Evaluate(problem_, plants_, genome_);
  const SimResult run = *Simulate(model_, problem_.scenarios[0].scenario, gains_);
  ASSERT_TRUE(run.diagnostics.diverged);
  EXPECT_DOUBLE_EQ(free.fitness, 2.0 * run.J);
  EXPECT_GE(run.J, 1e6);
  problem_.scenarios[0].requirements = {{RequirementKind::kFinalError, 1.0}};
  const TuningEvaluation constrained = *Evaluate(problem_, plants_, genome_);
  EXPECT_DOUBLE_EQ(constrained.diagnostics.back(),
                   kStoppedViolation * (2 - run.diagnostics.t_stop / 1.0));
}

TEST_F(TuningTest, VariantsAggregateByMeanOrWorstCase) {
  problem_.scenarios.resize(1);
  robot::PlantVariant payload;
  payload.payload_kg = 2.5;
  robot::PlantVariant friction;
  friction.friction_scale = 1.2;
  problem_.variants = {payload, friction};
  plants_ = PlantModels(problem_, model_);
  ASSERT_EQ(plants_.size(), 2u);
  const Scenario& step = problem_.scenarios[0].scenario;
  const double J0 = Simulate(robot::ApplyVariant(model_, payload), step, gains_)->J;
  const double J1 = Simulate(robot::ApplyVariant(model_, friction), step, gains_)->J;
  ASSERT_NE(J0, J1);
  EXPECT_DOUBLE_EQ(Evaluate(problem_, plants_, genome_)->fitness, 2.0 * (J0 + J1) / 2);
  problem_.aggregation = Aggregation::kWorst;
  const TuningEvaluation worst = *Evaluate(problem_, plants_, genome_);
  EXPECT_DOUBLE_EQ(worst.fitness, 2.0 * std::max(J0, J1));
  const std::vector<std::string> names = DiagnosticNames(problem_);
  ASSERT_EQ(names.size(), worst.diagnostics.size());
  EXPECT_EQ(names[0], "step[0].v0.J");
  EXPECT_EQ(worst.diagnostics[0], J0);
  EXPECT_EQ(names[kDiagnosticsPerRun], "step[0].v1.J");
  EXPECT_EQ(worst.diagnostics[kDiagnosticsPerRun], J1);
  // The payload's plant is not the nominal's.
  EXPECT_NE(J0, Simulate(model_, step, gains_)->J);
}

TEST_F(TuningTest, PlantCountMustMatchTheVariants) {
  problem_.variants.resize(3);
  const absl::StatusOr<TuningEvaluation> evaluation = Evaluate(problem_, plants_, genome_);
  EXPECT_EQ(evaluation.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(evaluation.status().message().find("plants"), absl::string_view::npos);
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

  p = problem_;
  p.scenarios[1].terms.effort = -1;
  ExpectRejected(p, "scenarios[1].terms.effort");

  p = problem_;
  p.scenarios[1].terms = {0, 0, 0, 0};
  ExpectRejected(p, "scenarios[1].terms.tracking");

  for (double bound : {0.0, -1.0, std::numeric_limits<double>::infinity(),
                       std::numeric_limits<double>::quiet_NaN()}) {
    p = problem_;
    p.scenarios[0].requirements = {{RequirementKind::kOvershoot, 5},
                                   {RequirementKind::kSettlingTime, bound}};
    ExpectRejected(p, "scenarios[0].requirements[1].bound");
  }

  p = problem_;
  p.scenarios[0].requirements = {{RequirementKind::kOvershoot, 5, false, -2}};
  ExpectRejected(p, "scenarios[0].requirements[0].weight");

  p = problem_;
  p.variants.resize(2);
  p.variants[1].payload_kg = 51;
  ExpectRejected(p, "variants[1].payload_kg");

  p = problem_;
  p.variants.resize(9);  // 2 scenarios x 9 variants = 18 runs
  ExpectRejected(p, "variants");

  p = problem_;
  p.options.adaptation.sigma = -0.1;
  ExpectRejected(p, "adaptation.sigma");
}

TEST_F(TuningTest, GenomeOfTheWrongSizeIsRejected) {
  genome_.pop_back();
  const absl::StatusOr<TuningEvaluation> evaluation = Evaluate(problem_, plants_, genome_);
  EXPECT_EQ(evaluation.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(evaluation.status().message().find("genome"), absl::string_view::npos);
}

}  // namespace
}  // namespace pumatune::sim
