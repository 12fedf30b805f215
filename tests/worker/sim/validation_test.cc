// The validation set (worker/sim/validation.h): its runs, each row against a direct simulation of
// the same case, the 20 s sinusoid's growth and the disturbance's recovery against second methods
// computed here from traces.
#include "worker/sim/validation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "tests/data/tuned_gains.h"
#include "worker/robot/dynamics.h"
#include "worker/robot/puma560.h"
#include "worker/sim/trace.h"

namespace pumatune::sim {
namespace {

class Samples final : public TraceSink {
 public:
  void Record(const TraceRow& row) override { rows.push_back(row); }
  std::vector<TraceRow> rows;
};

class ValidationTest : public ::testing::Test {
 protected:
  robot::Model model_ = *robot::MakeModel(robot::kPuma560Akb);
  control::MracGains gains_ = *testdata::TunedGains("paper_seed1_unlimited");
};

TEST(ValidationSet, HasTheIssuesRuns) {
  const std::vector<ValidationCase> set = ValidationSet();
  ASSERT_EQ(set.size(), 3u * 2 * 3 * 2 + 2);
  std::set<std::tuple<std::string, ActuatorMode, double, double, double>> distinct;
  for (const ValidationCase& c : set) {
    distinct.insert(
        {c.scenario, c.actuators, c.variant.payload_kg, c.variant.friction_scale, c.duration});
    EXPECT_TRUE(robot::ValidatePlantVariant(c.variant).ok());
  }
  EXPECT_EQ(distinct.size(), set.size());
  EXPECT_EQ(set.back().scenario, "sinusoid");
  EXPECT_EQ(set.back().duration, 20.0);
  EXPECT_EQ(set[0].variant.friction_scale, 0.8);
  EXPECT_EQ(set[5].variant.payload_kg, 2.5);
}

TEST_F(ValidationTest, EachRowIsItsCaseSimulatedDirectly) {
  const absl::StatusOr<std::vector<ValidationRow>> rows = Validate(model_, gains_, {});
  ASSERT_TRUE(rows.ok()) << rows.status();
  ASSERT_EQ(rows->size(), ValidationSet().size());
  for (size_t n : {size_t{7}, size_t{17}, size_t{29}}) {
    const ValidationRow& row = (*rows)[n];
    Scenario scenario = *BuiltinScenario(row.run.scenario);
    scenario.actuators.mode = row.run.actuators;
    const robot::Model plant = robot::ApplyVariant(model_, row.run.variant);
    Samples samples;
    const SimResult direct = *Simulate(plant, scenario, gains_, {}, &samples);
    EXPECT_EQ(row.J, direct.J) << n;
    Vector6 sum = Vector6::Zero(), max = Vector6::Zero();
    for (const TraceRow& r : samples.rows) {
      const Vector6 e = r.signals.desired.theta - r.q;
      sum += e.cwiseAbs2();
      max = max.cwiseMax(e.cwiseAbs());
    }
    EXPECT_TRUE(row.rms_error.isApprox((sum / samples.rows.size()).cwiseSqrt(), 1e-12)) << n;
    EXPECT_EQ(row.max_error, max) << n;
    EXPECT_EQ(row.peak_torque, direct.diagnostics.max_tau.cwiseQuotient(model_.tau_max())) << n;
  }
  // The paper's best asks far more than Table 4's torque (issue "Tuning a control engineer
  // would deploy": tau(0) up to 42 tau_max).
  EXPECT_GT(rows->front().peak_torque.maxCoeff(), 10.0);
}

TEST_F(ValidationTest, OneThreadAndThreeGiveTheSameRows) {
  const std::vector<ValidationRow> one = *Validate(model_, gains_, {}, 1);
  const std::vector<ValidationRow> three = *Validate(model_, gains_, {}, 3);
  ASSERT_EQ(one.size(), three.size());
  for (size_t n = 0; n < one.size(); ++n) {
    EXPECT_EQ(one[n].run.scenario, three[n].run.scenario) << n;
    EXPECT_EQ(one[n].run.variant.payload_kg, three[n].run.variant.payload_kg) << n;
    EXPECT_EQ(one[n].J, three[n].J) << n;
    EXPECT_EQ(one[n].rms_error, three[n].rms_error) << n;
    EXPECT_EQ(one[n].max_error, three[n].max_error) << n;
    EXPECT_EQ(one[n].peak_torque, three[n].peak_torque) << n;
    EXPECT_EQ(one[n].growth, three[n].growth) << n;
    EXPECT_EQ(one[n].recovery, three[n].recovery) << n;
  }
}

TEST_F(ValidationTest, TheLongSinusoidsGrowthIsTheRatioOfItsWindowRms) {
  const std::vector<ValidationRow> rows = *Validate(model_, gains_, {});
  const ValidationRow& row = rows[rows.size() - 2];  // 20 s, unlimited
  ASSERT_EQ(row.run.duration, 20.0);
  Scenario scenario = *BuiltinScenario("sinusoid");
  scenario.duration = 20;
  Samples samples;
  ASSERT_TRUE(Simulate(model_, scenario, gains_, {}, &samples).ok());
  double early = 0, late = 0;
  int n_early = 0, n_late = 0;
  for (const TraceRow& r : samples.rows) {
    const double e2 = (r.signals.desired.theta - r.q).squaredNorm();
    if (r.t < 5) {
      early += e2;
      ++n_early;
    } else if (r.t >= 15) {
      late += e2;
      ++n_late;
    }
  }
  EXPECT_NEAR(row.growth, std::sqrt(late / n_late) / std::sqrt(early / n_early), 1e-12);
  // The issue's finding: eq. 26's drift makes this best's error grow.
  EXPECT_GT(row.growth, 1.2);
  for (size_t n = 0; n + 2 < rows.size(); ++n) EXPECT_EQ(rows[n].growth, 0.0);
}

TEST_F(ValidationTest, RecoveryIsWhenTheDisturbedArmRejoinsTheUndisturbedOne) {
  // Hand-set gains without adaptation: a soft loop the 10 kg load visibly pushes.
  const control::ReferenceModel reference;
  robot::Data data;
  const control::MracGains gains = control::HandTunedGains(robot::Crba(model_, data, robot::Qz()),
                                                           reference.zeta, reference.omega);
  const std::vector<ValidationRow> rows = *Validate(model_, gains, {});
  Scenario step = *BuiltinScenario("step"), disturbance = *BuiltinScenario("disturbance");
  Samples a, b;
  ASSERT_TRUE(Simulate(model_, step, gains, {}, &a).ok());
  ASSERT_TRUE(Simulate(model_, disturbance, gains, {}, &b).ok());
  ASSERT_EQ(a.rows.size(), b.rows.size());
  const Vector6 band = (0.02 * (StepTarget() - step.q0).cwiseAbs()).cwiseMax(1e-3);
  double last = 2.6;
  for (size_t k = 0; k < a.rows.size(); ++k) {
    if (b.rows[k].t >= 2.6 &&
        ((b.rows[k].q - a.rows[k].q).cwiseAbs().array() > band.array()).any()) {
      last = b.rows[k].t;
    }
  }
  ASSERT_GT(last, 2.6) << "the disturbance no longer moves the arm out of the band";
  // The set has no nominal-friction run: its payload-free unlimited runs (friction × 0.8 and
  // × 1.2) recover within 0.1 s of the nominal plant's, computed here.
  bool checked = false;
  for (const ValidationRow& row : rows) {
    EXPECT_GE(row.recovery, 0.0);
    if (row.run.scenario != "disturbance") {
      EXPECT_EQ(row.recovery, 0.0);
      continue;
    }
    EXPECT_GT(row.recovery, 0.0);
    if (row.run.actuators == ActuatorMode::kUnlimited && row.run.variant.payload_kg == 0) {
      EXPECT_NEAR(row.recovery, last - 2.6, 0.1) << "friction x" << row.run.variant.friction_scale;
      checked = true;
    }
  }
  EXPECT_TRUE(checked);
}

}  // namespace
}  // namespace pumatune::sim
