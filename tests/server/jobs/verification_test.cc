// The verification of a job's best (server/jobs/run/verification.h): its tightened tolerances, and
// a best whose re-simulation needs more steps than the job's budget allows but is not stiff.
#include "server/jobs/run/verification.h"

#include <gtest/gtest.h>

#include "worker/control/gains.h"
#include "worker/robot/puma560.h"
#include "worker/sim/scenario.h"
#include "worker/sim/simulator.h"

namespace pumatune::server {
namespace {

TEST(TightenedTolerances, DividesBothByTheFactorAndTurnsRk4IntoDopri5) {
  v1::MracTuning mrac;
  v1::WeightedScenario& given = *mrac.add_scenarios();
  given.set_name("step");
  given.set_rtol(1e-6);
  given.set_atol(1e-9);
  v1::WeightedScenario& floor = *mrac.add_scenarios();
  floor.set_name("sinusoid");
  floor.set_rtol(1e-13);
  v1::WeightedScenario& rk4 = *mrac.add_scenarios();
  rk4.set_name("disturbance");
  rk4.set_solver(v1::SOLVER_RK4);
  rk4.set_rtol(0.5);  // ignored by RK4, so by its verification too

  const v1::MracTuning tight = TightenedTolerances(mrac);
  ASSERT_EQ(tight.scenarios_size(), 3);
  EXPECT_EQ(tight.scenarios(0).rtol(), 1e-6 / kVerifyToleranceFactor);
  EXPECT_EQ(tight.scenarios(0).atol(), 1e-9 / kVerifyToleranceFactor);
  EXPECT_EQ(tight.scenarios(1).rtol(), sim::kMinRtol);
  EXPECT_EQ(tight.scenarios(1).atol(), sim::kDefaultAtol / kVerifyToleranceFactor);
  EXPECT_EQ(tight.scenarios(2).solver(), v1::SOLVER_DOPRI5);
  EXPECT_EQ(tight.scenarios(2).rtol(), sim::kDefaultRtol / kVerifyToleranceFactor);
  // No scenario is the default step.
  const v1::MracTuning none = TightenedTolerances(v1::MracTuning());
  ASSERT_EQ(none.scenarios_size(), 1);
  EXPECT_EQ(none.scenarios(0).name(), "step");
}

// The best of a 2-generation job of 10 on the first second of the step (seed 7), genes Kp, Kv,
// Mp, Mv, Ma, then the rates: J = 7.0e-5 at the default tolerances; it takes 1.9 times the steps
// at tolerances 100 times tighter.
std::vector<double> Genome() {
  const std::vector<std::vector<double>> rows = {
      {1729.6515549441701, 3000.0, 990.9193945159385, 1070.535258697178, 3000.0, 0.0},
      {49.454082131443386, 344.9569261140944, 0.0, 328.0336874799241, 432.49165565057433, 600.0},
      {-300.0, 117.52873658077547, -300.0, -300.0, 182.20165606639898, -137.61857022834624},
      {100.0, -100.0, 100.0, -77.77092735380253, -100.0, -100.0},
      {18.044866003548307, 20.0, 2.939545292379245, 15.315300242163884, 0.0, 2.765465798554551},
      {1e9, 75606.94934802927, 1e9, 1.0, 1.0},
  };
  std::vector<double> genome;
  for (const std::vector<double>& row : rows) genome.insert(genome.end(), row.begin(), row.end());
  return genome;
}

TEST(VerifyFitness, ABestThatNeedsMoreStepsIsNotStoppedAsStiff) {
  v1::MracTuning mrac;
  v1::WeightedScenario& step = *mrac.add_scenarios();
  step.set_name("step");
  step.set_duration_s(1.0);
  const absl::StatusOr<double> verified = VerifyFitness(mrac, Genome());
  ASSERT_TRUE(verified.ok()) << verified.status();

  // A second method: the simulator at the tightened tolerances, with the job's budget and with
  // the verification's.
  const robot::Model model = *robot::MakeModel(robot::kPuma560Akb);
  const control::MracGains gains =
      *control::GainsFromGenome(control::Parameterization::kDiagonal, Genome());
  sim::Scenario scenario = *sim::BuiltinScenario("step");
  scenario.duration = 1.0;
  const sim::SimResult job = *sim::Simulate(model, scenario, gains);
  ASSERT_FALSE(job.diagnostics.stiff);
  scenario.solver.rtol = sim::kDefaultRtol / kVerifyToleranceFactor;
  scenario.solver.atol = sim::kDefaultAtol / kVerifyToleranceFactor;
  const sim::SimResult budget = *sim::Simulate(model, scenario, gains);
  EXPECT_TRUE(budget.diagnostics.stiff) << "the job's budget no longer runs out: pick a best "
                                           "that needs more steps";
  scenario.solver.max_steps_per_second *= kVerifyStepBudgetFactor;
  const sim::SimResult tight = *sim::Simulate(model, scenario, gains);
  EXPECT_FALSE(tight.diagnostics.stiff);
  EXPECT_EQ(*verified, tight.J);
  EXPECT_NEAR(tight.J, job.J, 1e-3 * job.J);
}

}  // namespace
}  // namespace pumatune::server
