// The coordinator's database is its own (issue 15): a second coordinator on the same file exits at
// start naming the first, the first goes on serving; SIGHUP does not stop a coordinator; a
// corrupted file is refused at start; a row that does not decode fails its job alone.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>

#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "tests/integration/cluster.h"
#include "tests/integration/job_specs.h"
#include "tests/integration/process.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

constexpr absl::Duration kExitTimeout = absl::Seconds(30);

class DatabaseGuardTest : public ClusterTest {
 protected:
  // A coordinator on `db` (a path) that is expected to exit at start; its exit code and stderr.
  std::pair<int, std::string> RunRefused(const std::string& db) {
    absl::StatusOr<std::unique_ptr<Process>> p = StartCoordinatorOn(db);
    EXPECT_TRUE(p.ok()) << p.status();
    if (!p.ok()) return {-1, ""};
    const std::optional<int> status = (*p)->WaitExit(kExitTimeout);
    EXPECT_TRUE(status.has_value()) << "the second coordinator kept running";
    if (!status.has_value()) (*p)->Kill();
    const int code = status && WIFEXITED(*status) ? WEXITSTATUS(*status) : -1;
    return {code, (*p)->Stderr()};
  }
};

TEST_F(DatabaseGuardTest, ASecondCoordinatorOnTheSameFileExitsNamingTheFirst) {
  ASSERT_OK(StartCoordinator({}));
  const auto [code, err] = RunRefused(db_path());
  EXPECT_EQ(code, 1) << err;
  EXPECT_TRUE(absl::StrContains(
      err, absl::StrCat("in use by another coordinator, pumatune-coordinator pid ",
                        coordinator().pid(), " on host ")))
      << err;
  // The first one is untouched and serves on.
  ASSERT_OK(StartWorker().status());
  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(BenchmarkJob(3, 3, 1, 8)));
  ASSERT_OK_AND_ASSIGN(const v1::Job end, client.WaitForEnd(job.id(), kJobTimeout));
  EXPECT_EQ(end.state(), v1::JOB_STATE_SUCCEEDED) << end.reason();
  // Once it has stopped, the file is free.
  ASSERT_OK(StopCoordinator());
  ASSERT_OK(StartCoordinator({}));
}

TEST_F(DatabaseGuardTest, SighupDoesNotStopTheCoordinator) {
  ASSERT_OK(StartCoordinator({}));
  coordinator().Signal(SIGHUP);
  const absl::Time deadline = absl::Now() + kExitTimeout;
  while (!absl::StrContains(coordinator().Stderr(), "SIGHUP ignored") && absl::Now() < deadline) {
    absl::SleepFor(absl::Milliseconds(20));
  }
  ASSERT_TRUE(absl::StrContains(coordinator().Stderr(), "SIGHUP ignored"))
      << coordinator().Stderr();
  EXPECT_TRUE(coordinator().running());
  CoordinatorClient client = Client();
  const absl::StatusOr<v1::Job> job = client.Submit(BenchmarkJob(3, 3, 1, 8));
  EXPECT_TRUE(job.ok()) << job.status();
  ASSERT_OK(StopCoordinator());
}

TEST_F(DatabaseGuardTest, ACorruptedFileIsRefusedAtStart) {
  // A stored database with a page overwritten in its middle.
  ASSERT_OK(StartCoordinator({}));
  ASSERT_OK(StartWorker().status());
  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(BenchmarkJob(3, 12, 2, 30)));
  ASSERT_OK(client.WaitForEnd(job.id(), kJobTimeout).status());
  ASSERT_OK(StopCoordinator());
  const std::string db = db_path();
  {
    std::fstream file(db, std::ios::in | std::ios::out | std::ios::binary);
    file.seekg(0, std::ios::end);
    const std::streamoff size = file.tellg();
    ASSERT_GT(size, 8 * 4096) << "too small to corrupt a middle page";
    file.seekp(size / 2);
    const std::string garbage(4096, '\x5a');
    file.write(garbage.data(), garbage.size());
  }
  const auto [code, err] = RunRefused(db);
  EXPECT_EQ(code, 1) << err;
  EXPECT_TRUE(absl::StrContains(err, "is corrupted")) << err;
}

TEST_F(DatabaseGuardTest, ARowThatDoesNotDecodeFailsItsJobAloneAndTheListStillWorks) {
  // Two queued jobs (no worker yet); then job 1's spec is overwritten with bytes that are no
  // JobSpec, as a bad disk or a hand edit would.
  ASSERT_OK(StartCoordinator({}));
  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job damaged, client.Submit(BenchmarkJob(3, 3, 1, 8)));
  ASSERT_OK_AND_ASSIGN(const v1::Job sound, client.Submit(BenchmarkJob(4, 3, 1, 8)));
  ASSERT_OK(StopCoordinator());
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(db_path().c_str(), &db), SQLITE_OK);
    const std::string sql =
        absl::StrCat("UPDATE jobs SET spec = x'ffffffff0f' WHERE id = ", damaged.id());
    EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  }
  ASSERT_OK(StartCoordinator({}));
  ASSERT_OK(StartWorker().status());
  client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job end, client.WaitForEnd(sound.id(), kJobTimeout));
  EXPECT_EQ(end.state(), v1::JOB_STATE_SUCCEEDED) << end.reason();
  ASSERT_OK_AND_ASSIGN(const CliRun jobs, RunCli({"jobs"}));
  EXPECT_EQ(jobs.exit_code, 0) << jobs.err;
  EXPECT_TRUE(absl::StrContains(jobs.out, "(damaged: pumatune show tells)")) << jobs.out;
  EXPECT_TRUE(absl::StrContains(jobs.out, "SUCCEEDED")) << jobs.out;
  // The damaged job ends FAILED with the reason; GetJob on it says DATA_LOSS, naming it.
  ASSERT_OK_AND_ASSIGN(const std::vector<v1::Job> listed, client.ListAllJobs());
  ASSERT_EQ(listed.size(), 2u);
  EXPECT_EQ(listed[1].id(), damaged.id());
  EXPECT_EQ(listed[1].state(), v1::JOB_STATE_FAILED);
  EXPECT_EQ(listed[1].reason(), absl::StrCat("job ", damaged.id(),
                                             " cannot be read: its stored spec (jobs.spec, 5 "
                                             "bytes) is not a JobSpec"));
  const absl::StatusOr<v1::Job> get = client.GetJob(damaged.id());
  EXPECT_EQ(get.status().code(), absl::StatusCode::kDataLoss) << get.status();
}

}  // namespace
}  // namespace pumatune::integration
