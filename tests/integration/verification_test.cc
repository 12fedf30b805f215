// Every finished MRAC job's best is re-simulated at tolerances 100 times tighter (issue "A
// simulation the GA cannot fool"): stored in SQLite, shown by `pumatune show` and `pumatune best
// --json`, and a best whose fitness is an integrator's artefact is marked unverified.
#include "server/jobs/run/verification.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "nlohmann/json.hpp"
#include "tests/data/tuned_gains.h"
#include "tests/integration/cluster.h"
#include "tests/integration/database.h"
#include "tests/integration/job_specs.h"
#include "tests/integration/status_macros.h"
#include "worker/control/gains.h"
#include "worker/robot/puma560.h"
#include "worker/sim/simulator.h"

namespace pumatune::integration {
namespace {

using VerificationTest = ClusterTest;

TEST_F(VerificationTest, ADopri5JobsBestIsVerifiedAndStored) {
  ASSERT_OK(StartCoordinator());
  ASSERT_OK(StartWorker().status());
  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(MracJob(7, 2, 1, 10)));
  ASSERT_OK_AND_ASSIGN(const v1::Job end, client.WaitForEnd(job.id(), kJobTimeout));
  ASSERT_EQ(end.state(), v1::JOB_STATE_SUCCEEDED) << end.reason();
  ASSERT_TRUE(end.has_verification());
  const v1::Verification& v = end.verification();
  EXPECT_EQ(v.fitness(), end.best_fitness());
  EXPECT_TRUE(v.verified()) << v.ShortDebugString();
  EXPECT_LT(v.rel_diff(), 1e-3);
  EXPECT_NE(v.fitness_verify(), v.fitness());  // a genuinely different simulation
  EXPECT_TRUE(absl::StrContains(end.reason(), "; verified: J = ")) << end.reason();

  // The same genome simulated here at rtol 1e-10, atol 1e-12 and the verification's step budget
  // gives the stored fitness_verify.
  ASSERT_OK_AND_ASSIGN(const v1::GetBestResponse best, client.GetBest(job.id()));
  ASSERT_TRUE(best.has_verification());
  EXPECT_EQ(best.verification().fitness_verify(), v.fitness_verify());
  const robot::Model model = *robot::MakeModel(robot::kPuma560Akb);
  const control::MracGains gains =
      *control::GainsFromGenome(control::Parameterization::kDiagonal,
                                std::vector<double>(best.gains().begin(), best.gains().end()));
  sim::Scenario step = *sim::BuiltinScenario("step");
  step.duration = kMracDuration;
  step.solver.rtol = sim::kDefaultRtol / server::kVerifyToleranceFactor;
  step.solver.atol = sim::kDefaultAtol / server::kVerifyToleranceFactor;
  step.solver.max_steps_per_second = sim::kMaxStepsPerSecond * server::kVerifyStepBudgetFactor;
  EXPECT_EQ(sim::Simulate(model, step, gains)->J, v.fitness_verify());

  ASSERT_OK_AND_ASSIGN(const Database db, Database::OpenReadOnly(db_path()));
  ASSERT_OK_AND_ASSIGN(const std::vector<Row> rows,
                       db.Query(absl::StrCat("SELECT fitness, fitness_verify FROM "
                                             "job_verifications WHERE job_id = ",
                                             job.id())));
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(std::get<double>(rows[0][0]), v.fitness());
  EXPECT_EQ(std::get<double>(rows[0][1]), v.fitness_verify());

  ASSERT_OK_AND_ASSIGN(const CliRun show, RunCli({"show", absl::StrCat(job.id())}));
  ASSERT_EQ(show.exit_code, 0) << show.err;
  EXPECT_TRUE(absl::StrContains(show.out, "verified    yes: J = ")) << show.out;
  ASSERT_OK_AND_ASSIGN(const CliRun json, RunCli({"best", absl::StrCat(job.id()), "--json"}));
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json document = nlohmann::json::parse(json.out);
  EXPECT_EQ(document["verification"]["verified"], true);
  EXPECT_EQ(document["verification"]["fitness_verify"].get<double>(), v.fitness_verify());
}

TEST_F(VerificationTest, AnRk4ArtefactIsMarkedUnverified) {
  // The Table 4 best of seed 1 with unlimited actuators: RK4 at 1 ms is unstable for it and
  // scores the divergence penalty; the closed loop itself is stable (J ≈ 1.5e-3).
  v1::JobSpec spec = MracJob(7, 1, 1, 4);
  v1::WeightedScenario& step = *spec.mutable_mrac()->mutable_scenarios(0);
  step.set_solver(v1::SOLVER_RK4);
  const control::MracGains gains = *testdata::TunedGains("paper_seed1_table4");
  const std::vector<double> genome = control::GenomeFromGains(gains);
  const std::vector<control::Gene> genes =
      control::DefaultGenes(control::Parameterization::kDiagonal);
  spec.mutable_mrac()->clear_bounds();
  for (size_t g = 0; g < genes.size(); ++g) {
    v1::GeneBound& b = *spec.mutable_mrac()->add_bounds();
    b.set_name(genes[g].name);
    b.set_lo(genome[g]);
    b.set_hi(genome[g]);
    b.set_log_scale(genes[g].log_scale);
  }
  ASSERT_OK(StartCoordinator());
  ASSERT_OK(StartWorker().status());
  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(spec));
  ASSERT_OK_AND_ASSIGN(const v1::Job end, client.WaitForEnd(job.id(), kJobTimeout));
  ASSERT_EQ(end.state(), v1::JOB_STATE_SUCCEEDED) << end.reason();
  ASSERT_TRUE(end.has_verification());
  EXPECT_GE(end.verification().fitness(), 1e6);
  EXPECT_LT(end.verification().fitness_verify(), 1e-2);
  EXPECT_FALSE(end.verification().verified());
  EXPECT_TRUE(absl::StrContains(end.reason(), "; unverified: J = ")) << end.reason();
  ASSERT_OK_AND_ASSIGN(const CliRun show, RunCli({"show", absl::StrCat(job.id())}));
  EXPECT_TRUE(absl::StrContains(show.out, "NO (unverified)")) << show.out;
}

}  // namespace
}  // namespace pumatune::integration
