// The Dormand–Prince 5(4) solver and fixed-step RK4: against an analytic solution, their orders
// of convergence, agreement with each other on the closed loop, the stiffness guard, and the
// continuity of J across saturation edges and the disturbance window.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/data/tuned_gains.h"
#include "worker/robot/dynamics.h"
#include "worker/robot/puma560.h"
#include "worker/sim/dopri5.h"
#include "worker/sim/simulator.h"

namespace pumatune::sim {
namespace {

// The reference model alone (eq. 17): ẍ + 2ζω ẋ + ω² x = ω² θ, θ = 1, from rest at 0, as a
// 2-state ODE, and its analytic solution for ζ < 1.
constexpr double kZeta = 0.95, kOmega = 10.0;

void SecondOrder(double, const State& x, State& xdot) {
  xdot.resize(2);
  xdot[0] = x[1];
  xdot[1] = kOmega * kOmega * (1.0 - x[0]) - 2 * kZeta * kOmega * x[1];
}

double Analytic(double t) {
  const double wd = kOmega * std::sqrt(1 - kZeta * kZeta);
  return 1 - std::exp(-kZeta * kOmega * t) *
                 (std::cos(wd * t) + kZeta * kOmega / wd * std::sin(wd * t));
}

State Start() { return State::Zero(2); }

// Integrates to T with error control; returns x(T) and counts the steps.
State IntegrateAdaptive(double T, double rtol, double atol, long& steps) {
  Dopri5 solver;
  StepController controller;
  State x = Start(), xdot(2), w1(2), w2(2);
  SecondOrder(0, x, xdot);
  solver.Reset(0, x, xdot);
  const State a = State::Constant(2, atol);
  double h = InitialStep(SecondOrder, 0, x, xdot, a, rtol, T, w1, w2);
  steps = 0;
  while (solver.t() < T) {
    const double step = std::min(h, T - solver.t());
    const double err = solver.Trial(SecondOrder, step, a, rtol);
    h = controller.Next(step, err, err <= 1);
    if (err <= 1) {
      solver.Accept();
      ++steps;
    }
  }
  return solver.x();
}

// Integrates to T with n fixed steps of the 5th-order solution.
double IntegrateFixed(double T, int n) {
  Dopri5 solver;
  State x = Start(), xdot(2);
  SecondOrder(0, x, xdot);
  solver.Reset(0, x, xdot);
  const State a = State::Constant(2, 1.0);
  for (int k = 0; k < n; ++k) {
    solver.Trial(SecondOrder, T / n, a, 1.0);
    solver.Accept();
  }
  return solver.x()[0];
}

TEST(Dopri5Test, MatchesTheAnalyticSecondOrderResponseAtTightTolerance) {
  long steps = 0;
  for (double T : {0.1, 0.5, 1.0, 3.0}) {
    const State x = IntegrateAdaptive(T, 1e-12, 1e-14, steps);
    EXPECT_NEAR(x[0], Analytic(T), 1e-9) << "T = " << T;
  }
  // Looser tolerances cost fewer steps and stay near their tolerance.
  long loose = 0;
  const State x = IntegrateAdaptive(3.0, 1e-6, 1e-8, loose);
  EXPECT_LT(loose, steps);
  EXPECT_NEAR(x[0], Analytic(3.0), 1e-5);
}

TEST(Dopri5Test, DenseOutputIsFourthOrderInsideAStep) {
  Dopri5 solver;
  State x = Start(), xdot(2), out(2);
  SecondOrder(0, x, xdot);
  solver.Reset(0, x, xdot);
  const State a = State::Constant(2, 1.0);
  double worst[2] = {0, 0};
  for (int r = 0; r < 2; ++r) {
    const double h = r == 0 ? 0.02 : 0.01;
    Dopri5 s;
    s.Reset(0, x, xdot);
    s.Trial(SecondOrder, h, a, 1.0);
    s.Accept();
    for (int k = 0; k <= 10; ++k) {
      s.DenseAt(h * k / 10, out);
      worst[r] = std::max(worst[r], std::abs(out[0] - Analytic(h * k / 10)));
    }
  }
  // The local error of a 4th-order interpolant is O(h⁵): halving h divides it by about 32.
  const double order = std::log2(worst[0] / worst[1]);
  EXPECT_GT(order, 4.5) << worst[0] << " " << worst[1];
}

TEST(Dopri5Test, FixedStepConvergesWithOrderFive) {
  const double T = 1.0;
  const double e1 = std::abs(IntegrateFixed(T, 40) - Analytic(T));
  const double e2 = std::abs(IntegrateFixed(T, 80) - Analytic(T));
  const double e3 = std::abs(IntegrateFixed(T, 160) - Analytic(T));
  const double order12 = std::log2(e1 / e2), order23 = std::log2(e2 / e3);
  EXPECT_NEAR(order12, 5.0, 0.3) << e1 << " " << e2;
  EXPECT_NEAR(order23, 5.0, 0.3) << e2 << " " << e3;
}

class ClosedLoopSolverTest : public ::testing::Test {
 protected:
  control::MracGains HandTuned() {
    const control::ReferenceModel ref;
    return control::HandTunedGains(robot::Crba(model_, data_, robot::Qz()), ref.zeta, ref.omega);
  }
  double J(Scenario scenario, const control::MracGains& gains, SolverKind kind, double dt,
           double rtol = kDefaultRtol, double atol = kDefaultAtol) {
    scenario.solver.kind = kind;
    scenario.dt = dt;
    scenario.solver.rtol = rtol;
    scenario.solver.atol = atol;
    return Simulate(model_, scenario, gains)->J;
  }
  robot::Model model_ = *robot::MakeModel(robot::kPuma560Akb);
  robot::Data data_;
};

TEST_F(ClosedLoopSolverTest, Rk4ConvergesWithOrderFourOnTheClosedLoop) {
  // Without friction: its tanh(qd / 0.02 rad/s) turns within a fraction of a millisecond as a
  // joint reverses, so that RK4's error at these steps is not yet in its asymptotic regime
  // (observed orders 1.6–4.6 with friction on).
  robot::Features features;
  features.friction = false;
  model_ = *robot::MakeModel(robot::kPuma560Akb, features);
  const Scenario step = *BuiltinScenario("step");
  const control::MracGains gains = HandTuned();
  const double reference = J(step, gains, SolverKind::kDopri5, 1e-3, 1e-13, 1e-15);
  std::vector<double> errors;
  for (double dt : {1e-2, 5e-3, 2.5e-3}) {
    errors.push_back(std::abs(J(step, gains, SolverKind::kRk4, dt) - reference));
  }
  EXPECT_NEAR(std::log2(errors[0] / errors[1]), 4.0, 0.2) << errors[0] << " " << errors[1];
  EXPECT_NEAR(std::log2(errors[1] / errors[2]), 4.0, 0.2) << errors[1] << " " << errors[2];
}

TEST_F(ClosedLoopSolverTest, Dopri5ErrorFollowsItsTolerance) {
  const Scenario step = *BuiltinScenario("step");
  const control::MracGains gains = HandTuned();
  const double reference = J(step, gains, SolverKind::kDopri5, 1e-3, 1e-12, 1e-14);
  double previous = 1;
  for (double rtol : {1e-4, 1e-6, 1e-8}) {
    const double error =
        std::abs(J(step, gains, SolverKind::kDopri5, 1e-3, rtol, rtol / 100) - reference) /
        reference;
    EXPECT_LT(error, 10 * rtol) << "rtol " << rtol;
    EXPECT_LT(error, previous);
    previous = error;
  }
}

TEST_F(ClosedLoopSolverTest, HandSetGainsAgreeWithRk4AtTenMicroseconds) {
  const Scenario step = *BuiltinScenario("step");
  const control::MracGains gains = HandTuned();
  const double dopri5 = J(step, gains, SolverKind::kDopri5, 1e-3);
  const double rk4 = J(step, gains, SolverKind::kRk4, 1e-5);
  EXPECT_LT(std::abs(dopri5 - rk4) / rk4, 1e-6) << dopri5 << " vs " << rk4;
}

TEST_F(ClosedLoopSolverTest, TunedGainsAgreeWithRk4AtTwentyMicroseconds) {
  // The Table 4 best of seed 1 (Kp5 = 3000, Kv5 = 600): beyond RK4's stability at 1 ms.
  Scenario step = *BuiltinScenario("step");
  step.actuators.mode = ActuatorMode::kTable4;
  const control::MracGains table4 = *testdata::TunedGains("paper_seed1_table4");
  const double dopri5 = J(step, table4, SolverKind::kDopri5, 1e-3);
  const double rk4 = J(step, table4, SolverKind::kRk4, 2e-5);
  EXPECT_LT(std::abs(dopri5 - rk4) / rk4, 1e-3) << dopri5 << " vs " << rk4;

  // The paper preset's unlimited best, on the step and the sinusoid.
  const control::MracGains paper = *testdata::TunedGains("paper_seed1_unlimited");
  for (const char* name : {"step", "sinusoid"}) {
    const Scenario s = *BuiltinScenario(name);
    const double a = J(s, paper, SolverKind::kDopri5, 1e-3);
    const double b = J(s, paper, SolverKind::kRk4, 2e-5);
    EXPECT_LT(std::abs(a - b) / b, 1e-3) << name << ": " << a << " vs " << b;
  }
}

TEST_F(ClosedLoopSolverTest, StiffGainsGetTheirTrueJOrThePenaltyNeverABetterOne) {
  // Kv at its bound (600 N·m·s/rad) on the wrist joints: Kv/M up to 3300 1/s, beyond RK4's
  // stability at 1 ms; with fast adaptation of Kv the loop stiffens as it runs.
  const Scenario step = *BuiltinScenario("step");
  for (double beta : {0.0, 1e6, 1e8}) {
    control::MracGains gains = HandTuned();
    for (int i = 3; i < 6; ++i) gains.initial[control::kKv](i, i) = 600;
    gains.rate[control::kKv] = beta;
    const SimResult dopri5 = *Simulate(model_, step, gains);
    const double rk4_fine = J(step, gains, SolverKind::kRk4, 2e-5);
    if (dopri5.diagnostics.stiff) {
      EXPECT_GE(dopri5.J, 1e6);
    } else {
      EXPECT_FALSE(dopri5.diagnostics.diverged);
      EXPECT_LT(std::abs(dopri5.J - rk4_fine) / rk4_fine, 1e-3)
          << "beta " << beta << ": " << dopri5.J << " vs " << rk4_fine;
    }
    EXPECT_GE(dopri5.J, rk4_fine * (1 - 1e-3)) << "beta " << beta;
  }
  // RK4 at 1 ms cannot hold the first one: it diverges.
  control::MracGains gains = HandTuned();
  for (int i = 3; i < 6; ++i) gains.initial[control::kKv](i, i) = 600;
  EXPECT_GE(J(step, gains, SolverKind::kRk4, 1e-3), 1e6);
}

TEST_F(ClosedLoopSolverTest, AStepSizeCollapseStopsAsStiffWithThePenalty) {
  control::MracGains gains = HandTuned();
  gains.initial[control::kKv](5, 5) = 1e7;  // Kv6/M66 ≈ 5e7 1/s: steps of ~70 ns
  const SimResult result = *Simulate(model_, *BuiltinScenario("step"), gains);
  ASSERT_TRUE(result.diagnostics.stiff);
  EXPECT_FALSE(result.diagnostics.diverged);
  EXPECT_LT(result.diagnostics.t_stop, 5.0);
  EXPECT_DOUBLE_EQ(result.J, 1e6 * (2.0 - result.diagnostics.t_stop / 5.0));
  EXPECT_LE(result.diagnostics.solver.steps_accepted + result.diagnostics.solver.steps_rejected,
            static_cast<long>(kMaxStepsPerSecond * 5.0));
}

// J over Kp1 through the value where joint 1's torque first reaches Table 4's limit: the
// second differences of a smooth curve, no jump.
TEST_F(ClosedLoopSolverTest, JIsContinuousInTheGainsAcrossASaturationEdge) {
  for (const char* name : {"step", "disturbance"}) {
    Scenario scenario = *BuiltinScenario(name);
    scenario.actuators.mode = ActuatorMode::kTable4;
    control::MracGains gains = HandTuned();
    gains.rate = {1e3, 1e2, 0, 0, 0};
    // τ1(0) = Kp1 · 0.8 rad reaches τmax1 = 97.6 N·m at Kp1 = 122 N·m/rad.
    std::vector<double> J_of_Kp;
    long edges = 0;
    for (int k = 0; k <= 40; ++k) {
      gains.initial[control::kKp](0, 0) = 112 + 0.5 * k;
      const SimResult r = *Simulate(model_, scenario, gains);
      ASSERT_FALSE(r.diagnostics.diverged || r.diagnostics.stiff);
      J_of_Kp.push_back(r.J);
      edges += r.diagnostics.solver.saturation_edges;
    }
    EXPECT_GT(edges, 0) << name;
    double worst = 0, scale = 0;
    for (size_t k = 1; k + 1 < J_of_Kp.size(); ++k) {
      worst = std::max(worst, std::abs(J_of_Kp[k + 1] - 2 * J_of_Kp[k] + J_of_Kp[k - 1]));
      scale = std::max(scale, std::abs(J_of_Kp[k + 1] - J_of_Kp[k - 1]) / 2);
    }
    // A smooth J has second differences ~ h² J''; a jump of the tolerance's size would show as
    // one of ~1e-8 J.
    EXPECT_LT(worst, 0.05 * scale + 1e-7 * J_of_Kp[0]) << name;
  }
}

TEST_F(ClosedLoopSolverTest, TheDisturbanceWindowIsABreakPoint) {
  // dopri5 stops at 2.6 s and 2.7 s; RK4 at 10 µs with the window's edges inside its steps has a
  // first-order error there, small at that step.
  const Scenario disturbance = *BuiltinScenario("disturbance");
  const Scenario step = *BuiltinScenario("step");
  const control::MracGains gains = HandTuned();
  const double a = J(disturbance, gains, SolverKind::kDopri5, 1e-3);
  const double b = J(disturbance, gains, SolverKind::kRk4, 1e-5);
  EXPECT_LT(std::abs(a - b) / b, 1e-5) << a << " vs " << b;
  EXPECT_NE(a, J(step, gains, SolverKind::kDopri5, 1e-3));
}

TEST_F(ClosedLoopSolverTest, SamplesComeAtTheSamplePeriodWhateverTheSteps) {
  struct Times : TraceSink {
    void Record(const TraceRow& row) override { t.push_back(row.t); }
    void RecordStep(const SolverStep& s) override { steps += s.accepted; }
    std::vector<double> t;
    long steps = 0;
  } times;
  Scenario step = *BuiltinScenario("step");
  step.dt = 2e-3;
  const SimResult r = *Simulate(model_, step, HandTuned(), {}, &times);
  ASSERT_EQ(times.t.size(), 2501u);
  for (size_t k = 0; k < times.t.size(); ++k) EXPECT_DOUBLE_EQ(times.t[k], std::min(k * 2e-3, 5.0));
  EXPECT_EQ(times.steps, r.diagnostics.solver.steps_accepted);
  EXPECT_LT(times.steps, 2500);  // dopri5 steps far longer than the sample period here
}

TEST_F(ClosedLoopSolverTest, SameInputsGiveBitIdenticalResults) {
  Scenario step = *BuiltinScenario("disturbance");
  step.actuators.mode = ActuatorMode::kTable4;
  const control::MracGains gains = *testdata::TunedGains("paper_seed1_table4");
  const SimResult a = *Simulate(model_, step, gains);
  const SimResult b = *Simulate(model_, step, gains);
  EXPECT_EQ(a.J, b.J);
  EXPECT_EQ(a.diagnostics.solver.steps_accepted, b.diagnostics.solver.steps_accepted);
  EXPECT_EQ(a.diagnostics.max_tau, b.diagnostics.max_tau);
}

TEST(SolverOptionsTest, BadTolerancesAreRejectedByName) {
  Scenario s = *BuiltinScenario("step");
  const auto rejects = [](const Scenario& scenario, const char* field) {
    const absl::Status status = ValidateScenario(scenario);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << field;
    EXPECT_EQ(status.message().find(field), 0u) << status.message();
  };
  for (double rtol : {0.0, -1e-6, 1e-15, 0.5, std::nan("")}) {
    Scenario b = s;
    b.solver.rtol = rtol;
    rejects(b, "scenario.rtol:");
  }
  for (double atol : {0.0, -1.0, 2.0, std::numeric_limits<double>::infinity()}) {
    Scenario b = s;
    b.solver.atol = atol;
    rejects(b, "scenario.atol:");
  }
  for (double max_step : {-1e-3, 5.1, std::nan("")}) {
    Scenario b = s;
    b.solver.max_step = max_step;
    rejects(b, "scenario.max_step:");
  }
  EXPECT_EQ(ParseSolverKind("ode45").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(*ParseSolverKind("rk4"), SolverKind::kRk4);
}

}  // namespace
}  // namespace pumatune::sim
