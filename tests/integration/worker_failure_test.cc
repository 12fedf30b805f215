// Determinism (issue 4): workers killed with SIGKILL mid-generation, and a worker that hangs while
// keeping its connection, change nothing in the result.
#include <gtest/gtest.h>
#include <signal.h>

#include "tests/integration/cluster.h"
#include "tests/integration/database.h"
#include "tests/integration/job_result.h"
#include "tests/integration/job_specs.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

using WorkerFailureTest = ClusterTest;

TEST_F(WorkerFailureTest, KillingAWorkerDuringGenerations2And5And9ChangesNothing) {
  const v1::JobSpec spec = MracJob(/*seed=*/5, /*generations=*/10, /*islands=*/2,
                                   /*population=*/20);
  ASSERT_OK_AND_ASSIGN(const JobResult undisturbed, RunUndisturbed(spec, 2, "undisturbed.db"));

  ASSERT_OK(StartCoordinator());
  std::vector<Process*> workers(2);
  for (Process*& w : workers) {
    ASSERT_OK_AND_ASSIGN(w, StartWorker());
  }
  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(spec));
  for (uint32_t generation : {2u, 5u, 9u}) {
    // Generation `generation` is being evaluated once the one before is committed.
    ASSERT_OK(client.WaitForGeneration(job.id(), generation - 1, kJobTimeout).status());
    Process*& victim = workers[generation % 2];
    victim->Kill();
    ASSERT_OK_AND_ASSIGN(victim, StartWorker());
  }
  ASSERT_OK(client.WaitForEnd(job.id(), kJobTimeout).status());
  ASSERT_OK_AND_ASSIGN(const JobResult disturbed, FetchResult(client, job.id()));
  ExpectSameResult(undisturbed, disturbed);

  // The kills did cut evaluations short.
  ASSERT_OK_AND_ASSIGN(const Database db, Database::OpenReadOnly(db_path()));
  EXPECT_GT(*db.QueryInt("SELECT COUNT(*) FROM evaluation_attempts WHERE outcome = 'DISCONNECTED'"),
            0);
}

TEST_F(WorkerFailureTest, AHungWorkersCandidatesGoElsewhereAfterTheDeadline) {
  const v1::JobSpec spec = MracJob(/*seed=*/7, /*generations=*/6, /*islands=*/2,
                                   /*population=*/20);
  ASSERT_OK_AND_ASSIGN(const JobResult undisturbed, RunUndisturbed(spec, 2, "undisturbed.db"));

  CoordinatorConfig config;
  config.task_deadline = "2s";
  ASSERT_OK(StartCoordinator(config));
  ASSERT_OK_AND_ASSIGN(Process * hung, StartWorker());
  ASSERT_OK(StartWorker().status());
  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(spec));
  ASSERT_OK(client.WaitForGeneration(job.id(), 1, kJobTimeout).status());
  // Stopped, it keeps its connection open but answers nothing.
  hung->Signal(SIGSTOP);
  ASSERT_OK(client.WaitForGeneration(job.id(), 3, kJobTimeout).status());
  // Its answers, when it wakes up, come after their deadlines.
  hung->Signal(SIGCONT);
  ASSERT_OK(client.WaitForEnd(job.id(), kJobTimeout).status());
  ASSERT_OK_AND_ASSIGN(const JobResult result, FetchResult(client, job.id()));
  ExpectSameResult(undisturbed, result);

  ASSERT_OK_AND_ASSIGN(const Database db, Database::OpenReadOnly(db_path()));
  EXPECT_GT(*db.QueryInt("SELECT COUNT(*) FROM evaluation_attempts "
                         "WHERE outcome IN ('DEADLINE', 'LATE')"),
            0);
}

}  // namespace
}  // namespace pumatune::integration
