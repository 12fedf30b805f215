// The job commands of the real pumatune binary against the real pumatune-coordinator and
// pumatune-worker as processes on 127.0.0.1 (tests/integration/cluster.h), and against nothing
// listening: exit codes, messages, and the --json, --csv and table outputs compared with what the
// coordinator stores.
#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "client/output/fitness_text.h"
#include "nlohmann/json.hpp"
#include "tests/integration/cluster.h"
#include "tests/integration/job_specs.h"
#include "tests/integration/process.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

// How long one CLI run may take, and how long a coordinator takes to start or stop.
constexpr absl::Duration kCliTimeout = absl::Seconds(60);
constexpr absl::Duration kStartTimeout = absl::Seconds(30);
constexpr absl::Duration kStopTimeout = absl::Seconds(10);
constexpr char kToken[] = "s3cret";

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> Words(const std::string& line) {
  return absl::StrSplit(line, ' ', absl::SkipEmpty());
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> Ids(const nlohmann::json& list) {
  std::vector<std::string> ids;
  for (const nlohmann::json& job : list["jobs"]) ids.push_back(job["id"].get<std::string>());
  return ids;
}

// A number printed to 6 significant digits (%g) is `expected`.
void ExpectSixDigits(const std::string& printed, double expected) {
  EXPECT_NEAR(std::stod(printed), expected, 5e-6 * std::abs(expected)) << printed;
}

class JobCommands : public ClusterTest {
 protected:
  void TearDown() override {
    for (const std::unique_ptr<Process>& p : clis_) {
      p->Kill();
      if (HasFailure()) std::cerr << "--- " << p->name() << ".err\n" << p->Stderr();
    }
    ClusterTest::TearDown();
  }

  absl::Status StartCluster(int workers, const CoordinatorConfig& config = {}) {
    if (absl::Status s = StartCoordinator(config); !s.ok()) return s;
    for (int w = 0; w < workers; ++w) {
      if (absl::StatusOr<Process*> p = StartWorker(config.token); !p.ok()) return p.status();
    }
    return absl::OkStatus();
  }

  // pumatune `args` with --addr of the coordinator.
  CliRun Run(std::vector<std::string> args) {
    absl::StatusOr<CliRun> run = RunCli(std::move(args));
    EXPECT_TRUE(run.ok()) << run.status();
    return run.ok() ? *std::move(run) : CliRun{};
  }

  nlohmann::json RunJson(std::vector<std::string> args) {
    const CliRun run = Run(std::move(args));
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return nlohmann::json::parse(run.out, nullptr, /*allow_exceptions=*/false);
  }

  // Starts pumatune `args` (no --addr added) with `env` ("NAME=VALUE") in its environment: the
  // harness passes no PUMATUNE_* variable on, so this goes through env(1).
  Process* StartCliWithEnv(const std::vector<std::string>& env,
                           const std::vector<std::string>& args) {
    std::vector<std::string> argv = env;
    argv.push_back(PUMATUNE_BINARY);
    argv.insert(argv.end(), args.begin(), args.end());
    absl::StatusOr<std::unique_ptr<Process>> p =
        Process::Start("/usr/bin/env", argv, absl::StrCat(dir(), "/own-", clis_.size(), "-cli"));
    EXPECT_TRUE(p.ok()) << p.status();
    if (!p.ok()) return nullptr;
    clis_.push_back(*std::move(p));
    return clis_.back().get();
  }

  // Starts pumatune `args` with --addr of the coordinator, without waiting for it.
  Process* StartCli(std::vector<std::string> args) {
    args.push_back("--addr=" + client_address());
    return StartCliWithEnv({}, args);
  }

  // What `p` did, once it has ended (within `timeout`).
  static CliRun Finish(Process* p, absl::Duration timeout = kCliTimeout) {
    CliRun run;
    if (p == nullptr) return run;
    const std::optional<int> status = p->WaitExit(timeout);
    EXPECT_TRUE(status.has_value()) << p->name() << " did not end";
    if (status && WIFEXITED(*status)) run.exit_code = WEXITSTATUS(*status);
    run.out = p->Stdout();
    run.err = p->Stderr();
    return run;
  }

  CliRun RunWithEnv(const std::vector<std::string>& env, const std::vector<std::string>& args) {
    return Finish(StartCliWithEnv(env, args));
  }

  // Waits for `text` in the coordinator's stderr.
  absl::Status WaitForCoordinatorStderr(absl::string_view text, absl::Duration timeout) {
    const absl::Time end = absl::Now() + timeout;
    while (!absl::StrContains(coordinator().Stderr(), text)) {
      if (absl::Now() >= end) {
        return absl::DeadlineExceededError(absl::StrCat(
            "the coordinator did not print '", text, "' within ", absl::FormatDuration(timeout)));
      }
      absl::SleepFor(absl::Milliseconds(10));
    }
    return absl::OkStatus();
  }

  // Follows WatchJob until job `id` is RUNNING (without a worker it stays so).
  absl::Status WaitForRunning(int64_t id, absl::Duration timeout = kStartTimeout) {
    CoordinatorClient client = Client();
    cli::ServerStream<v1::WatchJobResponse> stream = client.WatchJob(id, absl::Now() + timeout);
    v1::WatchJobResponse response;
    while (stream.Read(response)) {
      const v1::JobState state = response.has_snapshot() ? response.snapshot().state()
                                 : response.event().kind() == v1::JOB_EVENT_KIND_STATE
                                     ? response.event().state()
                                     : v1::JOB_STATE_UNSPECIFIED;
      if (state == v1::JOB_STATE_RUNNING) {
        stream.Cancel();
        stream.Finish().IgnoreError();
        return absl::OkStatus();
      }
      if (IsFinal(state)) break;
    }
    if (absl::Status status = stream.Finish(); !status.ok()) return status;
    return absl::FailedPreconditionError(absl::StrCat("job ", id, " ended without running"));
  }

  std::string Write(const std::string& name, const std::string& text) {
    std::string path = absl::StrCat(dir(), "/", name);
    std::ofstream(path) << text;
    return path;
  }

  std::vector<std::unique_ptr<Process>> clis_;
};

TEST_F(JobCommands, EveryCommandHasHelpAndExitsZero) {
  for (const std::string command :
       {"submit", "watch", "jobs", "show", "history", "best", "cancel", "health"}) {
    const CliRun c = RunWithEnv({}, {command, "--help"});
    EXPECT_EQ(c.exit_code, 0) << command;
    EXPECT_NE(c.out.find("Usage: pumatune " + command), std::string::npos) << c.out;
    EXPECT_NE(c.out.find("--addr"), std::string::npos) << command;
    EXPECT_NE(c.out.find("--json"), std::string::npos) << command;
  }
}

TEST_F(JobCommands, NothingListeningExitsOne) {
  for (std::vector<std::string> args : std::vector<std::vector<std::string>>{
           {"jobs"}, {"show", "1"}, {"health"}, {"submit", "--preset", "paper"}, {"watch", "1"}}) {
    const std::string command = args.front();
    args.insert(args.end(), {"--addr", "127.0.0.1:1"});
    const CliRun c = RunWithEnv({}, args);
    EXPECT_EQ(c.exit_code, 1) << command;
    EXPECT_NE(c.err.find("cannot reach the coordinator at 127.0.0.1:1"), std::string::npos)
        << c.err;
  }
}

TEST_F(JobCommands, AddressFromTheEnvironment) {
  CliRun c = RunWithEnv({"PUMATUNE_ADDR=127.0.0.1:1"}, {"jobs"});
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("cannot reach the coordinator at 127.0.0.1:1"), std::string::npos) << c.err;

  ASSERT_OK(StartCluster(0));
  ASSERT_OK(Client().Submit(BenchmarkJob(1, 2, 1, 10)).status());
  c = RunWithEnv({"PUMATUNE_ADDR=" + client_address()}, {"jobs", "--json"});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(Ids(nlohmann::json::parse(c.out)), std::vector<std::string>{"1"}) << c.out;
}

