// Several clients at once (issue 4): 8 clients submitting and watching 3 jobs each, all at the
// same time, get the results that each job gives when it runs alone.
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "tests/integration/cluster.h"
#include "tests/integration/job_result.h"
#include "tests/integration/job_specs.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

constexpr int kClients = 8;
constexpr int kJobsPerClient = 3;

v1::JobSpec Spec(int client, int job) {
  return BenchmarkJob(/*seed=*/100 + kJobsPerClient * client + job, /*generations=*/20,
                      /*islands=*/2, /*population=*/20);
}

// Submits a client's jobs, then watches each to its end and fetches its result.
std::vector<absl::StatusOr<JobResult>> RunClient(const std::string& address, int c) {
  CoordinatorClient client(address);
  std::vector<absl::StatusOr<v1::Job>> jobs;
  for (int j = 0; j < kJobsPerClient; ++j) jobs.push_back(client.Submit(Spec(c, j)));
  std::vector<absl::StatusOr<JobResult>> results;
  for (const absl::StatusOr<v1::Job>& job : jobs) {
    absl::StatusOr<v1::Job> end = job.ok() ? client.WaitForEnd(job->id(), kJobTimeout) : job;
    results.push_back(end.ok() ? FetchResult(client, end->id()) : end.status());
  }
  return results;
}

using ConcurrencyTest = ClusterTest;

TEST_F(ConcurrencyTest, ConcurrentClientsGetWhatEachJobGivesAlone) {
  // Alone: one job at a time on a coordinator of their own.
  CoordinatorConfig alone_config;
  alone_config.db = "alone.db";
  ASSERT_OK(StartCoordinator(alone_config));
  ASSERT_OK(StartWorker().status());
  ASSERT_OK(StartWorker().status());
  std::vector<std::vector<JobResult>> alone(kClients);
  {
    CoordinatorClient client = Client();
    for (int c = 0; c < kClients; ++c) {
      for (int j = 0; j < kJobsPerClient; ++j) {
        ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(Spec(c, j)));
        ASSERT_OK(client.WaitForEnd(job.id(), kJobTimeout).status());
        ASSERT_OK_AND_ASSIGN(JobResult result, FetchResult(client, job.id()));
        alone[c].push_back(std::move(result));
      }
    }
  }
  KillAll();

  ASSERT_OK(StartCoordinator());
  ASSERT_OK(StartWorker().status());
  ASSERT_OK(StartWorker().status());
  std::vector<std::vector<absl::StatusOr<JobResult>>> together(kClients);
  std::vector<std::thread> threads;
  for (int c = 0; c < kClients; ++c) {
    threads.emplace_back([&, c] { together[c] = RunClient(client_address(), c); });
  }
  for (std::thread& t : threads) t.join();

  for (int c = 0; c < kClients; ++c) {
    for (int j = 0; j < kJobsPerClient; ++j) {
      SCOPED_TRACE(testing::Message() << "client " << c << ", job " << j);
      ASSERT_OK(together[c][j].status());
      EXPECT_EQ(together[c][j]->job.state(), v1::JOB_STATE_SUCCEEDED);
      ExpectSameResult(alone[c][j], *together[c][j]);
    }
  }
}

}  // namespace
}  // namespace pumatune::integration
