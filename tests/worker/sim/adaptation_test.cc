// The robust modifications of the adaptation law (worker/control/adaptation.h), each checked on
// the signal it must change: projection keeps the adapted gains in their box where eq. 26 leaves
// it, σ-modification pulls them back toward K(0), anti-windup holds them while a joint
// saturates; all off is eq. 26 bit for bit.
#include "worker/control/adaptation.h"

#include <gtest/gtest.h>

#include <bit>
#include <limits>
#include <vector>

#include "absl/strings/match.h"
#include "tests/data/tuned_gains.h"
#include "worker/robot/puma560.h"
#include "worker/sim/closed_loop.h"
#include "worker/sim/simulator.h"
#include "worker/sim/state.h"

namespace pumatune::sim {
namespace {

// The adapted gain diagonals and torques at every sample.
class GainTrace final : public TraceSink {
 public:
  void Record(const TraceRow& row) override { rows.push_back(row); }
  std::vector<TraceRow> rows;
};

class AdaptationTest : public ::testing::Test {
 protected:
  // The paper preset's best (seed 1, unlimited): eq. 26 drives its Kp(t) negative on the
  // sinusoid (issue "Tuning a control engineer would deploy").
  AdaptationTest() : gains_(*testdata::TunedGains("paper_seed1_unlimited")) {}

  GainTrace Run(const Scenario& scenario, const SimOptions& options, SimResult* result = nullptr) {
    GainTrace trace;
    const absl::StatusOr<SimResult> r = Simulate(model_, scenario, gains_, options, &trace);
    EXPECT_TRUE(r.ok()) << r.status();
    if (result != nullptr && r.ok()) *result = *r;
    return trace;
  }

  static double MinGain(const GainTrace& trace, int k) {
    double lowest = std::numeric_limits<double>::infinity();
    for (const TraceRow& row : trace.rows) {
      lowest = std::min(lowest, row.signals.gain_diag[k].minCoeff());
    }
    return lowest;
  }