TEST_F(JobCommands, HealthServingThenNotAfterSigterm) {
  ASSERT_OK(StartCluster(0));
  CliRun c = Run({"health"});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(c.out, "SERVING\n");
  EXPECT_EQ(RunJson({"health", "--json"}), nlohmann::json({{"status", "SERVING"}}));

  // Once the coordinator has taken the signal it is NOT_SERVING, then gone.
  coordinator().Signal(SIGTERM);
  ASSERT_OK(WaitForCoordinatorStderr("shutting down", kStopTimeout));
  c = Run({"health"});
  EXPECT_EQ(c.exit_code, 1) << c.out << c.err;
  EXPECT_TRUE(c.out == "NOT_SERVING\n" ||
              absl::StrContains(c.err, "cannot reach the coordinator at " + client_address()))
      << c.out << c.err;

  const std::optional<int> status = coordinator().WaitExit(kStopTimeout);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(DescribeWaitStatus(*status), "exit 0");
  c = Run({"health"});
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("cannot reach the coordinator at " + client_address()), std::string::npos)
      << c.err;
}

TEST_F(JobCommands, SubmitPresetPrintsTheId) {
  ASSERT_OK(StartCluster(0));
  CliRun c = Run({"submit", "--preset", "paper"});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(c.out, "1\n");
  c = Run({"submit", "--preset", "paper"});
  EXPECT_EQ(c.out, "2\n");

  ASSERT_OK_AND_ASSIGN(const v1::Job job, Client().GetJob(1));
  EXPECT_EQ(job.spec().name(), "paper");
  EXPECT_EQ(job.spec().ga().islands(), 1u);
  EXPECT_EQ(job.spec().ga().population_size(), 70u);
  EXPECT_EQ(job.spec().stopping().generations(), 20u);
}

TEST_F(JobCommands, SubmitJsonIsTheStoredJobWithOverrides) {
  ASSERT_OK(StartCluster(0));
  const CliRun c = Run({"submit", "--preset", "default", "--seed", "9", "--generations", "3",
                        "--max-evaluations", "30", "--name", "n", "--json"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const nlohmann::json job = nlohmann::json::parse(c.out);
  EXPECT_EQ(job["id"], "1");  // int64 as a string, as the protobuf JSON mapping has it
  EXPECT_EQ(job["spec"]["name"], "n");
  EXPECT_EQ(job["spec"]["seed"], "9");
  EXPECT_EQ(job["spec"]["ga"]["islands"], 1);
  EXPECT_EQ(job["spec"]["ga"]["population_size"], 14);
  EXPECT_EQ(job["spec"]["stopping"]["generations"], 3);
  EXPECT_EQ(job["spec"]["stopping"]["max_evaluations"], "30");  // uint64 as a string
  EXPECT_EQ(job["spec"]["mrac"]["model"], "puma560-akb");

  // The printed Job is the one the coordinator stored.
  v1::Job printed;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(c.out, &printed).ok()) << c.out;
  ASSERT_OK_AND_ASSIGN(const v1::Job stored, Client().GetJob(1));
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(printed.spec(), stored.spec()))
      << printed.spec().DebugString() << "\nvs stored\n"
      << stored.spec().DebugString();
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(printed.created_at(),
                                                                 stored.created_at()));
  // Submitted, and perhaps already started.
  EXPECT_TRUE(printed.state() == v1::JOB_STATE_QUEUED || printed.state() == v1::JOB_STATE_RUNNING)
      << v1::JobState_Name(printed.state());
}

