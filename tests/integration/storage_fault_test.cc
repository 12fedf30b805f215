// A full disk fails no job (issue 15): the coordinator's database sits on a small tmpfs that the
// test fills mid-job. The job is held, health turns NOT_SERVING, a submit is refused with a clear
// UNAVAILABLE and no SQL, and once space returns the job resumes and ends bit for bit as an
// undisturbed run of the same seed.
//
// Mounting needs CAP_SYS_ADMIN; without it the test skips, saying why.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "tests/integration/cluster.h"
#include "tests/integration/job_result.h"
#include "tests/integration/job_specs.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

constexpr long kDiskBytes = 16L << 20;
constexpr absl::Duration kStateTimeout = absl::Seconds(60);

class StorageFaultTest : public ClusterTest {
 protected:
  void TearDown() override {
    KillAll();
    if (!disk_.empty()) umount2(disk_.c_str(), MNT_DETACH);
    ClusterTest::TearDown();
  }

  // A tmpfs of kDiskBytes at dir()/disk; the reason when it cannot be mounted.
  std::string MountDisk() {
    const std::string path = dir() + "/disk";
    std::filesystem::create_directory(path);
    const std::string options = absl::StrCat("size=", kDiskBytes);
    if (mount("tmpfs", path.c_str(), "tmpfs", 0, options.c_str()) != 0) {
      return absl::StrCat("cannot mount a tmpfs at ", path, ": ", std::strerror(errno));
    }
    disk_ = path;
    return "";
  }

  // Writes a file on the disk until it is full; its path.
  std::string FillDisk() {
    std::string path = disk_ + "/filler";
    std::ofstream out(path, std::ios::binary);
    const std::vector<char> chunk(64 << 10, 'x');
    while (out.write(chunk.data(), chunk.size()) && out.flush()) {
    }
    return path;
  }

  // `pumatune health` until it prints `status` (SERVING or NOT_SERVING).
  void WaitForHealth(const std::string& status) {
    const absl::Time deadline = absl::Now() + kStateTimeout;
    std::string last;
    while (absl::Now() < deadline) {
      absl::StatusOr<CliRun> run = RunCli({"health"});
      ASSERT_TRUE(run.ok()) << run.status();
      last = run->out + run->err;
      if (run->out == status + "\n") return;
      absl::SleepFor(absl::Milliseconds(50));
    }
    FAIL() << "health never turned " << status << "; last: " << last;
  }

  std::string disk_;
};

TEST_F(StorageFaultTest, AFullDiskHoldsTheJobAndItEndsIdenticallyOnceSpaceReturns) {
  const v1::JobSpec spec = BenchmarkJob(5, 60, 2, 20);
  ASSERT_OK_AND_ASSIGN(const JobResult undisturbed, RunUndisturbed(spec, 2, "undisturbed.db"));
  if (const std::string why = MountDisk(); !why.empty()) GTEST_SKIP() << why;

  CoordinatorConfig config;
  config.db = "disk/pumatune.db";
  ASSERT_OK(StartCoordinator(config));
  ASSERT_OK_AND_ASSIGN(Process* const w1, StartWorker());
  ASSERT_OK_AND_ASSIGN(Process* const w2, StartWorker());
  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(spec));
  ASSERT_OK_AND_ASSIGN(const v1::Job other, client.Submit(BenchmarkJob(6, 2000, 1, 10)));
  ASSERT_OK(client.WaitForGeneration(job.id(), 3, kJobTimeout).status());
  ASSERT_OK(client.WaitForGeneration(other.id(), 1, kJobTimeout).status());

  // With the workers paused, the job cannot end before the disk is full.
  w1->Signal(SIGSTOP);
  w2->Signal(SIGSTOP);
  const std::string filler = FillDisk();
  w1->Signal(SIGCONT);
  w2->Signal(SIGCONT);
  WaitForHealth("NOT_SERVING");
  ASSERT_TRUE(absl::StrContains(coordinator().Stderr(), "the database cannot be written"))
      << coordinator().Stderr();

  // Reads still work; the job is held, not failed; a submit is refused and stores nothing.
  ASSERT_OK_AND_ASSIGN(const v1::Job held, client.GetJob(job.id()));
  EXPECT_EQ(held.state(), v1::JOB_STATE_RUNNING) << held.reason();
  const absl::StatusOr<v1::Job> refused = client.Submit(spec);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kUnavailable) << refused.status();
  EXPECT_TRUE(absl::StrContains(refused.status().message(),
                                "the job was not stored: the database cannot be written now: "
                                "database or disk is full"))
      << refused.status();
  for (const char* sql : {"INSERT", "SELECT", "UPDATE", "BEGIN", "COMMIT"}) {
    EXPECT_FALSE(absl::StrContains(refused.status().message(), sql)) << refused.status();
  }

  // A cancel cannot be stored now; the job ends CANCELLED once it can.
  const absl::StatusOr<v1::Job> cancel = client.Cancel(other.id(), "cancelled while held");
  EXPECT_EQ(cancel.status().code(), absl::StatusCode::kUnavailable) << cancel.status();

  std::filesystem::remove(filler);
  WaitForHealth("SERVING");
  ASSERT_OK_AND_ASSIGN(const v1::Job cancelled, client.WaitForEnd(other.id(), kJobTimeout));
  EXPECT_EQ(cancelled.state(), v1::JOB_STATE_CANCELLED) << cancelled.reason();
  EXPECT_EQ(cancelled.reason(), "cancelled while held");
  ASSERT_OK_AND_ASSIGN(const v1::Job end, client.WaitForEnd(job.id(), kJobTimeout));
  ASSERT_EQ(end.state(), v1::JOB_STATE_SUCCEEDED) << end.reason();
  ASSERT_OK_AND_ASSIGN(const JobResult result, FetchResult(client, job.id()));
  ExpectSameResult(undisturbed, result);
  ASSERT_OK_AND_ASSIGN(const std::vector<v1::Job> jobs, client.ListAllJobs());
  EXPECT_EQ(jobs.size(), 2u) << "the refused submit stored a job";
}

}  // namespace
}  // namespace pumatune::integration
