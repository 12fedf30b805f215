// The job commands of the real pumatune binary, against nothing listening and against the
// in-process FakeCoordinator: exit codes, messages and the --json shapes.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "nlohmann/json.hpp"
#include "tests/client/fake_coordinator.h"
#include "tests/client/subprocess.h"

namespace pumatune::cli {
namespace {

using test::Completed;
using test::FakeCoordinator;

std::string TempPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

class JobCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    // The commands must not pick up a developer's settings.
    unsetenv("PUMATUNE_ADDR");
    unsetenv("PUMATUNE_TOKEN");
  }

  // Runs pumatune with `args` and --addr of the fake coordinator.
  Completed Run(std::vector<std::string> args) {
    args.push_back("--addr");
    args.push_back(coordinator_.address());
    return test::RunPumatune(args, ::testing::TempDir());
  }

  nlohmann::json RunJson(const std::vector<std::string>& args) {
    const Completed c = Run(args);
    EXPECT_EQ(c.exit_code, 0) << c.err;
    return nlohmann::json::parse(c.out);
  }

  FakeCoordinator coordinator_;
};

TEST(JobCommandsHelp, EveryCommandHasHelpAndExitsZero) {
  for (const std::string command :
       {"submit", "watch", "jobs", "show", "history", "best", "cancel", "health"}) {
    const Completed c = test::RunPumatune({command, "--help"}, ::testing::TempDir());
    EXPECT_EQ(c.exit_code, 0) << command;
    EXPECT_NE(c.out.find("Usage: pumatune " + command), std::string::npos) << c.out;
    EXPECT_NE(c.out.find("--addr"), std::string::npos) << command;
    EXPECT_NE(c.out.find("--json"), std::string::npos) << command;
  }
}

TEST(JobCommandsUnreachable, NothingListeningExitsOne) {
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"jobs"}, {"show", "1"}, {"health"}, {"submit", "--preset", "paper"}, {"watch", "1"}}) {
    std::vector<std::string> with_addr = args;
    with_addr.insert(with_addr.end(), {"--addr", "127.0.0.1:1"});
    const Completed c = test::RunPumatune(with_addr, ::testing::TempDir());
    EXPECT_EQ(c.exit_code, 1) << args.front();
    EXPECT_NE(c.err.find("cannot reach the coordinator at 127.0.0.1:1"), std::string::npos)
        << c.err;
  }
}

TEST(JobCommandsUnreachable, AddressFromTheEnvironment) {
  setenv("PUMATUNE_ADDR", "127.0.0.1:1", 1);
  const Completed c = test::RunPumatune({"jobs"}, ::testing::TempDir());
  unsetenv("PUMATUNE_ADDR");
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("cannot reach the coordinator at 127.0.0.1:1"), std::string::npos) << c.err;
}

TEST_F(JobCommands, HealthServingAndNotServing) {
  Completed c = Run({"health"});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(c.out, "SERVING\n");
  EXPECT_EQ(RunJson({"health", "--json"}), nlohmann::json({{"status", "SERVING"}}));
  coordinator_.SetServing(false);
  c = Run({"health"});
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_EQ(c.out, "NOT_SERVING\n");
}

TEST_F(JobCommands, SubmitPresetPrintsTheId) {
  const Completed c = Run({"submit", "--preset", "paper"});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(c.out, "1\n");
}

TEST_F(JobCommands, SubmitJsonIsTheStoredJobWithOverrides) {
  const nlohmann::json job = RunJson({"submit", "--preset", "default", "--seed", "9",
                                      "--generations", "3", "--name", "n", "--json"});
  EXPECT_EQ(job["id"], "1");  // int64 as a string, as the protobuf JSON mapping has it
  EXPECT_EQ(job["state"], "JOB_STATE_QUEUED");
  EXPECT_EQ(job["spec"]["name"], "n");
  EXPECT_EQ(job["spec"]["seed"], "9");
  EXPECT_EQ(job["spec"]["ga"]["islands"], 4);
  EXPECT_EQ(job["spec"]["ga"]["population_size"], 70);
  EXPECT_EQ(job["spec"]["stopping"]["generations"], 3);
  EXPECT_EQ(job["spec"]["mrac"]["model"], "puma560-akb");
}

TEST_F(JobCommands, SubmitJobFile) {
  const std::string path = TempPath("bench_job.json");
  WriteText(path, R"({"name": "sphere", "benchmark": {"function": "BENCHMARK_FUNCTION_SPHERE"},
                      "ga": {"islands": 2, "populationSize": 10}, "seed": 5})");
  const nlohmann::json job = RunJson({"submit", path, "--json"});
  EXPECT_EQ(job["spec"]["benchmark"]["function"], "BENCHMARK_FUNCTION_SPHERE");
  EXPECT_EQ(job["spec"]["seed"], "5");
}