TEST_F(JobCommands, SubmitJobFile) {
  ASSERT_OK(StartCluster(0));
  const std::string path = Write("bench_job.json", R"({"name": "sphere",
      "benchmark": {"function": "BENCHMARK_FUNCTION_SPHERE"},
      "ga": {"islands": 2, "populationSize": 10}, "seed": 5})");
  const nlohmann::json job = RunJson({"submit", path, "--json"});
  EXPECT_EQ(job["spec"]["benchmark"]["function"], "BENCHMARK_FUNCTION_SPHERE");
  EXPECT_EQ(job["spec"]["seed"], "5");

  ASSERT_OK_AND_ASSIGN(const v1::Job stored, Client().GetJob(1));
  EXPECT_EQ(stored.spec().name(), "sphere");
  EXPECT_EQ(stored.spec().benchmark().function(), v1::BENCHMARK_FUNCTION_SPHERE);
  EXPECT_EQ(stored.spec().ga().islands(), 2u);
  EXPECT_EQ(stored.spec().ga().population_size(), 10u);
  EXPECT_EQ(stored.spec().seed(), 5u);
}

TEST_F(JobCommands, SubmitBadInputExitsTwoNamingTheField) {
  ASSERT_OK(StartCluster(0));
  const std::string typo = Write("typo_job.json", R"({"ga": {"islandz": 2}})");
  const std::string broken = Write("broken_job.json", "{\"ga\": {\"islands\": 2}");
  const std::string no_problem = Write("no_problem_job.json", R"({"ga": {"islands": 2}})");
  const std::string big = Write("big_job.json", R"({"benchmark":
      {"function": "BENCHMARK_FUNCTION_SPHERE"}, "ga": {"islands": 65}})");
  const std::string tiny = Write("tiny_job.json", R"({"benchmark":
      {"function": "BENCHMARK_FUNCTION_SPHERE"}, "ga": {"populationSize": 1}})");
  for (const auto& [args, message] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"submit"}, "expected a job file (FILE.json) or --preset paper|default"},
           {{"submit", "--preset", "huge"}, "--preset: unknown preset 'huge'"},
           {{"submit", typo}, "islandz"},
           {{"submit", broken}, "malformed JSON"},
           {{"submit", "--preset", "paper", typo}, "excludes"},
           // Rejected by the coordinator (INVALID_ARGUMENT), whose message names the field.
           {{"submit", no_problem}, "spec.problem: set one of mrac, benchmark or path"},
           {{"submit", big}, "spec.ga.islands: must be at most 64, got 65"},
           {{"submit", tiny}, "spec.ga.population_size: must be in [2, "},
           {{"submit", "--preset", "paper", "--seed-from", "x"},
            "--seed-from: expected a job id (a positive integer), got 'x'"},
           {{"submit", "--preset", "paper", "--seed-best", "3"},
            "--seed-best requires --seed-from"},
           {{"submit", "--preset", "paper", "--seed-from", "5"},
            "spec.seed_from.job_id: no job 5"}}) {
    const CliRun c = Run(args);
    EXPECT_EQ(c.exit_code, 2) << message;
    EXPECT_NE(c.err.find(message), std::string::npos) << c.err;
  }
  ASSERT_OK_AND_ASSIGN(const std::vector<v1::Job> jobs, Client().ListAllJobs());
  EXPECT_TRUE(jobs.empty());
}

TEST_F(JobCommands, SubmitSeedFromOverridesTheFileAndShowTellsTheSeed) {
  ASSERT_OK(StartCluster(1));
  ASSERT_OK_AND_ASSIGN(const v1::Job source, Client().Submit(BenchmarkJob(5, 2, 2, 10)));
  ASSERT_OK_AND_ASSIGN(const v1::Job end, Client().WaitForEnd(source.id(), kJobTimeout));
  ASSERT_EQ(end.state(), v1::JOB_STATE_SUCCEEDED) << end.reason();
  // Rastrigin-10 as the source, on 3 islands of 10, seeded from the source's 3 best.
  const std::string path = Write("seeded_job.json", R"({"name": "seeded",
      "benchmark": {"function": "BENCHMARK_FUNCTION_RASTRIGIN", "dimension": 10},
      "ga": {"islands": 3, "populationSize": 10}, "stopping": {"generations": 1}, "seed": 5,
      "seedFrom": {"jobId": "1", "kind": "SEED_KIND_BEST", "count": 3}})");

  const nlohmann::json from_file = RunJson({"submit", path, "--json"});
  EXPECT_EQ(from_file["spec"]["seed_from"]["job_id"], "1");
  EXPECT_EQ(from_file["spec"]["seed_from"]["kind"], "SEED_KIND_BEST");
  EXPECT_EQ(from_file["spec"]["seed_from"]["count"], 3);
  // --seed-from replaces the file's seed_from: the whole final population, 20 rows.
  const nlohmann::json population = RunJson({"submit", path, "--seed-from", "1", "--json"});
  EXPECT_EQ(population["spec"]["seed_from"]["kind"], "SEED_KIND_FINAL_POPULATION");
  EXPECT_EQ(population["spec"]["seed_from"]["count"], 20);
  const nlohmann::json best =
      RunJson({"submit", path, "--seed-from", "1", "--seed-best", "7", "--json"});
  EXPECT_EQ(best["spec"]["seed_from"]["kind"], "SEED_KIND_BEST");
  EXPECT_EQ(best["spec"]["seed_from"]["count"], 7);

  for (const auto& [job, seeded] : std::vector<std::pair<std::string, std::string>>{
           {"2", "seeded from job 1's 3 best"},
           {"3", "seeded from job 1's final population (20 rows)"},
           {"4", "seeded from job 1's 7 best"}}) {
    const CliRun c = Run({"show", job});
    EXPECT_EQ(c.exit_code, 0) << c.err;
    EXPECT_NE(c.out.find("seed        5, " + seeded + "\n"), std::string::npos) << c.out;
  }
  // The paper preset tunes the MRAC genes, not Rastrigin's.
  const CliRun mrac = Run({"submit", "--preset", "paper", "--seed-from", "1"});
  EXPECT_EQ(mrac.exit_code, 2);
  EXPECT_NE(mrac.err.find("spec.seed_from.job_id: job 1 is a benchmark job, this job an MRAC "
                          "tuning job"),
            std::string::npos)
      << mrac.err;
}

