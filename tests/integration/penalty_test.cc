// Bad input (issue 4): gains that make the closed loop diverge are scored with the penalty
// 1e6 · (2 − t_stop/T) (SPEC 4), in [1e6, 2e6], and the job still succeeds.
#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "tests/integration/cluster.h"
#include "tests/integration/job_specs.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

using PenaltyTest = ClusterTest;

TEST_F(PenaltyTest, DivergingGainsScoreThePenalty) {
  // Strongly negative velocity gains on every joint, with a slow adaptation of Kv: positive
  // feedback that grows at |Kv|/M ≈ 5000 1/s, whatever the rest. (With fast adaptation, β up to
  // 1e9, Kv(t) turns positive within milliseconds and the true closed loop is stable: only
  // fixed-step RK4 at 1 ms, unstable at that rate, called all of those diverged.)
  v1::JobSpec spec = MracJob(/*seed=*/4, /*generations=*/2, /*islands=*/1, /*population=*/10);
  for (int joint = 1; joint <= 6; ++joint) {
    v1::GeneBound& bound = *spec.mutable_mrac()->add_bounds();
    bound.set_name(absl::StrCat("Kv", joint));
    bound.set_lo(-2000);
    bound.set_hi(-1000);
  }
  v1::GeneBound& beta = *spec.mutable_mrac()->add_bounds();
  beta.set_name("beta");
  beta.set_lo(1);
  beta.set_hi(10);
  beta.set_log_scale(true);
  ASSERT_OK(StartCoordinator());
  ASSERT_OK(StartWorker().status());
  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(spec));
  ASSERT_OK_AND_ASSIGN(const v1::Job end, client.WaitForEnd(job.id(), kJobTimeout));
  EXPECT_EQ(end.state(), v1::JOB_STATE_SUCCEEDED) << end.reason();

  for (uint32_t generation : {0u, 2u}) {
    ASSERT_OK_AND_ASSIGN(const v1::GetIndividualsResponse individuals,
                         client.GetIndividuals(job.id(), generation));
    ASSERT_EQ(individuals.individuals_size(), 10);
    for (const v1::Individual& individual : individuals.individuals()) {
      EXPECT_GE(individual.fitness(), 1e6) << individual.ShortDebugString();
      EXPECT_LE(individual.fitness(), 2e6) << individual.ShortDebugString();
    }
  }
}

}  // namespace
}  // namespace pumatune::integration
