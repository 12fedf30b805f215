// The hybrid polish after islands that max evaluations stopped before their generations: the job
// says at which generation the polish started (Job.polish_from), the stored generations hold a
// polish state from there on and not before, and `pumatune show` and `jobs` count the islands'
// generations and the polish's iterations apart.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "tests/integration/cluster.h"
#include "tests/integration/job_specs.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

using PolishJobTest = ClusterTest;

constexpr uint32_t kGenerations = 30;

TEST_F(PolishJobTest, MaxEvaluationsEndsTheIslandsEarlyAndThePolishIsCountedApart) {
  const v1::JobSpec spec = EarlyPolishedBenchmarkJob(41);
  ASSERT_EQ(spec.stopping().generations(), kGenerations);
  ASSERT_OK(StartCoordinator());
  ASSERT_OK(StartWorker().status());
  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job submitted, client.Submit(spec));
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.WaitForEnd(submitted.id(), kJobTimeout));
  ASSERT_EQ(job.state(), v1::JOB_STATE_SUCCEEDED) << job.reason();
  ASSERT_TRUE(job.has_polish_from());

  // The islands' last generation is the one before the first that holds a polish state.
  ASSERT_OK_AND_ASSIGN(const v1::GetGenerationsResponse history,
                       client.GetGenerations(submitted.id()));
  int64_t first_polished = -1;
  for (const v1::GenerationRecord& g : history.generations()) {
    bool polished = false;
    for (const v1::IslandStats& island : g.islands()) polished |= !island.polish_state().empty();
    if (polished && first_polished < 0) first_polished = g.generation();
    EXPECT_EQ(polished, first_polished >= 0) << "generation " << g.generation();
  }
  ASSERT_GT(first_polished, 1);
  EXPECT_EQ(job.polish_from(), first_polished);
  const uint32_t islands = job.polish_from() - 1;
  ASSERT_LT(islands, kGenerations);
  ASSERT_GT(job.generation(), islands);

  const std::string progress =
      absl::StrCat(islands, "/", kGenerations, " + polish ", job.generation() - islands);
  const std::string id = absl::StrCat(submitted.id());
  ASSERT_OK_AND_ASSIGN(const CliRun show, RunCli({"show", id}));
  ASSERT_EQ(show.exit_code, 0) << show.err;
  EXPECT_TRUE(absl::StrContains(show.out, progress)) << progress << " in\n" << show.out;
  ASSERT_OK_AND_ASSIGN(const CliRun jobs, RunCli({"jobs"}));
  ASSERT_EQ(jobs.exit_code, 0) << jobs.err;
  EXPECT_TRUE(absl::StrContains(jobs.out, progress)) << progress << " in\n" << jobs.out;
}

}  // namespace
}  // namespace pumatune::integration