TEST_F(JobCommands, SubmitAndWatchToTheEnd) {
  ASSERT_OK(StartCluster(0));
  Process* cli = StartCli({"submit", "--preset", "paper", "--generations", "2", "--watch"});
  ASSERT_NE(cli, nullptr);
  // The view of the job before any generation, then the workers that run it.
  ASSERT_OK(cli->WaitForLine("job 1 ", kStartTimeout).status());
  ASSERT_OK(StartWorker().status());
  ASSERT_OK(StartWorker().status());
  const CliRun c = Finish(cli, kJobTimeout);
  EXPECT_EQ(c.exit_code, 0) << c.err;

  const std::vector<std::string> lines = Lines(c.out);
  ASSERT_GE(lines.size(), 4u) << c.out;
  EXPECT_EQ(lines[0], "1");
  // The snapshot, taken when the job had been queued or had just started; a queued job's start
  // is a line of its own.
  const bool queued = lines[1] == "job 1 QUEUED  [------------------------------]  -/2  ETA -";
  EXPECT_TRUE(queued || lines[1] == "job 1 RUNNING  [------------------------------]  -/2  ETA -")
      << lines[1];
  if (queued) {
    EXPECT_NE(c.out.find("\njob 1 RUNNING: started\n"), std::string::npos) << c.out;
  }
  ASSERT_OK_AND_ASSIGN(const v1::Job end, Client().GetJob(1));
  EXPECT_EQ(end.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(lines.back(), "job 1 SUCCEEDED: " + end.reason());
  EXPECT_EQ(c.out.find("\x1b["), std::string::npos);  // not a terminal: no cursor movement

  // Then one line per generation, no table: the evaluations so far, the job's best so far as
  // an MRAC job's fitness reads (client/output/fitness_text.h), and the ETA.
  ASSERT_OK_AND_ASSIGN(const v1::GetGenerationsResponse history, Client().GetGenerations(1));
  ASSERT_EQ(history.generations_size(), 3);
  std::vector<std::string> generations;
  for (const std::string& line : lines) {
    if (absl::StartsWith(line, "job 1 generation ")) generations.push_back(line);
  }
  ASSERT_EQ(generations.size(), 3u) << c.out;
  uint64_t evaluations = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int g = 0; g < 3; ++g) {
    evaluations += history.generations(g).evaluations();
    for (const v1::IslandStats& island : history.generations(g).islands()) {
      best = std::min(best, island.best());
    }
    const std::string prefix = absl::StrFormat(
        "job 1 generation %d/2  evaluations %d  best %s%s  ETA ", g, evaluations,
        cli::FormatFitness(best, true), cli::HardViolation(best) ? "" : " (feasible)");
    EXPECT_TRUE(absl::StartsWith(generations[g], prefix)) << generations[g] << "\n" << prefix;
  }
  EXPECT_TRUE(absl::EndsWith(generations[0], "ETA -")) << generations[0];
  EXPECT_TRUE(absl::EndsWith(generations[2], "ETA 0:00")) << generations[2];
}

