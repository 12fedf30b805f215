// Determinism (issue 4): a job's result does not depend on how many workers evaluate it.
#include <gtest/gtest.h>

#include "tests/integration/cluster.h"
#include "tests/integration/job_result.h"
#include "tests/integration/job_specs.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

using DeterminismTest = ClusterTest;

TEST_F(DeterminismTest, OneWorkerAndThreeWorkersGiveTheSameBits) {
  const v1::JobSpec spec = MracJob(/*seed=*/11, /*generations=*/6, /*islands=*/2,
                                   /*population=*/20);
  ASSERT_OK_AND_ASSIGN(const JobResult one, RunUndisturbed(spec, 1, "one-worker.db"));
  ASSERT_OK_AND_ASSIGN(const JobResult three, RunUndisturbed(spec, 3, "three-workers.db"));
  EXPECT_EQ(one.job.state(), v1::JOB_STATE_SUCCEEDED) << one.job.reason();
  EXPECT_EQ(one.generations.generations_size(), 7);
  EXPECT_EQ(one.last_individuals.individuals_size(), 40);
  ExpectSameResult(one, three);
}

}  // namespace
}  // namespace pumatune::integration
