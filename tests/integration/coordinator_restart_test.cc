// Determinism (issue 4): a coordinator killed with SIGKILL mid-job, or stopped with SIGTERM
// (within 10 s), and restarted on the same database and ports resumes the job from its last
// committed generation, to the same result.
#include <gtest/gtest.h>

#include <functional>

#include "absl/strings/str_cat.h"
#include "tests/integration/cluster.h"
#include "tests/integration/database.h"
#include "tests/integration/free_port.h"
#include "tests/integration/job_result.h"
#include "tests/integration/job_specs.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

class CoordinatorRestartTest : public ClusterTest {
 protected:
  // Runs `spec` on a coordinator that `stop` ends once generation `stop_at` is committed, then on
  // a new one on the same ports and database, and compares the result with an undisturbed run.
  void ExpectResumeAfter(const std::function<absl::Status()>& stop,
                         const v1::JobSpec& spec = MracJob(/*seed=*/21, kGenerations,
                                                           /*islands=*/2, /*population=*/20),
                         uint32_t stop_at = 4) {
    ASSERT_OK_AND_ASSIGN(const JobResult undisturbed, RunUndisturbed(spec, 2, "undisturbed.db"));

    CoordinatorConfig config;
    ASSERT_OK_AND_ASSIGN(config.client_port, FreePort());
    ASSERT_OK_AND_ASSIGN(config.worker_port, FreePort());
    ASSERT_OK(StartCoordinator(config));
    // The workers outlive the coordinator and dial it again.
    ASSERT_OK(StartWorker().status());
    ASSERT_OK(StartWorker().status());
    CoordinatorClient client = Client();
    ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(spec));
    ASSERT_OK_AND_ASSIGN(const JobProgress progress,
                         client.WaitForGeneration(job.id(), stop_at, kJobTimeout));
    ASSERT_OK(stop());
    const int total = undisturbed.generations.generations_size();
    ASSERT_LT(*progress.generation, total - 1) << "the job ended before the stop";

    ASSERT_OK(StartCoordinator(config));
    ASSERT_OK(client.WaitForEnd(job.id(), kJobTimeout).status());
    ASSERT_OK_AND_ASSIGN(const JobResult resumed, FetchResult(client, job.id()));
    ExpectSameResult(undisturbed, resumed);

    // Every generation once, with every island.
    ASSERT_OK_AND_ASSIGN(const Database db, Database::OpenReadOnly(db_path()));
    ASSERT_OK_AND_ASSIGN(
        const std::vector<Row> rows,
        db.Query(absl::StrCat("SELECT generation, COUNT(*) FROM generations WHERE job_id = ",
                              job.id(), " GROUP BY generation ORDER BY generation")));
    ASSERT_EQ(rows.size(), static_cast<size_t>(total));
    for (size_t g = 0; g < rows.size(); ++g) {
      EXPECT_EQ(std::get<int64_t>(rows[g][0]), static_cast<int64_t>(g));
      EXPECT_EQ(std::get<int64_t>(rows[g][1]), 2) << "islands of generation " << g;
    }
  }

  static constexpr uint32_t kGenerations = 8;
};

TEST_F(CoordinatorRestartTest, AKilledCoordinatorResumesTheJobToTheSameResult) {
  ExpectResumeAfter([this] {
    KillCoordinator();
    return absl::OkStatus();
  });
}

TEST_F(CoordinatorRestartTest, ACoordinatorStoppedBySigtermResumesTheJobToTheSameResult) {
  ExpectResumeAfter([this] { return StopCoordinator(); });
}

TEST_F(CoordinatorRestartTest, AKilledCoordinatorResumesACmaesIslandBitForBit) {
  ExpectResumeAfter(
      [this] {
        KillCoordinator();
        return absl::OkStatus();
      },
      MixedMracJob(/*seed=*/22, kGenerations));
}

TEST_F(CoordinatorRestartTest, AKilledCoordinatorResumesTheHybridPolishBitForBit) {
  // The islands stop after generation 8; generation 9 is the polish's first iteration.
  ExpectResumeAfter(
      [this] {
        KillCoordinator();
        return absl::OkStatus();
      },
      PolishedMracJob(/*seed=*/23, kGenerations), /*stop_at=*/kGenerations + 1);
}

TEST_F(CoordinatorRestartTest, AKilledCoordinatorResumesNsga2IslandsBitForBit) {
  ExpectResumeAfter(
      [this] {
        KillCoordinator();
        return absl::OkStatus();
      },
      Nsga2MracJob(/*seed=*/24, kGenerations, /*islands=*/2, /*population=*/20));
}

// Migrants that arrive two generations after they are sent (lag 3, every 2 generations): those
// in flight when the coordinator dies are stored with their sender and resumed.
TEST_F(CoordinatorRestartTest, AKilledCoordinatorResumesTheMigrantsInFlightBitForBit) {
  v1::JobSpec spec = MracJob(/*seed=*/25, kGenerations, /*islands=*/2, /*population=*/20);
  spec.mutable_ga()->mutable_migration()->set_interval(2);
  spec.mutable_ga()->mutable_migration()->set_lag(3);
  ExpectResumeAfter(
      [this] {
        KillCoordinator();
        return absl::OkStatus();
      },
      spec);
}

}  // namespace
}  // namespace pumatune::integration
