// Determinism (issue 4): a job's result does not depend on how many workers evaluate it.
#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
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

TEST_F(DeterminismTest, AGaAndCmaesArchipelagoGivesTheSameBitsOnOneAndThreeWorkers) {
  const v1::JobSpec spec = MixedMracJob(/*seed=*/12, /*generations=*/6);
  ASSERT_OK_AND_ASSIGN(const JobResult one, RunUndisturbed(spec, 1, "one-worker.db"));
  ASSERT_OK_AND_ASSIGN(const JobResult three, RunUndisturbed(spec, 3, "three-workers.db"));
  EXPECT_EQ(one.job.state(), v1::JOB_STATE_SUCCEEDED) << one.job.reason();
  // The CMA-ES island: 14 samples and its best so far; its distribution is stored.
  EXPECT_EQ(one.last_individuals.individuals_size(), 20 + 15);
  ASSERT_EQ(one.generations.generations_size(), 7);
  EXPECT_TRUE(one.generations.generations(6).islands(0).algorithm_state().empty());
  EXPECT_FALSE(one.generations.generations(6).islands(1).algorithm_state().empty());
  ExpectSameResult(one, three);
}

// Four islands, GA and CMA-ES, migrating every 2 generations: their batches are out at once
// (engine.h's dataflow), and finish in whatever order the workers answer.
TEST_F(DeterminismTest, AFourIslandArchipelagoGivesTheSameBitsOnOneThreeAndEightWorkers) {
  v1::JobSpec spec = MracJob(/*seed=*/13, /*generations=*/5, /*islands=*/4, /*population=*/10);
  spec.set_name("mrac-4-islands");
  for (v1::IslandAlgorithm algorithm : {v1::ISLAND_ALGORITHM_GA, v1::ISLAND_ALGORITHM_CMAES,
                                        v1::ISLAND_ALGORITHM_GA, v1::ISLAND_ALGORITHM_CMAES}) {
    spec.mutable_ga()->add_algorithms(algorithm);
  }
  spec.mutable_ga()->mutable_migration()->set_interval(2);
  ASSERT_OK_AND_ASSIGN(const JobResult one, RunUndisturbed(spec, 1, "one-worker.db"));
  EXPECT_EQ(one.job.state(), v1::JOB_STATE_SUCCEEDED) << one.job.reason();
  ASSERT_EQ(one.generations.generations_size(), 6);
  EXPECT_GT(one.generations.generations(4).migrations_size(), 0);
  for (int workers : {3, 8}) {
    ASSERT_OK_AND_ASSIGN(const JobResult many,
                         RunUndisturbed(spec, workers, absl::StrCat(workers, "-workers.db")));
    ExpectSameResult(one, many);
  }
}

}  // namespace
}  // namespace pumatune::integration