TEST_F(JobCommands, SubmitBadInputExitsTwo) {
  WriteText(TempPath("typo_job.json"), R"({"ga": {"islandz": 2}})");
  WriteText(TempPath("broken_job.json"), "{\"ga\": {\"islands\": 2}");
  WriteText(TempPath("big_job.json"), R"({"ga": {"islands": 65}})");
  for (const auto& [args, message] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"submit"}, "expected a job file (FILE.json) or --preset paper|default"},
           {{"submit", "--preset", "huge"}, "--preset: unknown preset 'huge'"},
           {{"submit", TempPath("typo_job.json")}, "islandz"},
           {{"submit", TempPath("broken_job.json")}, "malformed JSON"},
           {{"submit", "--preset", "paper", TempPath("typo_job.json")}, "excludes"},
           // Rejected by the coordinator, whose message names the field.
           {{"submit", TempPath("big_job.json")}, "ga.islands: at most 64, got 65"}}) {
    const Completed c = Run(args);
    EXPECT_EQ(c.exit_code, 2) << message;
    EXPECT_NE(c.err.find(message), std::string::npos) << c.err;
  }
}

TEST_F(JobCommands, SubmitAndWatchToTheEnd) {
  const Completed c = Run({"submit", "--preset", "paper", "--generations", "3", "--watch"});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  const std::vector<std::string> lines = Lines(c.out);
  ASSERT_GE(lines.size(), 3u);
  EXPECT_EQ(lines[0], "1");
  EXPECT_NE(c.out.find("job 1 RUNNING  [------------------------------]  -/3  ETA -"),
            std::string::npos)
      << c.out;
  EXPECT_NE(c.out.find("[##############################]  3/3  ETA 0:00"), std::string::npos)
      << c.out;
  EXPECT_NE(c.out.find("island  best      mean  worst  std"), std::string::npos) << c.out;
  EXPECT_EQ(lines[lines.size() - 2], "1       1.25  0.666667      4  0.5");  // island 1 of 3/3
  EXPECT_NE(c.out.find("job 1 SUCCEEDED: generations"), std::string::npos) << c.out;
  EXPECT_EQ(c.out.find("\x1b["), std::string::npos);  // not a terminal: no cursor movement
}

TEST_F(JobCommands, WatchOfAFailedJobExitsOne) {
  ASSERT_EQ(Run({"submit", "--preset", "paper", "--name", "fail", "--generations", "1"}).exit_code,
            0);
  const Completed c = Run({"watch", "1"});
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("job 1 ended FAILED: a worker reported an error"), std::string::npos)
      << c.err;
}

TEST_F(JobCommands, WatchJsonIsOneObjectPerMessage) {
  ASSERT_EQ(Run({"submit", "--preset", "paper", "--generations", "2"}).exit_code, 0);
  const Completed c = Run({"watch", "1", "--json"});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  const std::vector<std::string> lines = Lines(c.out);
  ASSERT_EQ(lines.size(), 6u);  // snapshot, RUNNING, generations 0..2, SUCCEEDED
  EXPECT_EQ(nlohmann::json::parse(lines[0])["snapshot"]["state"], "JOB_STATE_RUNNING");
  const nlohmann::json generation = nlohmann::json::parse(lines[4])["event"];
  EXPECT_EQ(generation["kind"], "JOB_EVENT_KIND_GENERATION");
  EXPECT_EQ(generation["generation"]["generation"], 2);
  EXPECT_EQ(generation["generation"]["islands"][1]["best"], 1.0 / 3 + 1);
  EXPECT_EQ(nlohmann::json::parse(lines[5])["event"]["state"], "JOB_STATE_SUCCEEDED");
}

