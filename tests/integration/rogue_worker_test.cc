// Workers that lie (issue 15), as real processes speaking the worker protocol
// (tests/integration/rogue_worker.cc) beside honest pumatune-workers: whatever the rogue sends,
// the job ends with the same result as an undisturbed run of the same seed; a rogue whose result
// fails the problem's check is quarantined (its stream closed, its name refused), recorded in the
// job's attempts and events; a rogue that answers errors or duplicates is worked around.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/time/clock.h"
#include "tests/integration/cluster.h"
#include "tests/integration/database.h"
#include "tests/integration/job_result.h"
#include "tests/integration/job_specs.h"
#include "tests/integration/process.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

constexpr absl::Duration kRogueTimeout = absl::Seconds(30);

class RogueWorkerTest : public ClusterTest {
 protected:
  // The rogue_worker binary under the name `rogue`, lying as `mode`.
  absl::StatusOr<std::unique_ptr<Process>> StartRogue(const std::string& mode, int n,
                                                      const std::string& name = "rogue",
                                                      const std::string& token = "") {
    std::vector<std::string> args = {"--coordinator=" + worker_address(), "--name=" + name,
                                     "--mode=" + mode};
    if (!token.empty()) args.push_back("--token=" + token);
    return Process::Start(ROGUE_WORKER_BINARY, args, absl::StrCat(dir(), "/rogue-", mode, "-", n));
  }

  // Every MESSAGE event of job 1 and the worker of every REJECTED attempt, from the file.
  void Records(const std::string& db, std::vector<std::string>& messages,
               std::vector<std::string>& rejected) {
    ASSERT_OK_AND_ASSIGN(const Database file, Database::OpenReadOnly(absl::StrCat(dir(), "/", db)));
    ASSERT_OK_AND_ASSIGN(const std::vector<Row> events,
                         file.Query("SELECT message FROM job_events WHERE kind = 'MESSAGE'"));
    for (const Row& row : events) messages.push_back(std::get<std::string>(row[0]));
    ASSERT_OK_AND_ASSIGN(
        const std::vector<Row> attempts,
        file.Query("SELECT worker_id FROM evaluation_attempts WHERE outcome = 'REJECTED'"));
    for (const Row& row : attempts) rejected.push_back(std::get<std::string>(row[0]));
  }

  // Waits until `n` workers have connected to the coordinator of file `db` (its workers table).
  absl::Status WaitForWorkers(const std::string& db, int n) {
    const absl::Time deadline = absl::Now() + kRogueTimeout;
    while (absl::Now() < deadline) {
      absl::StatusOr<Database> file = Database::OpenReadOnly(absl::StrCat(dir(), "/", db));
      if (file.ok()) {
        absl::StatusOr<int64_t> count = file->QueryInt("SELECT COUNT(*) FROM workers");
        if (count.ok() && *count >= n) return absl::OkStatus();
      }
      absl::SleepFor(absl::Milliseconds(20));
    }
    return absl::DeadlineExceededError(absl::StrCat(n, " workers did not connect"));
  }

  // Submits `spec`, waits for its end, and expects it SUCCEEDED with `undisturbed`'s result.
  void ExpectTheUndisturbedEnd(const v1::JobSpec& spec, const JobResult& undisturbed) {
    CoordinatorClient client = Client();
    ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(spec));
    ASSERT_OK_AND_ASSIGN(const v1::Job end, client.WaitForEnd(job.id(), kJobTimeout));
    ASSERT_EQ(end.state(), v1::JOB_STATE_SUCCEEDED) << end.reason();
    ASSERT_OK_AND_ASSIGN(const JobResult result, FetchResult(client, job.id()));
    ExpectSameResult(undisturbed, result);
  }

  static bool Mentions(const std::vector<std::string>& messages, const std::string& text) {
    for (const std::string& m : messages) {
      if (absl::StrContains(m, text)) return true;
    }
    return false;
  }
};

// Rastrigin-10 on 2 islands of 10 for 6 generations.
v1::JobSpec Job() { return BenchmarkJob(/*seed=*/41, /*generations=*/6, 2, 10); }