// A multi-objective MRAC job: its front as a table, CSV and JSON that agree with the RPC, and
// `best --pick` writing the picked point's gains as a gains file that `simulate` reads back to
// the same J.
TEST_F(JobCommands, ParetoAndBestPickOfAMultiObjectiveJob) {
  ASSERT_OK(StartCluster(2));
  const std::string spec = Write("nsga2_job.json", R"({"name": "j-vs-effort", "mrac": {},
      "ga": {"islands": 1, "populationSize": 8, "algorithms": ["ISLAND_ALGORITHM_NSGA2"],
             "objectives": ["J", "effort"]},
      "stopping": {"generations": 3}, "seed": 4})");
  ASSERT_EQ(Run({"submit", spec, "--watch"}).exit_code, 0);
  v1::GetParetoFrontRequest request;
  request.set_job_id(1);
  ASSERT_OK_AND_ASSIGN(const v1::GetParetoFrontResponse front, Client().GetParetoFront(request));
  ASSERT_GE(front.points_size(), 1);

  const CliRun table = Run({"pareto", "1"});
  ASSERT_EQ(table.exit_code, 0) << table.err;
  const std::vector<std::string> lines = Lines(table.out);
  ASSERT_EQ(lines.size(), 2u + front.points_size()) << table.out;
  EXPECT_EQ(lines[0], absl::StrCat("job 1, generation 3: ", front.points_size(),
                                   " points on the Pareto front of J, effort; * marks the knee "
                                   "pick"));
  EXPECT_EQ(Words(lines[1]),
            (std::vector<std::string>{"island", "born", "J", "effort", "fitness"}));
  const std::vector<std::string> picked = Words(lines[2 + front.picked()]);
  ASSERT_EQ(picked.size(), 6u) << lines[2 + front.picked()];
  EXPECT_EQ(picked[0], "*");
  ExpectSixDigits(picked[3], front.points(front.picked()).objectives(0));

  const CliRun csv = Run({"pareto", "1", "--csv"});
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  const std::vector<std::string> rows = Lines(csv.out);
  ASSERT_EQ(rows.size(), 1u + front.points_size());
  EXPECT_TRUE(absl::StartsWith(rows[0], "picked,id,island,fitness,violation,J,effort,Kp1,"))
      << rows[0];
  const std::vector<std::string> first = absl::StrSplit(rows[1], ',');
  ASSERT_EQ(first.size(), 5u + 2 + 35);
  EXPECT_EQ(std::stod(first[5]), front.points(0).objectives(0));  // round-trip precision
  EXPECT_EQ(std::stod(first[7]), front.points(0).gains(0));

  const nlohmann::json json = RunJson({"pareto", "1", "--json", "--pick", "0,1"});
  EXPECT_EQ(json["pick"], "weights 0, 1");
  EXPECT_EQ(json["points"].size(), static_cast<size_t>(front.points_size()));
  EXPECT_EQ(json["picked"], front.points_size() - 1);  // the least effort
  EXPECT_EQ(json["points"][0]["objectives"]["J"].get<double>(), front.points(0).objectives(0));

  const std::string gains = absl::StrCat(dir(), "/knee.json");
  const CliRun best = Run({"best", "1", "--pick", "knee", "-o", gains});
  ASSERT_EQ(best.exit_code, 0) << best.err;
  EXPECT_TRUE(absl::StartsWith(best.out, "job 1: the knee pick of the Pareto front, fitness "))
      << best.out;
  const nlohmann::json file = nlohmann::json::parse(ReadFile(gains));
  EXPECT_EQ(file["pick"], "knee");
  const v1::ParetoPoint& knee = front.points(front.picked());
  EXPECT_EQ(file["objectives"]["J"].get<double>(), knee.objectives(0));
  EXPECT_EQ(file["genes"]["Kp1"].get<double>(), knee.gains(0));
  // simulate runs in process and takes no --addr.
  const CliRun simulated =
      Finish(StartCliWithEnv({}, {"simulate", "--gains", gains, "--scenario", "step", "--json"}),
             kCliTimeout);
  ASSERT_EQ(simulated.exit_code, 0) << simulated.err;
  EXPECT_NEAR(nlohmann::json::parse(simulated.out)["J"].get<double>(), knee.objectives(0),
              1e-9 * knee.objectives(0));

  const CliRun bad = Run({"best", "1", "--pick", "1,x"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--pick: expected knee or comma-separated weights >= 0, got '1,x'"),
            std::string::npos)
      << bad.err;
  const CliRun count = Run({"pareto", "1", "--pick", "1,1,1"});
  EXPECT_EQ(count.exit_code, 2);
  EXPECT_NE(count.err.find("pick_weights: one weight per objective (2) or none, got 3"),
            std::string::npos)
      << count.err;
}

TEST_F(JobCommands, WatchOfACancelledJobExitsOne) {
  ASSERT_OK(StartCluster(0));
  ASSERT_OK_AND_ASSIGN(const v1::Job job, Client().Submit(MracJob(1, 500, 1, 20)));
  Process* watch = StartCli({"watch", absl::StrCat(job.id())});
  ASSERT_NE(watch, nullptr);
  ASSERT_OK(watch->WaitForLine(absl::StrCat("job ", job.id(), " "), kStartTimeout).status());
  ASSERT_OK(Client().Cancel(job.id()).status());
  const CliRun c = Finish(watch);
  EXPECT_EQ(c.exit_code, 1) << c.out;
  EXPECT_NE(c.err.find(absl::StrCat("job ", job.id(), " ended CANCELLED: cancelled by client")),
            std::string::npos)
      << c.err;
  // Watching it again: its snapshot alone, and the same exit.
  const CliRun again = Run({"watch", absl::StrCat(job.id())});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("ended CANCELLED"), std::string::npos) << again.err;
}

