// The MRAC closed loop: convergence with hand-set gains, integration accuracy, divergence,
// determinism, saturation and the parameterizations.
#include <gtest/gtest.h>

#include "worker/robot/dynamics.h"
#include "worker/robot/puma560.h"
#include "worker/sim/simulator.h"

namespace pumatune::sim {
namespace {

using control::MracGains;
using control::Parameterization;

class ClosedLoopTest : public ::testing::Test {
 protected:
  MracGains HandTuned() {
    const control::ReferenceModel ref;
    return control::HandTunedGains(robot::Crba(model_, data_, robot::Qz()), ref.zeta, ref.omega);
  }
  robot::Model model_ = *robot::MakeModel(robot::kPuma560Akb);
  robot::Data data_;
};

TEST_F(ClosedLoopTest, HandSetGainsBringTheStepErrorBelowATenthRadianBy2s) {
  const Scenario scenario = *BuiltinScenario("step");
  Simulator simulator(model_, scenario, HandTuned());
  double worst_after_2s = 0;
  while (simulator.Step()) {
    if (simulator.time() >= 2.0) {
      const Vector6 q = simulator.state().segment<6>(kQ);
      worst_after_2s = std::max(worst_after_2s, (StepTarget() - q).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst_after_2s, 0.1);
  EXPECT_GT(worst_after_2s, 0.0);
}

TEST_F(ClosedLoopTest, HalvingRk4sDtChangesJByLessThanOnePpm) {
  Scenario scenario = *BuiltinScenario("step");
  scenario.solver.kind = SolverKind::kRk4;
  const MracGains gains = HandTuned();
  const double J1 = Simulate(model_, scenario, gains)->J;
  scenario.dt /= 2;
  const double J2 = Simulate(model_, scenario, gains)->J;
  EXPECT_LT(std::abs(J1 - J2) / J2, 1e-6) << J1 << " vs " << J2;
}

TEST_F(ClosedLoopTest, DivergingGenomeScoresThePenalty) {
  MracGains gains = HandTuned();
  gains.initial[control::kKv] *= -5.0;  // negative damping
  const SimResult result = *Simulate(model_, *BuiltinScenario("step"), gains);
  ASSERT_TRUE(result.diagnostics.diverged);
  EXPECT_LT(result.diagnostics.t_stop, 5.0);
  EXPECT_DOUBLE_EQ(result.J, 1e6 * (2.0 - result.diagnostics.t_stop / 5.0));
  EXPECT_TRUE(std::isfinite(result.J));
}

TEST_F(ClosedLoopTest, NonFiniteGainsAreInvalidArgument) {
  MracGains gains = HandTuned();
  gains.rate[control::kMv] = std::nan("");
  const auto result = Simulate(model_, *BuiltinScenario("step"), gains);
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.status().message().find("delta"), absl::string_view::npos);
}

TEST_F(ClosedLoopTest, SimulatorOwnsItsInputs) {
  double J_owned = 0;
  {
    // Built from temporaries that are gone before it runs.
    Simulator simulator(model_, *BuiltinScenario("step"), HandTuned());
    J_owned = simulator.Run().J;
  }
  EXPECT_EQ(J_owned, Simulate(model_, *BuiltinScenario("step"), HandTuned())->J);
}

TEST_F(ClosedLoopTest, SameGenomeGivesBitIdenticalJ) {
  std::vector<double> genome = control::GenomeFromGains(HandTuned());
  for (int k = 30; k < 35; ++k) genome[k] = 50.0 * (k - 29);  // adaptation on
  const MracGains gains = *control::GainsFromGenome(Parameterization::kDiagonal, genome);
  const Scenario scenario = *BuiltinScenario("sinusoid");
  const double J1 = Simulate(model_, scenario, gains)->J;
  Simulate(model_, *BuiltinScenario("disturbance"), HandTuned()).IgnoreError();
  const double J2 = Simulate(model_, scenario, gains)->J;
  EXPECT_EQ(J1, J2);
}

TEST_F(ClosedLoopTest, Table4SaturatesAndUnlimitedDoesNot) {
  Scenario scenario = *BuiltinScenario("step");
  const SimResult unlimited = *Simulate(model_, scenario, HandTuned());
  EXPECT_EQ(unlimited.diagnostics.saturation_fraction.maxCoeff(), 0.0);
  EXPECT_GT(unlimited.diagnostics.max_tau[0], model_.tau_max()[0]);
  scenario.actuators.mode = ActuatorMode::kTable4;
  const SimResult table4 = *Simulate(model_, scenario, HandTuned());
  EXPECT_GT(table4.diagnostics.saturation_fraction[0], 0.0);
  EXPECT_GT(table4.J, unlimited.J);
}

TEST_F(ClosedLoopTest, DisturbanceAddsTrackingError) {
  const SimResult step = *Simulate(model_, *BuiltinScenario("step"), HandTuned());
  const SimResult disturbed = *Simulate(model_, *BuiltinScenario("disturbance"), HandTuned());
  EXPECT_GT(disturbed.J, step.J);
}

TEST_F(ClosedLoopTest, FullParameterizationWithDiagonalGainsAndNoAdaptationMatchesDiagonal) {
  MracGains diagonal = HandTuned();
  MracGains full = diagonal;
  full.parameterization = Parameterization::kFull;
  const Scenario scenario = *BuiltinScenario("sinusoid");
  EXPECT_NEAR(Simulate(model_, scenario, full)->J, Simulate(model_, scenario, diagonal)->J, 1e-12);
  // With adaptation on, the full law also adapts the couplings, so the runs differ.
  full.rate = diagonal.rate = {100, 10, 10, 1, 1};
  EXPECT_NE(Simulate(model_, scenario, full)->J, Simulate(model_, scenario, diagonal)->J);
}

TEST_F(ClosedLoopTest, AdaptationRaisesKpWhenTheArmLags) {
  MracGains gains = HandTuned();
  gains.rate[control::kKp] = 1e4;
  struct LastGains : TraceSink {
    void Record(const TraceRow& row) override { Kp = row.signals.gain_diag[control::kKp]; }
    Vector6 Kp;
  } last;
  ASSERT_TRUE(Simulate(model_, *BuiltinScenario("step"), gains, {}, &last).ok());
  EXPECT_GT(last.Kp[1], gains.initial[control::kKp](1, 1));
}

TEST_F(ClosedLoopTest, CustomSplineScenarioTracksLikeTheSinusoidItSamples) {
  const Scenario sinusoid = *BuiltinScenario("sinusoid");
  std::vector<double> t;
  std::vector<Vector6> theta;
  for (int k = 0; k <= 100; ++k) {
    t.push_back(0.05 * k);
    theta.push_back(sinusoid.trajectory->At(t.back()).theta);
  }
  auto spline = std::make_shared<SplineTrajectory>(*SplineTrajectory::Create(t, theta));
  const Scenario custom = CustomScenario(spline, 5.0);
  const double J_custom = Simulate(model_, custom, HandTuned())->J;
  const double J_sinusoid = Simulate(model_, sinusoid, HandTuned())->J;
  EXPECT_NEAR(J_custom, J_sinusoid, 0.05 * J_sinusoid);
}

TEST(Spline, InterpolatesKnotsWithContinuousDerivatives) {
  std::vector<double> t = {0, 1, 2.5, 3};
  std::vector<Vector6> theta = {Vector6::Zero(), Vector6::Constant(1), Vector6::Constant(-1),
                                Vector6::Constant(2)};
  const SplineTrajectory s = *SplineTrajectory::Create(t, theta);
  for (size_t k = 0; k < t.size(); ++k) EXPECT_NEAR(s.At(t[k] + 1e-12).theta[0], theta[k][0], 1e-9);
  constexpr double h = 1e-7;
  const double slope = (s.At(1 + h).theta[0] - s.At(1 - h).theta[0]) / (2 * h);
  EXPECT_NEAR(s.At(1 + h).theta_d[0], slope, 1e-5);
  EXPECT_NEAR(s.At(1 + h).theta_dd[0], s.At(1 - h).theta_dd[0], 1e-5);
  EXPECT_FALSE(SplineTrajectory::Create({0, 0}, {Vector6::Zero(), Vector6::Zero()}).ok());
  EXPECT_FALSE(SplineTrajectory::Create({0}, {Vector6::Zero()}).ok());
}

TEST(Scenario, RejectsBadFields) {
  Scenario s = *BuiltinScenario("step");
  s.dt = 0;
  EXPECT_NE(ValidateScenario(s).message().find("scenario.dt"), absl::string_view::npos);
  s = *BuiltinScenario("step");
  s.duration = 1e3;
  EXPECT_NE(ValidateScenario(s).message().find("scenario.duration"), absl::string_view::npos);
  s = *BuiltinScenario("step");
  s.q0[2] = std::nan("");
  EXPECT_NE(ValidateScenario(s).message().find("scenario.q0"), absl::string_view::npos);
  EXPECT_FALSE(BuiltinScenario("square").ok());
  EXPECT_FALSE(ParseActuatorMode("huge").ok());
}

}  // namespace
}  // namespace pumatune::sim
