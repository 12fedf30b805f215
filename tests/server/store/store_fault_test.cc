// JobStore facing a damaged row and a file it cannot write (issue 15), against a real SQLite file
// (its PathStore's writes too): a second connection stands in for whatever keeps the file from
// taking a write.
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "absl/strings/match.h"
#include "gtest/gtest.h"
#include "server/store/job_store.h"
#include "server/store/sqlite/database.h"
#include "server/store/sqlite/status.h"

namespace pumatune::store {
namespace {

class StoreFaultTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("pumatune_store_fault_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "pumatune.db").string();
    absl::StatusOr<std::unique_ptr<JobStore>> store = JobStore::Open(path_);
    ASSERT_TRUE(store.ok()) << store.status();
    store_ = *std::move(store);
  }
  void TearDown() override {
    store_.reset();
    std::filesystem::remove_all(dir_);
  }

  int64_t Create(const std::string& name) {
    v1::JobSpec spec;
    spec.set_name(name);
    spec.mutable_benchmark()->set_function(v1::BENCHMARK_FUNCTION_RASTRIGIN);
    absl::StatusOr<int64_t> id = store_->CreateJob(spec);
    EXPECT_TRUE(id.ok()) << id.status();
    return id.value_or(0);
  }

  std::filesystem::path dir_;
  std::string path_;
  std::unique_ptr<JobStore> store_;
};

TEST_F(StoreFaultTest, ADamagedSpecRowIsReportedForItsJobAlone) {
  const int64_t first = Create("first");
  const int64_t damaged = Create("damaged");
  const int64_t last = Create("last");
  {
    absl::StatusOr<sqlite::Database> db = sqlite::Database::Open(path_);
    ASSERT_TRUE(db.ok()) << db.status();
    ASSERT_TRUE(
        db->Exec("UPDATE jobs SET spec = x'ffffffff0f' WHERE id = " + std::to_string(damaged))
            .ok());
  }
  absl::StatusOr<JobPage> page = store_->ListJobs({}, {});
  ASSERT_TRUE(page.ok()) << page.status();
  ASSERT_EQ(page->jobs.size(), 3u);
  EXPECT_EQ(page->jobs[0].id(), last);
  EXPECT_EQ(page->jobs[0].spec().name(), "last");
  EXPECT_TRUE(page->jobs[0].damage().empty());
  EXPECT_EQ(page->jobs[1].id(), damaged);
  EXPECT_EQ(page->jobs[1].state(), v1::JOB_STATE_QUEUED);
  EXPECT_EQ(page->jobs[1].damage(),
            "job 2 cannot be read: its stored spec (jobs.spec, 5 bytes) is not a JobSpec");
  EXPECT_EQ(page->jobs[2].spec().name(), "first");

  EXPECT_EQ(store_->GetJob(damaged).status().code(), absl::StatusCode::kDataLoss);
  EXPECT_TRUE(store_->GetJob(first).ok());
  absl::StatusOr<std::vector<v1::Job>> unfinished = store_->UnfinishedJobs();
  ASSERT_TRUE(unfinished.ok()) << unfinished.status();
  EXPECT_EQ(unfinished->size(), 3u);
  // Its state can still be ended, which is how a coordinator fails it.
  EXPECT_TRUE(store_->SetState(damaged, v1::JOB_STATE_FAILED, "cannot be read").ok());
}

TEST_F(StoreFaultTest, AWriteTheFileCannotTakeMakesTheStoreUnwritableUntilAProbeSucceeds) {
  const int64_t job = Create("job");
  EXPECT_TRUE(store_->writable());
  EXPECT_TRUE(store_->ProbeWrite().ok());
  {
    // Another connection holds the write lock past busy_timeout.
    absl::StatusOr<sqlite::Database> other = sqlite::Database::Open(path_);
    ASSERT_TRUE(other.ok()) << other.status();
    ASSERT_TRUE(other->Exec("BEGIN EXCLUSIVE").ok());
    const absl::Status s = store_->SetState(job, v1::JOB_STATE_RUNNING, "started");
    EXPECT_EQ(s.code(), absl::StatusCode::kUnavailable) << s;
    EXPECT_TRUE(sqlite::IsStorageFault(s)) << s;
    EXPECT_TRUE(absl::StartsWith(s.message(), "the database cannot be used now: ")) << s;
    EXPECT_FALSE(absl::StrContains(s.message(), "BEGIN")) << s;
    EXPECT_FALSE(store_->writable());
    EXPECT_EQ(store_->write_fault().message(), s.message());
    // Reads go on.
    absl::StatusOr<v1::Job> read = store_->GetJob(job);
    ASSERT_TRUE(read.ok()) << read.status();
    EXPECT_EQ(read->state(), v1::JOB_STATE_QUEUED);
    ASSERT_TRUE(other->Exec("ROLLBACK").ok());
  }
  EXPECT_FALSE(store_->writable());
  EXPECT_TRUE(store_->ProbeWrite().ok());
  EXPECT_TRUE(store_->writable());
  EXPECT_TRUE(store_->write_fault().ok());
  EXPECT_TRUE(store_->SetState(job, v1::JOB_STATE_RUNNING, "started").ok());
}

TEST_F(StoreFaultTest, APathWriteTheFileCannotTakeMakesTheStoreUnwritableToo) {
  v1::JobSpec spec;
  spec.set_name("path");
  spec.mutable_path()->set_points(1);
  const int64_t job = *store_->CreateJob(spec);
  ASSERT_TRUE(store_->SetState(job, v1::JOB_STATE_RUNNING, "started").ok());
  v1::Waypoint start;
  start.mutable_theta()->Resize(6, 0.0);
  {
    absl::StatusOr<sqlite::Database> other = sqlite::Database::Open(path_);
    ASSERT_TRUE(other.ok()) << other.status();
    ASSERT_TRUE(other->Exec("BEGIN EXCLUSIVE").ok());
    const absl::Status s = store_->paths().CommitWaypoint(job, start, {}, {});
    EXPECT_EQ(s.code(), absl::StatusCode::kUnavailable) << s;
    EXPECT_TRUE(sqlite::IsStorageFault(s)) << s;
    EXPECT_FALSE(store_->writable());
    EXPECT_EQ(store_->write_fault().message(), s.message());
    ASSERT_TRUE(other->Exec("ROLLBACK").ok());
  }
  EXPECT_TRUE(store_->ProbeWrite().ok());
  EXPECT_TRUE(store_->writable());
  ASSERT_TRUE(store_->paths().CommitWaypoint(job, start, {}, {}).ok());
  {
    absl::StatusOr<sqlite::Database> other = sqlite::Database::Open(path_);
    ASSERT_TRUE(other.ok()) << other.status();
    ASSERT_TRUE(other->Exec("BEGIN EXCLUSIVE").ok());
    const absl::Status s = store_->paths().CommitTrack(job, {}, false, 0.0, {});
    EXPECT_EQ(s.code(), absl::StatusCode::kUnavailable) << s;
    EXPECT_FALSE(store_->writable());
    // Reads go on.
    absl::StatusOr<std::vector<v1::Waypoint>> waypoints = store_->paths().GetWaypoints(job);
    ASSERT_TRUE(waypoints.ok()) << waypoints.status();
    EXPECT_EQ(waypoints->size(), 1u);
    ASSERT_TRUE(other->Exec("ROLLBACK").ok());
  }
  EXPECT_TRUE(store_->ProbeWrite().ok());
  EXPECT_TRUE(store_->writable());
}

TEST(SqliteErrorTest, KeepsTheSqlOutOfTheMessageAndTellsStorageFaults) {
  const absl::Status full =
      sqlite::SqliteError(13, "INSERT INTO jobs VALUES (?1)", "database or disk is full");
  EXPECT_EQ(full.code(), absl::StatusCode::kUnavailable);
  EXPECT_EQ(full.message(),
            "the database cannot be written now: database or disk is full (SQLite code 13)");
  EXPECT_TRUE(sqlite::IsStorageFault(full));
  EXPECT_EQ(sqlite::SqliteContext(full), "INSERT INTO jobs VALUES (?1)");
  EXPECT_EQ(sqlite::SqliteCode(full), 13);

  const absl::Status unique = sqlite::SqliteError(2067, "INSERT INTO jobs", "UNIQUE failed");
  EXPECT_EQ(unique.code(), absl::StatusCode::kAlreadyExists);
  EXPECT_FALSE(sqlite::IsStorageFault(unique));
  const absl::Status corrupt = sqlite::SqliteError(11, "SELECT 1", "malformed");
  EXPECT_EQ(corrupt.code(), absl::StatusCode::kDataLoss);
  EXPECT_TRUE(absl::StartsWith(corrupt.message(), "the database file is damaged: ")) << corrupt;
  EXPECT_FALSE(sqlite::IsStorageFault(absl::UnavailableError("not from SQLite")));
}

}  // namespace
}  // namespace pumatune::store