TEST_F(JobCommands, JobsListsNewestFirstWithFiltersAndLimit) {
  for (int i = 0; i < 3; ++i) ASSERT_EQ(Run({"submit", "--preset", "paper"}).exit_code, 0);
  ASSERT_EQ(Run({"cancel", "2"}).exit_code, 0);

  const nlohmann::json all = RunJson({"jobs", "--json"});
  ASSERT_EQ(all["jobs"].size(), 3u);
  EXPECT_EQ(all["jobs"][0]["id"], "3");
  // Pages of one job, so that the client follows next_page_token.
  const nlohmann::json two = RunJson({"jobs", "--limit", "2", "--json"});
  ASSERT_EQ(two["jobs"].size(), 2u);
  EXPECT_EQ(two["jobs"][1]["id"], "2");
  const nlohmann::json cancelled = RunJson({"jobs", "--state", "cancelled", "--json"});
  ASSERT_EQ(cancelled["jobs"].size(), 1u);
  EXPECT_EQ(cancelled["jobs"][0]["id"], "2");

  const Completed table = Run({"jobs"});
  EXPECT_EQ(table.exit_code, 0) << table.err;
  const std::vector<std::string> lines = Lines(table.out);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "id   name      state  generation  best        created (UTC)");
  EXPECT_EQ(lines[2], "2   paper  CANCELLED        -/20     -  2027-01-15 08:00:02");

  const Completed bad = Run({"jobs", "--state", "done"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--state: unknown state 'done'"), std::string::npos);
}

TEST_F(JobCommands, ShowAndUnknownJobs) {
  ASSERT_EQ(Run({"submit", "--preset", "default"}).exit_code, 0);
  const Completed c = Run({"show", "1"});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find("job 1 \"default\""), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("4 islands × 70, 10 elites"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("generation  -/20"), std::string::npos) << c.out;
  EXPECT_EQ(RunJson({"show", "1", "--json"})["spec"]["ga"]["islands"], 4);

  for (const std::string command : {"show", "history", "best", "cancel", "watch"}) {
    const Completed missing = Run({command, "99"});
    EXPECT_EQ(missing.exit_code, 1) << command;
    EXPECT_NE(missing.err.find("no job '99'"), std::string::npos) << missing.err;
    const Completed bad = Run({command, "x"});
    EXPECT_EQ(bad.exit_code, 2) << command;
    EXPECT_NE(bad.err.find("JOB: expected a job id"), std::string::npos) << bad.err;
  }
}

TEST_F(JobCommands, HistoryCsvJsonAndTable) {
  ASSERT_EQ(Run({"submit", "--preset", "paper"}).exit_code, 0);
  const Completed csv = Run({"history", "1", "--csv"});
  EXPECT_EQ(csv.exit_code, 0) << csv.err;
  const std::vector<std::string> lines = Lines(csv.out);
  ASSERT_EQ(lines.size(), 7u);  // header, 3 generations × 2 islands
  EXPECT_EQ(lines[0], "generation,island,best,mean,worst,std,evaluations,wall_time_s");
  EXPECT_EQ(lines[6], "2,1,1.3333333333333333,0.66666666666666663,4,0.5,60,0.25");

  const nlohmann::json json = RunJson({"history", "1", "--json"});
  EXPECT_EQ(json["job"], 1);
  ASSERT_EQ(json["rows"].size(), 6u);
  EXPECT_EQ(json["rows"][5]["best"], 1.0 / 3 + 1);
  EXPECT_EQ(json["rows"][5]["evaluations"], 60);

  EXPECT_EQ(Lines(Run({"history", "1"}).out).size(), 7u);
}

TEST_F(JobCommands, BestWritesAGainsFileThatSimulateReads) {
  ASSERT_EQ(Run({"submit", "--preset", "paper"}).exit_code, 0);
  const std::string path = TempPath("best_1.json");
  const Completed c = Run({"best", "1", "-o", path});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find("job 1: best fitness 0.125 (generation 2, island 1)"), std::string::npos)
      << c.out;

  std::ifstream in(path);
  const nlohmann::json file = nlohmann::json::parse(in);
  EXPECT_EQ(file["job"], 1);
  EXPECT_EQ(file["fitness"], 0.125);
  EXPECT_EQ(file["parameterization"], "diagonal");
  EXPECT_EQ(file["genes"]["Kp1"], 1);
  EXPECT_EQ(file["genes"]["mu"], 35);
  EXPECT_EQ(RunJson({"best", "1", "--json"}), file);

  const Completed simulated =
      test::RunPumatune({"simulate", "--gains", path, "--json"}, ::testing::TempDir());
  EXPECT_EQ(simulated.exit_code, 0) << simulated.err;
}

TEST_F(JobCommands, CancelPrintsTheState) {
  ASSERT_EQ(Run({"submit", "--preset", "paper"}).exit_code, 0);
  const Completed c = Run({"cancel", "1", "--reason", "enough"});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(c.out, "job 1 CANCELLED\n");
  const nlohmann::json job = RunJson({"show", "1", "--json"});
  EXPECT_EQ(job["state"], "JOB_STATE_CANCELLED");
  EXPECT_EQ(job["reason"], "enough");
}

TEST(JobCommandsToken, SentFromTheFlagOrTheEnvironment) {
  unsetenv("PUMATUNE_TOKEN");
  FakeCoordinator coordinator("s3cret");
  auto run = [&coordinator](std::vector<std::string> args) {
    args.insert(args.end(), {"--addr", coordinator.address()});
    return test::RunPumatune(args, ::testing::TempDir());
  };
  Completed c = run({"jobs"});
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("the coordinator requires a token (--token or PUMATUNE_TOKEN)"),
            std::string::npos)
      << c.err;
  c = run({"jobs", "--token", "guess"});
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("the coordinator refused the token"), std::string::npos) << c.err;
  EXPECT_EQ(run({"jobs", "--token", "s3cret"}).exit_code, 0);
  setenv("PUMATUNE_TOKEN", "s3cret", 1);
  c = run({"submit", "--preset", "paper", "--watch", "--generations", "1"});
  unsetenv("PUMATUNE_TOKEN");
  EXPECT_EQ(c.exit_code, 0) << c.err;
}

}  // namespace
}  // namespace pumatune::cli