// Results that come back late and out of order (injected delays, each task's own) change
// nothing: a four-island archipelago, whose islands' batches are out at once, ends with the
// bits of an undisturbed run on one worker.
TEST_F(RogueWorkerTest, DelayedResultsInAnotherOrderChangeNothing) {
  v1::JobSpec spec = BenchmarkJob(/*seed=*/42, /*generations=*/6, /*islands=*/4, 10);
  spec.mutable_ga()->mutable_migration()->set_interval(2);
  ASSERT_OK_AND_ASSIGN(const JobResult undisturbed, RunUndisturbed(spec, 1, "undisturbed.db"));
  CoordinatorConfig config;
  config.db = "slow.db";
  ASSERT_OK(StartCoordinator(config));
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Process> slow1, StartRogue("slow", 1, "slow-1"));
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Process> slow2, StartRogue("slow", 2, "slow-2"));
  ASSERT_OK(StartWorker().status());
  ASSERT_OK(WaitForWorkers(config.db, 3));
  ExpectTheUndisturbedEnd(spec, undisturbed);
  std::vector<std::string> messages, rejected;
  Records(config.db, messages, rejected);
  EXPECT_TRUE(rejected.empty()) << "a slow worker is no liar";
  ASSERT_OK_AND_ASSIGN(const Database file,
                       Database::OpenReadOnly(absl::StrCat(dir(), "/", config.db)));
  ASSERT_OK_AND_ASSIGN(const int64_t slow_answers,
                       file.QueryInt("SELECT COUNT(*) FROM evaluation_attempts WHERE outcome = "
                                     "'OK' AND worker_id LIKE '%-slow-%'"));
  EXPECT_GT(slow_answers, 0) << "the slow workers answered";
  slow1->Kill();
  slow2->Kill();
  KillAll();
}

TEST_F(RogueWorkerTest, ALiarIsQuarantinedAndTheJobEndsAsIfItHadNeverBeenThere) {
  ASSERT_OK_AND_ASSIGN(const JobResult undisturbed, RunUndisturbed(Job(), 1, "undisturbed.db"));
  for (const std::string mode : {"poison", "negative", "nan", "inf", "diagnostics", "oversized"}) {
    SCOPED_TRACE(mode);
    CoordinatorConfig config;
    config.db = mode + ".db";
    ASSERT_OK(StartCoordinator(config));
    // The rogue alone first, so that it is given work.
    ASSERT_OK_AND_ASSIGN(std::unique_ptr<Process> rogue, StartRogue(mode, 1));
    ASSERT_OK(rogue->WaitForLine("connected", kRogueTimeout).status());
    CoordinatorClient client = Client();
    ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(Job()));
    // Its first answer gets it quarantined: the coordinator ends its stream...
    const std::optional<int> ended = rogue->WaitExit(kRogueTimeout);
    ASSERT_TRUE(ended.has_value()) << "the rogue was not disconnected";
    // ...and refuses it when it comes back.
    ASSERT_OK_AND_ASSIGN(std::unique_ptr<Process> again, StartRogue(mode, 2));
    ASSERT_OK_AND_ASSIGN(const std::string refused, again->WaitForLine("refused: ", kRogueTimeout));
    EXPECT_TRUE(absl::StrContains(refused, "worker 'rogue' is quarantined for ")) << refused;
    // An honest worker does the job.
    ASSERT_OK(StartWorker().status());
    ASSERT_OK_AND_ASSIGN(const v1::Job end, client.WaitForEnd(job.id(), kJobTimeout));
    ASSERT_EQ(end.state(), v1::JOB_STATE_SUCCEEDED) << end.reason();
    ASSERT_OK_AND_ASSIGN(const JobResult result, FetchResult(client, job.id()));
    ExpectSameResult(undisturbed, result);

    std::vector<std::string> messages, rejected;
    Records(config.db, messages, rejected);
    ASSERT_EQ(rejected.size(), 1u);
    EXPECT_TRUE(absl::EndsWith(rejected[0], "-rogue")) << rejected[0];
    EXPECT_TRUE(Mentions(messages, absl::StrCat("worker ", rejected[0],
                                                ": 1 result rejected: "
                                                "worker ",
                                                rejected[0], " quarantined for 10m: ")))
        << absl::StrJoin(messages, "\n");
    KillAll();
  }
}