TEST_F(JobCommands, WatchJsonIsOneObjectPerMessage) {
  ASSERT_OK(StartCluster(0));
  ASSERT_OK_AND_ASSIGN(const v1::Job job, Client().Submit(BenchmarkJob(3, 3, 2, 10)));
  Process* watch = StartCli({"watch", absl::StrCat(job.id()), "--json"});
  ASSERT_NE(watch, nullptr);
  ASSERT_OK(watch->WaitForLine("{\"snapshot\":", kStartTimeout).status());
  ASSERT_OK(StartWorker().status());
  const CliRun c = Finish(watch, kJobTimeout);
  EXPECT_EQ(c.exit_code, 0) << c.err;

  const std::vector<std::string> lines = Lines(c.out);
  ASSERT_GE(lines.size(), 2u) << c.out;
  std::vector<nlohmann::json> messages;
  for (const std::string& line : lines) {
    messages.push_back(nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false));
    ASSERT_TRUE(messages.back().is_object()) << line;
    ASSERT_EQ(messages.back().size(), 1u) << line;
  }
  const nlohmann::json& snapshot = messages.front()["snapshot"];
  EXPECT_EQ(snapshot["id"], absl::StrCat(job.id()));
  EXPECT_TRUE(snapshot["state"] == "JOB_STATE_QUEUED" || snapshot["state"] == "JOB_STATE_RUNNING")
      << snapshot["state"];

  // Then events, in order: each committed generation as stored, and SUCCEEDED last.
  ASSERT_OK_AND_ASSIGN(const v1::GetGenerationsResponse history, Client().GetGenerations(job.id()));
  ASSERT_EQ(history.generations_size(), 4);
  std::vector<nlohmann::json> generations;
  uint64_t last_seq = 0;
  for (size_t i = 1; i < messages.size(); ++i) {
    ASSERT_TRUE(messages[i].contains("event")) << lines[i];
    const nlohmann::json& event = messages[i]["event"];
    const uint64_t seq = std::stoull(event["seq"].get<std::string>());
    EXPECT_GT(seq, last_seq);
    last_seq = seq;
    if (event["kind"] == "JOB_EVENT_KIND_GENERATION") generations.push_back(event["generation"]);
  }
  ASSERT_EQ(generations.size(), 4u) << c.out;
  for (int g = 0; g < 4; ++g) {
    EXPECT_EQ(generations[g].value("generation", 0), g);
    ASSERT_EQ(generations[g]["islands"].size(), 2u);
    for (int i = 0; i < 2; ++i) {
      EXPECT_DOUBLE_EQ(generations[g]["islands"][i]["best"].get<double>(),
                       history.generations(g).islands(i).best());
    }
  }
  const nlohmann::json& end = messages.back()["event"];
  EXPECT_EQ(end["kind"], "JOB_EVENT_KIND_STATE");
  EXPECT_EQ(end["state"], "JOB_STATE_SUCCEEDED");
}

