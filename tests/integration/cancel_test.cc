// Cancellation (issue 4): dispatching stops within one generation and the job ends CANCELLED.
#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "tests/integration/cluster.h"
#include "tests/integration/database.h"
#include "tests/integration/job_specs.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

using CancelTest = ClusterTest;

TEST_F(CancelTest, ACancelledJobStopsWithinOneGeneration) {
  ASSERT_OK(StartCoordinator());
  ASSERT_OK(StartWorker().status());
  ASSERT_OK(StartWorker().status());
  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job job,
                       client.Submit(MracJob(/*seed=*/9, /*generations=*/500, /*islands=*/1,
                                             /*population=*/20)));
  ASSERT_OK(client.WaitForGeneration(job.id(), 2, kJobTimeout).status());
  // Its generation was committed before the cancel took effect, or after it.
  ASSERT_OK_AND_ASSIGN(const v1::Job cancelled, client.Cancel(job.id()));
  ASSERT_OK_AND_ASSIGN(const v1::Job end, client.WaitForEnd(job.id(), kJobTimeout));
  EXPECT_EQ(end.state(), v1::JOB_STATE_CANCELLED) << end.reason();
  EXPECT_LE(end.generation(), cancelled.generation() + 1);

  ASSERT_OK_AND_ASSIGN(const Database db, Database::OpenReadOnly(db_path()));
  const std::string id = absl::StrCat(job.id());
  EXPECT_LE(*db.QueryInt("SELECT MAX(generation) FROM generations WHERE job_id = " + id),
            cancelled.generation() + 1);
  EXPECT_EQ(*db.QueryInt("SELECT COUNT(*) FROM jobs WHERE state = 'CANCELLED' AND id = " + id), 1);
  // Nothing is left waiting for a worker.
  EXPECT_EQ(*db.QueryInt("SELECT COUNT(*) FROM evaluation_attempts WHERE outcome = 'PENDING' AND "
                         "job_id = " +
                         id),
            0);
}

}  // namespace
}  // namespace pumatune::integration