TEST_F(RogueWorkerTest, ErrorsAndDuplicatesAreWorkedAroundWithoutQuarantine) {
  ASSERT_OK_AND_ASSIGN(const JobResult undisturbed, RunUndisturbed(Job(), 1, "undisturbed.db"));
  for (const std::string mode : {"error", "duplicate"}) {
    SCOPED_TRACE(mode);
    CoordinatorConfig config;
    config.db = mode + ".db";
    ASSERT_OK(StartCoordinator(config));
    ASSERT_OK_AND_ASSIGN(std::unique_ptr<Process> rogue, StartRogue(mode, 1));
    ASSERT_OK(rogue->WaitForLine("connected", kRogueTimeout).status());
    // Both connected before the job, or the rogue, alone, would fail it with its errors.
    ASSERT_OK(StartWorker().status());
    ASSERT_OK(WaitForWorkers(config.db, 2));
    ExpectTheUndisturbedEnd(Job(), undisturbed);
    EXPECT_TRUE(rogue->running()) << "an error or a duplicate is no lie";

    std::vector<std::string> messages, rejected;
    Records(config.db, messages, rejected);
    EXPECT_TRUE(rejected.empty());
    if (std::string(mode) == "error") {
      EXPECT_TRUE(Mentions(messages, "-rogue: ")) << absl::StrJoin(messages, "\n");
      EXPECT_TRUE(Mentions(messages, "rogue error")) << absl::StrJoin(messages, "\n");
    }
    rogue->Kill();
    KillAll();
  }
}

// Plausible lies pass every check on arrival; verification catches them: a second worker
// contradicts the rogue, a third decides, the rogue is quarantined and everything it produced
// that no vote confirmed is evaluated again. A fitness of 0 beats every honest one, so it is
// always among the elites that `elites` verifies; halving may not be, so `all` verifies it.
TEST_F(RogueWorkerTest, PlausibleLiesAreOutvotedAndTheJobEndsAsIfTheLiarHadNeverBeenThere) {
  struct Case {
    std::string mode;
    v1::VerifyPolicy verify;
  };
  for (const Case& c :
       {Case{"zero", v1::VERIFY_POLICY_UNSPECIFIED}, Case{"halve", v1::VERIFY_POLICY_ALL}}) {
    SCOPED_TRACE(c.mode);
    v1::JobSpec spec = Job();
    spec.mutable_ga()->set_verify(c.verify);
    ASSERT_OK_AND_ASSIGN(const JobResult undisturbed,
                         RunUndisturbed(spec, 1, c.mode + "-undisturbed.db"));
    CoordinatorConfig config;
    config.db = c.mode + ".db";
    ASSERT_OK(StartCoordinator(config));
    ASSERT_OK_AND_ASSIGN(std::unique_ptr<Process> rogue, StartRogue(c.mode, 1));
    ASSERT_OK(rogue->WaitForLine("connected", kRogueTimeout).status());
    ASSERT_OK(StartWorker().status());
    ASSERT_OK(StartWorker().status());
    ASSERT_OK(WaitForWorkers(config.db, 3));
    ExpectTheUndisturbedEnd(spec, undisturbed);
    // The rogue had work (3 workers, 20 tasks a generation), lied, and was disconnected.
    ASSERT_TRUE(rogue->WaitExit(kRogueTimeout).has_value()) << "the rogue was not disconnected";

    std::vector<std::string> messages, rejected;
    Records(config.db, messages, rejected);
    EXPECT_TRUE(Mentions(messages,
                         "worker rogue quarantined by verification: its result for batch "
                         "candidate "))
        << absl::StrJoin(messages, "\n");
    KillAll();
  }
}

// A rogue that claims 4096 threads and answers nothing holds 8 tasks (its claim counts for 4
// threads until results prove more) for one deadline, then nothing, and is disconnected after 3
// deadlines; the honest worker does the job.
TEST_F(RogueWorkerTest, AHangingWorkerClaimingManyThreadsDelaysTheJobOneDeadlineAndIsDropped) {
  ASSERT_OK_AND_ASSIGN(const JobResult undisturbed, RunUndisturbed(Job(), 1, "undisturbed.db"));
  CoordinatorConfig config;
  config.db = "hang.db";
  config.task_deadline = "1s";
  ASSERT_OK(StartCoordinator(config));
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Process> rogue, StartRogue("hang", 1));
  ASSERT_OK(rogue->WaitForLine("connected", kRogueTimeout).status());
  ASSERT_OK(StartWorker().status());
  ASSERT_OK(WaitForWorkers(config.db, 2));
  ExpectTheUndisturbedEnd(Job(), undisturbed);
  ASSERT_TRUE(rogue->WaitExit(kRogueTimeout).has_value()) << "the hanging worker stayed connected";
  ASSERT_OK_AND_ASSIGN(const Database file, Database::OpenReadOnly(db_path()));
  ASSERT_OK_AND_ASSIGN(const int64_t expired,
                       file.QueryInt("SELECT COUNT(*) FROM evaluation_attempts WHERE outcome = "
                                     "'DEADLINE' AND worker_id LIKE '%-rogue'"));
  EXPECT_GE(expired, 1);
  EXPECT_LE(expired, 8);
}