TEST_F(JobCommands, JobsListsNewestFirstWithFiltersAndLimit) {
  ASSERT_OK(StartCluster(0));
  ASSERT_EQ(Run({"submit", "--preset", "paper"}).exit_code, 0);
  ASSERT_EQ(Run({"submit", "--preset", "paper"}).exit_code, 0);
  ASSERT_EQ(Run({"submit", "--preset", "paper", "--name", "other"}).exit_code, 0);
  ASSERT_EQ(Run({"cancel", "2"}).exit_code, 0);
  // Without a worker, jobs 1 and 3 stay RUNNING once they are.
  ASSERT_OK(WaitForRunning(1));
  ASSERT_OK(WaitForRunning(3));
  ASSERT_OK_AND_ASSIGN(const std::vector<v1::Job> stored, Client().ListAllJobs());
  ASSERT_EQ(stored.size(), 3u);

  const nlohmann::json all = RunJson({"jobs", "--json"});
  EXPECT_EQ(Ids(all), (std::vector<std::string>{"3", "2", "1"}));
  for (size_t i = 0; i < stored.size() && i < all["jobs"].size(); ++i) {
    EXPECT_EQ(all["jobs"][i]["id"], absl::StrCat(stored[i].id()));
    EXPECT_EQ(all["jobs"][i]["state"], v1::JobState_Name(stored[i].state()));
  }
  EXPECT_EQ(Ids(RunJson({"jobs", "--limit", "2", "--json"})), (std::vector<std::string>{"3", "2"}));
  EXPECT_EQ(Ids(RunJson({"jobs", "--limit", "0", "--json"})),
            (std::vector<std::string>{"3", "2", "1"}));
  EXPECT_EQ(Ids(RunJson({"jobs", "--state", "cancelled", "--json"})),
            std::vector<std::string>{"2"});
  EXPECT_EQ(Ids(RunJson({"jobs", "--state", "running", "--json"})),
            (std::vector<std::string>{"3", "1"}));
  EXPECT_TRUE(RunJson({"jobs", "--state", "queued", "--json"})["jobs"].empty());
  EXPECT_EQ(Ids(RunJson({"jobs", "--name", "other", "--json"})), std::vector<std::string>{"3"});
  EXPECT_EQ(Ids(RunJson({"jobs", "--name", "paper", "--limit", "1", "--json"})),
            std::vector<std::string>{"2"});
  EXPECT_EQ(Ids(RunJson({"jobs", "--name", "paper", "--state", "cancelled", "--json"})),
            std::vector<std::string>{"2"});
  EXPECT_TRUE(RunJson({"jobs", "--name", "nobody", "--json"})["jobs"].empty());

  const CliRun table = Run({"jobs"});
  EXPECT_EQ(table.exit_code, 0) << table.err;
  const std::vector<std::string> lines = Lines(table.out);
  ASSERT_EQ(lines.size(), 4u) << table.out;
  EXPECT_EQ(Words(lines[0]), (std::vector<std::string>{"id", "name", "state", "generation", "best",
                                                       "created", "(UTC)"}));
  const std::string created =
      absl::FormatTime("%Y-%m-%d %H:%M:%S", absl::FromUnixSeconds(stored[1].created_at().seconds()),
                       absl::UTCTimeZone());
  EXPECT_EQ(Words(lines[2]), Words(absl::StrCat("2 paper CANCELLED -/20 - ", created)));
  EXPECT_EQ(Words(lines[1])[1], "other");

  const CliRun bad = Run({"jobs", "--state", "done"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--state: unknown state 'done'"), std::string::npos) << bad.err;
}

TEST_F(JobCommands, ShowAndUnknownJobs) {
  ASSERT_OK(StartCluster(0));
  ASSERT_EQ(Run({"submit", "--preset", "default"}).exit_code, 0);
  ASSERT_OK(WaitForRunning(1));  // Then it stays so, without a worker.
  const CliRun c = Run({"show", "1"});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find("job 1 \"default\""), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("1 island × 14; islands cmaes"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("clipped to the bounds); then a pattern-search polish with 25 %"),
            std::string::npos)
      << c.out;
  EXPECT_NE(c.out.find("at most 4000 evaluations"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("peak |tau| <= 0.95 tau_max, overshoot <= 5 %"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("on nominal and payload 2.5 kg at (0, 0, 0.05) m (worst case)"),
            std::string::npos)
      << c.out;
  EXPECT_NE(c.out.find("adaptation sigma 0.1/s, projection, anti-windup"), std::string::npos)
      << c.out;
  EXPECT_NE(c.out.find("generation  -/285"), std::string::npos) << c.out;
  const nlohmann::json shown = RunJson({"show", "1", "--json"});
  EXPECT_EQ(shown["id"], "1");
  EXPECT_EQ(shown["spec"]["ga"]["islands"], 1);
  ASSERT_OK_AND_ASSIGN(const v1::Job stored, Client().GetJob(1));
  EXPECT_EQ(shown["state"], v1::JobState_Name(stored.state()));

  for (const std::string command : {"show", "history", "best", "cancel", "watch"}) {
    const CliRun missing = Run({command, "99"});
    EXPECT_EQ(missing.exit_code, 1) << command;
    EXPECT_NE(missing.err.find("no job '99'"), std::string::npos) << missing.err;
    const CliRun bad = Run({command, "x"});
    EXPECT_EQ(bad.exit_code, 2) << command;
    EXPECT_NE(bad.err.find("JOB: expected a job id"), std::string::npos) << bad.err;
  }
}

TEST_F(JobCommands, HistoryCsvJsonAndTableMatchTheStoredGenerations) {
  ASSERT_OK(StartCluster(1));
  ASSERT_OK_AND_ASSIGN(const v1::Job job, Client().Submit(BenchmarkJob(5, 3, 2, 10)));
  ASSERT_OK_AND_ASSIGN(const v1::Job end, Client().WaitForEnd(job.id(), kJobTimeout));
  ASSERT_EQ(end.state(), v1::JOB_STATE_SUCCEEDED) << end.reason();
  ASSERT_OK_AND_ASSIGN(const v1::GetGenerationsResponse history, Client().GetGenerations(job.id()));
  ASSERT_EQ(history.generations_size(), 4);
  const std::string id = absl::StrCat(job.id());

  const CliRun csv = Run({"history", id, "--csv"});
  EXPECT_EQ(csv.exit_code, 0) << csv.err;
  const std::vector<std::string> lines = Lines(csv.out);
  ASSERT_EQ(lines.size(), 9u) << csv.out;  // header, 4 generations × 2 islands
  EXPECT_EQ(lines[0], "generation,island,best,mean,worst,std,evaluations,wall_time_s");
  const nlohmann::json json = RunJson({"history", id, "--json"});
  EXPECT_EQ(json["job"], job.id());
  ASSERT_EQ(json["rows"].size(), 8u);
  const std::vector<std::string> table = Lines(Run({"history", id}).out);
  ASSERT_EQ(table.size(), 9u);
  EXPECT_EQ(Words(table[0]),
            (std::vector<std::string>{"generation", "island", "best", "mean", "worst", "std",
                                      "evaluations", "wall_time_s"}));

  for (int g = 0, row = 0; g < 4; ++g) {
    for (int i = 0; i < 2; ++i, ++row) {
      SCOPED_TRACE(absl::StrCat("generation ", g, " island ", i));
      const v1::IslandStats& s = history.generations(g).islands(i);
      // CSV and JSON round-trip the doubles.
      const std::vector<std::string> f = absl::StrSplit(lines[row + 1], ',');
      ASSERT_EQ(f.size(), 8u) << lines[row + 1];
      EXPECT_EQ(f[0], absl::StrCat(g));
      EXPECT_EQ(f[1], absl::StrCat(s.island()));
      EXPECT_EQ(std::stod(f[2]), s.best());
      EXPECT_EQ(std::stod(f[3]), s.mean());
      EXPECT_EQ(std::stod(f[4]), s.worst());
      EXPECT_EQ(std::stod(f[5]), s.std());
      EXPECT_EQ(f[6], absl::StrCat(s.evaluations()));
      EXPECT_EQ(std::stod(f[7]), s.wall_time_s());

      const nlohmann::json& r = json["rows"][row];
      EXPECT_EQ(r["generation"], g);
      EXPECT_EQ(r["island"], s.island());
      EXPECT_EQ(r["best"], s.best());
      EXPECT_EQ(r["mean"], s.mean());
      EXPECT_EQ(r["worst"], s.worst());
      EXPECT_EQ(r["std"], s.std());
      EXPECT_EQ(r["evaluations"], s.evaluations());
      EXPECT_EQ(r["wall_time_s"], s.wall_time_s());

      const std::vector<std::string> t = Words(table[row + 1]);
      ASSERT_EQ(t.size(), 8u) << table[row + 1];
      EXPECT_EQ(t[0], absl::StrCat(g));
      ExpectSixDigits(t[2], s.best());
      ExpectSixDigits(t[3], s.mean());
      ExpectSixDigits(t[4], s.worst());
      ExpectSixDigits(t[5], s.std());
      EXPECT_EQ(t[6], absl::StrCat(s.evaluations()));
    }
  }
}

TEST_F(JobCommands, BestWritesAGainsFileThatSimulateReads) {
  ASSERT_OK(StartCluster(2));
  ASSERT_EQ(Run({"submit", "--preset", "paper", "--generations", "2"}).exit_code, 0);
  ASSERT_OK_AND_ASSIGN(const v1::Job end, Client().WaitForEnd(1, kJobTimeout));
  ASSERT_EQ(end.state(), v1::JOB_STATE_SUCCEEDED) << end.reason();
  ASSERT_OK_AND_ASSIGN(const v1::GetBestResponse best, Client().GetBest(1));

  const std::string path = absl::StrCat(dir(), "/best_1.json");
  const CliRun c = Run({"best", "1", "-o", path});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find(absl::StrFormat("job 1: best fitness %g (generation %d, island %d)",
                                       best.best().fitness(), best.best().generation(),
                                       best.best().island())),
            std::string::npos)
      << c.out;

  std::ifstream in(path);
  const nlohmann::json file = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  ASSERT_TRUE(file.is_object()) << path;
  EXPECT_EQ(file["job"], 1);
  EXPECT_EQ(file["fitness"], best.best().fitness());
  EXPECT_EQ(file["generation"], best.best().generation());
  EXPECT_EQ(file["island"], best.best().island());
  EXPECT_EQ(file["parameterization"], "diagonal");
  ASSERT_EQ(best.gene_names_size(), 35);
  ASSERT_EQ(file["genes"].size(), 35u);
  for (int i = 0; i < best.gene_names_size(); ++i) {
    EXPECT_DOUBLE_EQ(file["genes"][best.gene_names(i)].get<double>(), best.gains(i))
        << best.gene_names(i);
  }
  EXPECT_EQ(RunJson({"best", "1", "--json"}), file);

  // The preset's scenario is simulate's default: the file's gains score the job's fitness.
  const CliRun simulated = RunWithEnv({}, {"simulate", "--gains", path, "--json"});
  ASSERT_EQ(simulated.exit_code, 0) << simulated.err;
  const nlohmann::json result = nlohmann::json::parse(simulated.out);
  EXPECT_NEAR(result["J"].get<double>(), best.best().fitness(), 1e-6 * best.best().fitness());
}

TEST_F(JobCommands, CancelPrintsTheState) {
  CoordinatorConfig config;
  config.max_running_jobs = 1;  // Job 2 waits in the queue behind job 1.
  ASSERT_OK(StartCluster(0, config));
  ASSERT_EQ(Run({"submit", "--preset", "paper"}).exit_code, 0);
  ASSERT_OK(WaitForRunning(1));
  ASSERT_EQ(Run({"submit", "--preset", "paper"}).exit_code, 0);
  ASSERT_OK_AND_ASSIGN(const v1::Job queued, Client().GetJob(2));
  ASSERT_EQ(queued.state(), v1::JOB_STATE_QUEUED);

  CliRun c = Run({"cancel", "2", "--reason", "enough"});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(c.out, "job 2 CANCELLED\n");
  nlohmann::json job = RunJson({"show", "2", "--json"});
  EXPECT_EQ(job["state"], "JOB_STATE_CANCELLED");
  EXPECT_EQ(job["reason"], "enough");

  // A running job (no worker to run it), and a finished one, which is left as it is.
  c = Run({"cancel", "1"});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(c.out, "job 1 CANCELLED\n");
  ASSERT_OK_AND_ASSIGN(const v1::Job cancelled, Client().GetJob(1));
  EXPECT_EQ(cancelled.state(), v1::JOB_STATE_CANCELLED);
  c = Run({"cancel", "2", "--reason", "again", "--json"});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  job = nlohmann::json::parse(c.out);
  EXPECT_EQ(job["state"], "JOB_STATE_CANCELLED");
  EXPECT_EQ(job["reason"], "enough");
}

// A running job (here waiting for workers) keeps the reason given to cancel.
TEST_F(JobCommands, CancelReasonOfARunningJobIsStored) {
  ASSERT_OK(StartCluster(0));
  ASSERT_EQ(Run({"submit", "--preset", "paper"}).exit_code, 0);
  ASSERT_EQ(Run({"cancel", "1", "--reason", "enough"}).exit_code, 0);
  EXPECT_EQ(RunJson({"show", "1", "--json"})["reason"], "enough");
}

TEST_F(JobCommands, TokenFromTheFlagOrTheEnvironment) {
  CoordinatorConfig config;
  config.token = kToken;
  ASSERT_OK(StartCluster(1, config));
  CliRun c = Run({"jobs"});
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("the coordinator requires a token (--token or PUMATUNE_TOKEN)"),
            std::string::npos)
      << c.err;
  c = Run({"jobs", "--token", "guess"});
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("the coordinator refused the token"), std::string::npos) << c.err;
  c = Run({"jobs", "--token", kToken});
  EXPECT_EQ(c.exit_code, 0) << c.err;

  const std::string addr = "--addr=" + client_address();
  c = RunWithEnv({"PUMATUNE_TOKEN=guess"}, {"jobs", addr});
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("the coordinator refused the token"), std::string::npos) << c.err;
  c = RunWithEnv({absl::StrCat("PUMATUNE_TOKEN=", kToken)},
                 {"submit", "--preset", "paper", "--watch", "--generations", "1", addr});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  ASSERT_OK_AND_ASSIGN(const v1::Job job, Client(kToken).GetJob(1));
  EXPECT_EQ(job.state(), v1::JOB_STATE_SUCCEEDED) << job.reason();
}

}  // namespace
}  // namespace pumatune::integration
