// `pumatune backup FILE` while a job runs (issue 15): the copy passes its checks, and a
// coordinator started on it resumes the job and ends it bit for bit as an undisturbed run.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <string>

#include "absl/strings/match.h"
#include "tests/integration/cluster.h"
#include "tests/integration/job_result.h"
#include "tests/integration/job_specs.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

using BackupTest = ClusterTest;

TEST_F(BackupTest, ACopyTakenMidJobResumesAndEndsAsTheUndisturbedRun) {
  const v1::JobSpec spec = BenchmarkJob(7, 40, 2, 20);
  ASSERT_OK_AND_ASSIGN(const JobResult undisturbed, RunUndisturbed(spec, 1, "undisturbed.db"));

  ASSERT_OK(StartCoordinator({}));
  ASSERT_OK_AND_ASSIGN(Process* const worker, StartWorker());
  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(spec));
  ASSERT_OK(client.WaitForGeneration(job.id(), 5, kJobTimeout).status());
  // Paused, the worker cannot let the job end before the copy is taken.
  worker->Signal(SIGSTOP);
  const std::string copy = dir() + "/copy.db";
  ASSERT_OK_AND_ASSIGN(const CliRun backup, RunCli({"backup", copy}));
  EXPECT_EQ(backup.exit_code, 0) << backup.err;
  EXPECT_TRUE(absl::StartsWith(backup.out, "backed up 1 job (")) << backup.out;
  EXPECT_TRUE(absl::StrContains(backup.out, "quick_check ok) to " + copy)) << backup.out;
  for (const char* stray : {".partial", ".partial-wal", ".partial-shm", "-wal", "-shm"}) {
    EXPECT_FALSE(std::filesystem::exists(copy + stray)) << copy << stray << " left behind";
  }
  // The fool's second run onto the same file is refused, and the copy kept.
  ASSERT_OK_AND_ASSIGN(const CliRun again, RunCli({"backup", copy}));
  EXPECT_EQ(again.exit_code, 2) << again.err;
  EXPECT_TRUE(absl::StrContains(again.err, "exists")) << again.err;
  worker->Signal(SIGCONT);
  ASSERT_OK_AND_ASSIGN(const v1::Job original, client.WaitForEnd(job.id(), kJobTimeout));
  EXPECT_EQ(original.state(), v1::JOB_STATE_SUCCEEDED) << original.reason();
  KillAll();

  // The copy holds the job as it was, RUNNING; with a worker it resumes and ends as undisturbed.
  CoordinatorConfig config;
  config.db = "copy.db";
  ASSERT_OK(StartCoordinator(config));
  CoordinatorClient restored = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job copied, restored.GetJob(job.id()));
  EXPECT_EQ(copied.state(), v1::JOB_STATE_RUNNING);
  EXPECT_GE(copied.generation(), 5u);
  ASSERT_OK(StartWorker().status());
  ASSERT_OK_AND_ASSIGN(const v1::Job end, restored.WaitForEnd(job.id(), kJobTimeout));
  ASSERT_EQ(end.state(), v1::JOB_STATE_SUCCEEDED) << end.reason();
  ASSERT_OK_AND_ASSIGN(const JobResult result, FetchResult(restored, job.id()));
  ExpectSameResult(undisturbed, result);
}

}  // namespace
}  // namespace pumatune::integration
