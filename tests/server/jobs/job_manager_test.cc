// JobManager::Submit on a real SQLite store, without runners: the spec is stored with its
// defaults filled in, and a submission retried with its request_id is the same job, whether it
// was stored filled or, by a coordinator before specs were filled, as submitted (the store fills
// those when it opens the file: schema migration 9).
#include "server/jobs/job_manager.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "absl/strings/match.h"
#include "server/store/sqlite/database.h"
#include "worker/problems/spec_defaults.h"

namespace pumatune::server {
namespace {

class JobManagerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = std::filesystem::temp_directory_path() /
            ("pumatune_job_manager_test_" + std::to_string(::getpid()) + ".db");
    Remove();
    store_ = *store::JobStore::Open(path_.string());
    jobs_ = std::make_unique<JobManager>(store_.get(), /*pool=*/nullptr);
  }
  void TearDown() override {
    jobs_.reset();
    store_.reset();
    Remove();
  }
  void Remove() {
    for (const char* suffix : {"", "-wal", "-shm"}) {
      std::filesystem::remove(path_.string() + suffix);
    }
  }

  std::filesystem::path path_;
  std::unique_ptr<store::JobStore> store_;
  std::unique_ptr<JobManager> jobs_;
};

v1::JobSpec Benchmark() {
  v1::JobSpec spec;
  spec.set_name("sphere");
  spec.mutable_benchmark()->set_function(v1::BENCHMARK_FUNCTION_SPHERE);
  spec.mutable_ga()->set_islands(2);
  return spec;
}

TEST_F(JobManagerTest, StoresTheSpecWithItsDefaultsFilledIn) {
  const absl::StatusOr<v1::Job> job = jobs_->Submit(Benchmark());
  ASSERT_TRUE(job.ok()) << job.status();
  const v1::JobSpec filled = problems::WithDefaults(Benchmark());
  EXPECT_EQ(job->spec().SerializeAsString(), filled.SerializeAsString());
  EXPECT_EQ(store_->GetJob(job->id())->spec().SerializeAsString(), filled.SerializeAsString());
  EXPECT_EQ(job->spec().ga().population_size(), 70u);
  EXPECT_EQ(job->spec().stopping().generations(), 20u);
  EXPECT_EQ(job->spec().benchmark().dimension(), 10u);
}

TEST_F(JobManagerTest, ARetryIsTheSameJob) {
  const absl::StatusOr<v1::Job> first = jobs_->Submit(Benchmark(), "req-1");
  ASSERT_TRUE(first.ok()) << first.status();
  const absl::StatusOr<v1::Job> again = jobs_->Submit(Benchmark(), "req-1");
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_EQ(again->id(), first->id());
  // The same job written out with its defaults is the same spec.
  const absl::StatusOr<v1::Job> explicit_defaults =
      jobs_->Submit(problems::WithDefaults(Benchmark()), "req-1");
  ASSERT_TRUE(explicit_defaults.ok()) << explicit_defaults.status();
  EXPECT_EQ(explicit_defaults->id(), first->id());

  v1::JobSpec other = Benchmark();
  other.mutable_ga()->set_islands(3);
  const absl::Status clash = jobs_->Submit(other, "req-1").status();
  EXPECT_EQ(clash.code(), absl::StatusCode::kAlreadyExists) << clash;
  EXPECT_TRUE(absl::StrContains(clash.message(), "with another spec")) << clash;
}

// Before specs were filled in, the coordinator stored them as submitted, a path spec with its
// point count (job.proto), in a file of schema 8.
TEST_F(JobManagerTest, ARetryOfAJobStoredUnfilledIsThatJob) {
  const int64_t tuning = *store_->CreateJob(Benchmark(), "req-old");
  v1::JobSpec path;
  path.mutable_path()->set_shape(v1::PATH_SHAPE_LINE);
  v1::JobSpec stored_path = path;
  stored_path.mutable_path()->set_points(148);
  const int64_t planning = *store_->CreateJob(stored_path, "req-old-path");
  jobs_.reset();
  store_.reset();
  {
    absl::StatusOr<store::sqlite::Database> db = store::sqlite::Database::Open(path_.string());
    ASSERT_TRUE(db.ok()) << db.status();
    // A file of schema 8: migrations 10 and 11 undone too.
    ASSERT_TRUE(db->Exec("ALTER TABLE generations DROP COLUMN outbox; "
                         "ALTER TABLE generations RENAME COLUMN algorithm_state TO cmaes_state; "
                         "PRAGMA user_version = 8")
                    .ok());
  }
  store_ = *store::JobStore::Open(path_.string());
  jobs_ = std::make_unique<JobManager>(store_.get(), /*pool=*/nullptr);

  const absl::StatusOr<v1::Job> retried = jobs_->Submit(Benchmark(), "req-old");
  ASSERT_TRUE(retried.ok()) << retried.status();
  EXPECT_EQ(retried->id(), tuning);
  // Returned as the queries return it: filled in.
  EXPECT_EQ(retried->spec().SerializeAsString(),
            problems::WithDefaults(Benchmark()).SerializeAsString());
  const absl::StatusOr<v1::Job> retried_path = jobs_->Submit(path, "req-old-path");
  ASSERT_TRUE(retried_path.ok()) << retried_path.status();
  EXPECT_EQ(retried_path->id(), planning);

  v1::JobSpec other = Benchmark();
  other.set_seed(3);
  EXPECT_EQ(jobs_->Submit(other, "req-old").status().code(), absl::StatusCode::kAlreadyExists);
}

}  // namespace
}  // namespace pumatune::server
