// Every reply fits the client's receive limit (issue 15): a job whose history outgrows one reply
// (CMA-ES islands in 100 dimensions store a 100 x 100 covariance per island and generation, about
// 5 MB in all) is paged by GetGenerations, and the CLI follows the pages.
#include <gtest/gtest.h>

#include "nlohmann/json.hpp"
#include "tests/integration/cluster.h"
#include "tests/integration/job_specs.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

constexpr size_t kMaxReplyBytes = 3 << 20;  // server/jobs/queries/job_queries.h

using ReplySizeTest = ClusterTest;

TEST_F(ReplySizeTest, AHistoryLargerThanOneReplyIsPagedAndTheCliFollowsThePages) {
  v1::JobSpec spec = BenchmarkJob(9, 30, 2, 12);
  spec.mutable_benchmark()->set_dimension(100);
  spec.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_CMAES);
  spec.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_CMAES);
  ASSERT_OK(StartCoordinator({}));
  ASSERT_OK(StartWorker("", 2).status());
  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(spec));
  ASSERT_OK_AND_ASSIGN(const v1::Job end, client.WaitForEnd(job.id(), kJobTimeout));
  ASSERT_EQ(end.state(), v1::JOB_STATE_SUCCEEDED) << end.reason();

  ASSERT_OK_AND_ASSIGN(const v1::GetGenerationsResponse first,
                       client.GetGenerationsPage(job.id(), 0));
  ASSERT_TRUE(first.has_next_generation()) << first.generations_size() << " generations in one";
  EXPECT_LE(first.ByteSizeLong(), kMaxReplyBytes);
  EXPECT_EQ(first.next_generation(), static_cast<uint32_t>(first.generations_size()));

  ASSERT_OK_AND_ASSIGN(const v1::GetGenerationsResponse all, client.GetGenerations(job.id()));
  ASSERT_EQ(all.generations_size(), static_cast<int>(end.generation()) + 1);
  for (int g = 0; g < all.generations_size(); ++g) {
    EXPECT_EQ(all.generations(g).generation(), static_cast<uint32_t>(g));
  }
  EXPECT_GT(all.ByteSizeLong(), kMaxReplyBytes) << "the job is too small to test paging";

  ASSERT_OK_AND_ASSIGN(const CliRun history,
                       RunCli({"history", std::to_string(job.id()), "--json"}));
  ASSERT_EQ(history.exit_code, 0) << history.err;
  const nlohmann::json rows = nlohmann::json::parse(history.out)["rows"];
  EXPECT_EQ(rows.size(), 2u * all.generations_size());
  EXPECT_EQ(rows.back()["generation"], end.generation());
  ASSERT_OK_AND_ASSIGN(const CliRun show, RunCli({"show", std::to_string(job.id())}));
  EXPECT_EQ(show.exit_code, 0) << show.err;
}

}  // namespace
}  // namespace pumatune::integration
