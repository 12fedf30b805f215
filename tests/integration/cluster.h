// The fixture of the integration tests: a per-test directory, a coordinator and workers started
// as real processes on 127.0.0.1, the pumatune CLI, and every child killed in TearDown.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "tests/integration/coordinator_client.h"
#include "tests/integration/job_result.h"
#include "tests/integration/process.h"

namespace pumatune::integration {

// How long a test waits for one of its jobs to end (CTest gives each test 120 s).
inline constexpr absl::Duration kJobTimeout = absl::Seconds(90);

struct CoordinatorConfig {
  int client_port = 0;  // 0: a free one, chosen by the coordinator.
  int worker_port = 0;
  std::string token;                    // Empty: none.
  std::string task_deadline;            // e.g. "2s"; empty: the coordinator's default.
  int max_running_jobs = 0;             // 0: the coordinator's default.
  std::string db = "pumatune.db";       // In the test's directory.
  std::string tls_cert, tls_key;        // PEM files; empty: plaintext.
  std::vector<std::string> extra_args;  // e.g. {"--max-worker-streams=1"}
};

// What one run of the pumatune CLI did.
struct CliRun {
  int exit_code = -1;  // -1 if it did not exit normally.
  std::string out, err;
};

class ClusterTest : public ::testing::Test {
 protected:
  void SetUp() override;
  // Kills every child; removes the directory unless the test failed (then it prints where the
  // logs are, and the end of each child's stderr).
  void TearDown() override;

  const std::string& dir() const { return dir_; }
  // The database of the last coordinator started.
  const std::string& db_path() const { return db_path_; }

  // Starts a coordinator and waits for its "listening" line.
  absl::Status StartCoordinator(const CoordinatorConfig& config = {});
  // SIGKILL, or SIGTERM and a clean exit within 10 s.
  void KillCoordinator();
  absl::Status StopCoordinator();
  Process& coordinator() { return *coordinator_; }
  const std::string& client_address() const { return client_address_; }
  const std::string& worker_address() const { return worker_address_; }

  // A worker of the current coordinator with `threads` threads.
  absl::StatusOr<Process*> StartWorker(const std::string& token = "", int threads = 1,
                                       const std::vector<std::string>& extra_args = {});
  // SIGKILL to every child.
  void KillAll();
  // Runs `spec` to its end on a coordinator of its own (database `db`) with `workers` workers of
  // one thread, and returns the job's id; the processes stay up for the caller to query.
  absl::StatusOr<int64_t> RunAlone(const v1::JobSpec& spec, int workers, const std::string& db);
  // RunAlone, the result fetched, then every process killed: the undisturbed run to compare
  // another with.
  absl::StatusOr<JobResult> RunUndisturbed(const v1::JobSpec& spec, int workers,
                                           const std::string& db);

  // A coordinator on the database `db` (a path) on free ports, with `extra_args`, not waited for:
  // one that should refuse to start. The caller owns the process.
  absl::StatusOr<std::unique_ptr<Process>> StartCoordinatorOn(
      const std::string& db, const std::vector<std::string>& extra_args = {});

  // A client of the current coordinator.
  CoordinatorClient Client(const std::string& token = "") const;
  // Runs the pumatune CLI with `args` (and --addr of the current coordinator).
  absl::StatusOr<CliRun> RunCli(std::vector<std::string> args);

 private:
  std::string NextLogPath(const std::string& what);

  std::string dir_;
  int children_ = 0;
  std::vector<std::unique_ptr<Process>> processes_;
  Process* coordinator_ = nullptr;
  std::string client_address_, worker_address_, db_path_;
};

}  // namespace pumatune::integration
