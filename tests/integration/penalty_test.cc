// Bad input (issue 4): gains that make the closed loop diverge are scored with the penalty
// 1e6 · (2 − t_stop/T) (SPEC 4), in [1e6, 2e6], and the job still succeeds.
#include <gtest/gtest.h>

#include "tests/integration/cluster.h"
#include "tests/integration/job_specs.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

using PenaltyTest = ClusterTest;

TEST_F(PenaltyTest, DivergingGainsScoreThePenalty) {
  const v1::JobSpec spec = DivergingMracJob(/*seed=*/4, /*generations=*/2, /*islands=*/1,
                                            /*population=*/10);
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