TEST_F(RogueWorkerTest, StreamsAreBoundedSilentOnesClosedNamesUnique) {
  CoordinatorConfig config;
  config.extra_args = {"--max-worker-streams=2"};
  ASSERT_OK(StartCoordinator(config));
  // A stream that never says Hello is closed after 5 s.
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Process> silent, StartRogue("silent", 1, "silent"));
  ASSERT_TRUE(silent->WaitExit(kRogueTimeout).has_value()) << "the silent stream was kept";
  EXPECT_TRUE(absl::StrContains(silent->Stdout(), "stream ended")) << silent->Stdout();
  // One stream per name.
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Process> first, StartRogue("hang", 2));
  ASSERT_OK(first->WaitForLine("connected", kRogueTimeout).status());
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Process> twin, StartRogue("hang", 3));
  ASSERT_OK_AND_ASSIGN(const std::string named, twin->WaitForLine("refused: ", kRogueTimeout));
  EXPECT_TRUE(absl::StrContains(named, "a worker named 'rogue' is connected already")) << named;
  // At most 2 streams.
  ASSERT_OK(StartWorker().status());
  ASSERT_OK(WaitForWorkers(config.db, 2));
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Process> third, StartRogue("hang", 4, "third"));
  ASSERT_OK_AND_ASSIGN(const std::string full, third->WaitForLine("refused: ", kRogueTimeout));
  EXPECT_TRUE(absl::StrContains(full, "serves at most 2 worker streams")) << full;
}

// With per-worker tokens a liar holds one name, so it cannot open a second stream to confirm its
// own lies (a Sybil): the token is bound to its name. Its one stream is outvoted as before.
TEST_F(RogueWorkerTest, WithWorkerTokensALiarHasOneNameAndIsOutvoted) {
  const v1::JobSpec spec = Job();
  ASSERT_OK_AND_ASSIGN(const JobResult undisturbed, RunUndisturbed(spec, 1, "undisturbed.db"));
  // Children so far: that run's coordinator (1) and worker (2); next, this coordinator (3) and
  // the workers worker-4 and worker-5, named by StartWorker.
  const std::string tokens = dir() + "/worker-tokens";
  std::ofstream(tokens) << "# name token\nworker-4 t-4\nworker-5 t-5\nmallory t-mallory\n";
  CoordinatorConfig config;
  config.db = "tokens.db";
  config.extra_args = {"--worker-tokens=" + tokens};
  ASSERT_OK(StartCoordinator(config));
  ASSERT_OK(StartWorker("t-4").status());
  ASSERT_OK(StartWorker("t-5").status());
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Process> mallory,
                       StartRogue("zero", 1, "mallory", "t-mallory"));
  ASSERT_OK(mallory->WaitForLine("connected", kRogueTimeout).status());
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Process> sybil,
                       StartRogue("zero", 2, "mallory-2", "t-mallory"));
  ASSERT_OK_AND_ASSIGN(const std::string bound, sybil->WaitForLine("refused: ", kRogueTimeout));
  EXPECT_TRUE(absl::StrContains(
      bound, "pumatune-worker-name 'mallory-2': this token is issued to worker 'mallory'"))
      << bound;
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Process> twin,
                       StartRogue("zero", 3, "mallory", "t-mallory"));
  ASSERT_OK_AND_ASSIGN(const std::string twice, twin->WaitForLine("refused: ", kRogueTimeout));
  EXPECT_TRUE(absl::StrContains(twice, "a worker named 'mallory' is connected already")) << twice;
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Process> stranger, StartRogue("zero", 4, "x", "t-guess"));
  ASSERT_OK_AND_ASSIGN(const std::string guess, stranger->WaitForLine("refused: ", kRogueTimeout));
  EXPECT_TRUE(absl::StrContains(guess, "wrong authorization token")) << guess;

  ASSERT_OK(WaitForWorkers(config.db, 3));
  ExpectTheUndisturbedEnd(spec, undisturbed);
  std::vector<std::string> messages, rejected;
  Records(config.db, messages, rejected);
  EXPECT_TRUE(Mentions(messages, "worker mallory quarantined by verification"))
      << absl::StrJoin(messages, "\n");
}

}  // namespace
}  // namespace pumatune::integration