  robot::Model model_ = *robot::MakeModel(robot::kPuma560Akb);
  control::MracGains gains_;
};

TEST_F(AdaptationTest, AllOffIsEquationTwentySixBitForBit) {
  const Scenario sinusoid = *BuiltinScenario("sinusoid");
  SimOptions options;
  SimResult a, b;
  Run(sinusoid, options, &a);
  options.adaptation.lo[control::kKp] = 0;  // a box without `project` changes nothing
  Run(sinusoid, options, &b);
  EXPECT_EQ(std::bit_cast<uint64_t>(a.J), std::bit_cast<uint64_t>(b.J));
}

TEST_F(AdaptationTest, ProjectionKeepsKpAndKvInTheirBox) {
  const Scenario sinusoid = *BuiltinScenario("sinusoid");
  SimOptions options;
  const GainTrace free = Run(sinusoid, options);
  ASSERT_LT(MinGain(free, control::kKp), -1.0) << "eq. 26 no longer drives Kp negative here";
  options.adaptation.project = true;
  options.adaptation.lo[control::kKp] = 0;
  options.adaptation.lo[control::kKv] = 0;
  SimResult projected_result;
  const GainTrace projected = Run(sinusoid, options, &projected_result);
  EXPECT_GE(MinGain(projected, control::kKp), 0.0);
  EXPECT_GE(MinGain(projected, control::kKv), 0.0);
  EXPECT_FALSE(projected_result.diagnostics.diverged);
  // The upper bound holds too.
  options.adaptation.hi[control::kKp] = 100;
  double highest = 0;
  for (const TraceRow& row : Run(sinusoid, options).rows) {
    highest = std::max(highest, row.signals.gain_diag[control::kKp].maxCoeff());
  }
  EXPECT_LE(highest, 100.0);
}

TEST_F(AdaptationTest, SigmaModificationBoundsTheDrift) {
  // Over 20 s of sinusoid, leakage keeps Kp(t) near Kp(0); without it the drift grows.
  Scenario sinusoid = *BuiltinScenario("sinusoid");
  sinusoid.duration = 20;
  SimOptions options;
  const auto drift = [&](const GainTrace& trace) {
    double worst = 0;
    for (const TraceRow& row : trace.rows) {
      worst = std::max(
          worst, (row.signals.gain_diag[control::kKp] - gains_.initial[control::kKp].diagonal())
                     .cwiseAbs()
                     .maxCoeff());
    }
    return worst;
  };
  const double free = drift(Run(sinusoid, options));
  options.adaptation.sigma = 10.0;
  const double leaky = drift(Run(sinusoid, options));
  EXPECT_LT(leaky, 0.5 * free) << "free " << free << ", leaky " << leaky;
}

TEST_F(AdaptationTest, AntiWindupScalesASaturatedJointsAdaptationByTheDeliveredFraction) {
  // At t = 0 of the step the tuned gains ask several times Table 4's torque of every joint but
  // the fourth; the gain integrals' derivatives of a saturated joint i are those of eq. 26 times
  // τ_i / τ_cmd,i, those of the others unchanged.
  Scenario step = *BuiltinScenario("step");
  step.actuators.mode = ActuatorMode::kTable4;
  SimOptions free_options, windup_options;
  windup_options.adaptation.freeze_on_saturation = true;
  ClosedLoop free(model_, step, gains_, free_options);
  ClosedLoop windup(model_, step, gains_, windup_options);
  State x = free.Initial();
  x.segment<robot::kDof>(kQd).setConstant(0.1);  // r ≠ 0
  State xdot_free, xdot_windup;
  Signals s;
  free.Derivative(0.0, x, xdot_free, &s);
  windup.Derivative(0.0, x, xdot_windup, nullptr);
  int saturated = 0;
  for (int i = 0; i < robot::kDof; ++i) {
    const double factor = s.tau[i] / s.tau_cmd[i];
    if (factor < 1) ++saturated;
    for (int k = 0; k < control::kGainCount; ++k) {
      const int at = kGainIntegrals + k * robot::kDof + i;
      EXPECT_NEAR(xdot_windup[at], factor * xdot_free[at], 1e-12 * std::abs(xdot_free[at]))
          << "gain " << k << " joint " << i + 1;
    }
  }
  EXPECT_GE(saturated, 4);
  // The rest of the state's derivative is the same.
  EXPECT_EQ(xdot_windup.head<kGainIntegrals>(), xdot_free.head<kGainIntegrals>());
}

TEST_F(AdaptationTest, AntiWindupRunsThroughSaturationAndCurbsTheGainDrift) {
  Scenario step = *BuiltinScenario("step");
  step.actuators.mode = ActuatorMode::kTable4;
  SimOptions options;
  SimResult free_result, windup_result;
  const GainTrace free = Run(step, options, &free_result);
  options.adaptation.freeze_on_saturation = true;
  const GainTrace windup = Run(step, options, &windup_result);
  EXPECT_FALSE(windup_result.diagnostics.stiff || windup_result.diagnostics.diverged)
      << "stopped at " << windup_result.diagnostics.t_stop << " s";
  ASSERT_GT(free_result.diagnostics.saturation_fraction.maxCoeff(), 0.05);
  const auto kp_span = [](const GainTrace& trace) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const TraceRow& row : trace.rows) {
      lo = std::min(lo, row.signals.gain_diag[control::kKp].minCoeff());
      hi = std::max(hi, row.signals.gain_diag[control::kKp].maxCoeff());
    }
    return hi - lo;
  };
  EXPECT_LT(kp_span(windup), kp_span(free));
}

TEST(AdaptationOptions, BadOptionsAreRejectedByName) {
  control::AdaptationOptions options;
  EXPECT_TRUE(control::ValidateAdaptationOptions(options).ok());
  for (double sigma : {-1.0, 1e4, std::numeric_limits<double>::quiet_NaN()}) {
    options.sigma = sigma;
    const absl::Status status = control::ValidateAdaptationOptions(options);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
    EXPECT_TRUE(absl::StartsWith(status.message(), "sigma:")) << status;
  }
  options.sigma = 0;
  options.lo[control::kKv] = 5;
  options.hi[control::kKv] = 1;
  const absl::Status status = control::ValidateAdaptationOptions(options);
  EXPECT_TRUE(absl::StartsWith(status.message(), "lo[Kv]:")) << status;
  EXPECT_EQ(control::AdaptationName({}), "eq. 26");
}

}  // namespace
}  // namespace pumatune::sim
