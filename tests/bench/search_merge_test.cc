// bench_search --merge, run as a process on files of recorded runs: the figures it prints are
// those of the runs (medians, ratios, pairs by seed), a run recorded twice must agree, every bad
// file gets exit code 2 with the file, the run and the field, and the runs kept in
// tests/bench/results/ still merge.
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "absl/time/time.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/integration/process.h"

namespace pumatune::bench {
namespace {

struct Completed {
  int exit_code = -1;
  std::string out, err;
};

Completed RunBenchSearch(const std::vector<std::string>& args) {
  static int run = 0;
  const std::string log = testing::TempDir() + "/bench_search." + std::to_string(run++);
  auto process = integration::Process::Start(BENCH_SEARCH_BINARY, args, log);
  EXPECT_TRUE(process.ok()) << process.status();
  if (!process.ok()) return {};
  // --merge reads a few files; a minute bounds a hang, it times nothing.
  const std::optional<int> status = (*process)->WaitExit(absl::Minutes(1));
  Completed c;
  if (status.has_value() && WIFEXITED(*status)) c.exit_code = WEXITSTATUS(*status);
  c.out = (*process)->Stdout();
  c.err = (*process)->Stderr();
  return c;
}

nlohmann::json RunRecord(const std::string& algorithm, const std::string& family, int seed,
                         double best) {
  return {{"objective", "paper"}, {"budget", 100},       {"algorithm", algorithm},
          {"family", family},     {"seed", seed},        {"best", best},
          {"evaluations", 100},   {"cpu_s", 1.5 * seed}, {"wall_s", 2.0 * seed}};
}

std::string WriteRuns(const std::string& name, const nlohmann::json& runs) {
  const std::string path = testing::TempDir() + "/" + name;
  std::ofstream(path) << nlohmann::json{{"runs", runs}}.dump(2);
  return path;
}

// default: 1, 2, 4 (median 2); pso: 3, 5 (median 4); random: 10, 1.5, 20; split over two files.
std::vector<std::string> KnownRuns() {
  const nlohmann::json first = nlohmann::json::array({RunRecord("default", "pumatune", 1, 1),
                                                      RunRecord("pso", "pagmo", 1, 3),
                                                      RunRecord("random", "random", 1, 10)});
  const nlohmann::json second = nlohmann::json::array(
      {RunRecord("default", "pumatune", 2, 2), RunRecord("default", "pumatune", 3, 4),
       RunRecord("pso", "pagmo", 2, 5), RunRecord("random", "random", 2, 1.5),
       RunRecord("random", "random", 3, 20)});
  return {WriteRuns("first.json", first), WriteRuns("second.json", second)};
}

std::vector<std::string> MergeArgs(const std::vector<std::string>& files,
                                   std::vector<std::string> more = {}) {
  std::vector<std::string> args = {"--merge"};
  args.insert(args.end(), files.begin(), files.end());
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

TEST(SearchMerge, PrintsTheFiguresOfRunsFromSeveralFiles) {
  const Completed c = RunBenchSearch(MergeArgs(KnownRuns(), {"--json"}));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const nlohmann::json document = nlohmann::json::parse(c.out);
  EXPECT_EQ(document["runs"].size(), 8u);
  EXPECT_FALSE(document.contains("threads"));  // nothing ran here
  ASSERT_EQ(document["summary"].size(), 1u);
  const nlohmann::json& g = document["summary"][0];
  EXPECT_EQ(g["seeds"], "1-3");
  EXPECT_EQ(g["best_pumatune"], "default");
  EXPECT_EQ(g["best_pagmo"], "pso");
  EXPECT_DOUBLE_EQ(g["ratio"].get<double>(), 2.0 / 4.0);
  EXPECT_DOUBLE_EQ(g["lowest_seen"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(g["excess_ratio"].get<double>(), (2.0 - 1) / (4.0 - 1));
  const nlohmann::json& algorithms = g["algorithms"];
  ASSERT_EQ(algorithms.size(), 3u);
  EXPECT_EQ(algorithms[0]["algorithm"], "default");
  EXPECT_EQ(algorithms[0]["seeds"], 3);
  EXPECT_DOUBLE_EQ(algorithms[0]["median"].get<double>(), 2);
  EXPECT_DOUBLE_EQ(algorithms[0]["min"].get<double>(), 1);
  EXPECT_DOUBLE_EQ(algorithms[0]["max"].get<double>(), 4);
  EXPECT_DOUBLE_EQ(algorithms[0]["median_cpu_s"].get<double>(), 3.0);
  // Paired by seed: 1 < 10 and 4 < 20, but 2 > 1.5.
  EXPECT_EQ(algorithms[0]["beats_random"], 2);
  EXPECT_EQ(algorithms[0]["paired_with_random"], 3);
  EXPECT_EQ(algorithms[1]["algorithm"], "pso");
  EXPECT_DOUBLE_EQ(algorithms[1]["median"].get<double>(), 4);
  EXPECT_FALSE(algorithms[1].contains("beats_random"));  // the project's algorithms only
  EXPECT_EQ(algorithms[2]["algorithm"], "random");
  EXPECT_FALSE(algorithms[2].contains("beats_random"));
}

TEST(SearchMerge, PrintsTheTableAndSummaryAsText) {
  const Completed c = RunBenchSearch(MergeArgs(KnownRuns()));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find("paper, budget 100, seeds 1-3\n"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("pso        pagmo      2            4            3            5"),
            std::string::npos)
      << c.out;
  EXPECT_NE(c.out.find("paper, budget 100: ratio 0.5 (default / pso), excess ratio 0.3333 over "
                       "F 1; default beats random 2/3\n"),
            std::string::npos)
      << c.out;
}

TEST(SearchMerge, SelectsRunsByTheFlags) {
  const Completed c = RunBenchSearch(
      MergeArgs(KnownRuns(), {"--json", "--first-seed", "2", "--algorithms", "default,random"}));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const nlohmann::json g = nlohmann::json::parse(c.out)["summary"][0];
  EXPECT_EQ(g["seeds"], "2-3");
  EXPECT_FALSE(g.contains("ratio"));                                // no pagmo run selected
  EXPECT_DOUBLE_EQ(g["algorithms"][0]["median"].get<double>(), 3);  // 2 and 4
  EXPECT_EQ(g["algorithms"][0]["beats_random"], 1);

  const Completed pagmo_only = RunBenchSearch(MergeArgs(KnownRuns(), {"--algorithms", "pso"}));
  ASSERT_EQ(pagmo_only.exit_code, 0) << pagmo_only.err;
  EXPECT_NE(
      pagmo_only.out.find("paper, budget 100: nothing to compare: a ratio needs a pumatune "
                          "and a pagmo algorithm, beats random a pumatune and a random one\n"),
      std::string::npos)
      << pagmo_only.out;

  const Completed none = RunBenchSearch(MergeArgs(KnownRuns(), {"--budgets", "200"}));
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("the flags select no run of these files"), std::string::npos) << none.err;
}

TEST(SearchMerge, ItsOwnOutputMergedWithItsSourcesAgrees) {
  const std::vector<std::string> files = KnownRuns();
  const Completed first = RunBenchSearch(MergeArgs(files, {"--json"}));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const std::string merged = testing::TempDir() + "/merged.json";
  std::ofstream(merged) << first.out;
  std::vector<std::string> all = files;
  all.push_back(merged);
  const Completed again = RunBenchSearch(MergeArgs(all, {"--json"}));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out), nlohmann::json::parse(first.out));
}

TEST(SearchMerge, ARunRecordedTwiceWithAnotherResultIsRefused) {
  const std::vector<std::string> files = KnownRuns();
  const std::string other =
      WriteRuns("other.json",
                nlohmann::json::array({RunRecord("default", "pumatune", 2, 2.0000000000000004)}));
  const Completed c = RunBenchSearch(MergeArgs({files[1], other}));
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find("paper, budget 100, default, seed 2: '" + files[1] +
                       "' says best 2 after 100 evaluations, '" + other +
                       "' best 2.0000000000000004 after 100"),
            std::string::npos)
      << c.err;
}

TEST(SearchMerge, BadFilesGetExitCode2NamingTheFileTheRunAndTheField) {
  const auto with = [](const std::string& field, const nlohmann::json& value) {
    nlohmann::json run = RunRecord("default", "pumatune", 1, 1);
    run[field] = value;
    return nlohmann::json::array({run});
  };
  nlohmann::json missing = RunRecord("default", "pumatune", 1, 1);
  missing.erase("best");
  const struct {
    std::string content;  // of the file
    std::string message;  // after "results file '<path>': "
  } cases[] = {
      {"{\"runs\": [", "malformed JSON: [json.exception.parse_error.101]"},
      {"[]", "expected an object with an array \"runs\", as bench_search --json prints"},
      {"{\"runs\": [7]}", "runs[0]: expected an object, got number"},
      {nlohmann::json{{"runs", {missing}}}.dump(), "runs[0].best: missing"},
      {nlohmann::json{{"runs", with("best", nullptr)}}.dump(),
       "runs[0].best: expected a number, got null"},
      {nlohmann::json{{"runs", with("algorithm", "hillclimb")}}.dump(),
       "runs[0].algorithm: unknown, 'hillclimb'"},
      {nlohmann::json{{"runs", with("family", "pagmo")}}.dump(),
       "runs[0].family: 'pagmo', but default is pumatune"},
      {nlohmann::json{{"runs", with("evaluations", 101)}}.dump(),
       "runs[0].evaluations: outside 0..budget"},
      {nlohmann::json{{"runs", with("seed", 0)}}.dump(), "runs[0].seed: outside 1..1e9"},
      {nlohmann::json{{"runs", with("budget", "100")}}.dump(),
       "runs[0].budget: expected an integer, got string"},
  };
  int k = 0;
  for (const auto& bad : cases) {
    const std::string path = testing::TempDir() + "/bad" + std::to_string(k++) + ".json";
    std::ofstream(path) << bad.content;
    const Completed c = RunBenchSearch({"--merge", path});
    EXPECT_EQ(c.exit_code, 2) << bad.content;
    EXPECT_NE(c.err.find("bench_search: --merge: results file '" + path + "': " + bad.message),
              std::string::npos)
        << c.err;
  }
  // CLI11 checks that each file exists before bench_search reads it.
  const Completed directory = RunBenchSearch({"--merge", testing::TempDir()});
  EXPECT_EQ(directory.exit_code, 2);
  EXPECT_NE(directory.err.find("--merge: File is actually a directory: "), std::string::npos)
      << directory.err;
  const Completed absent = RunBenchSearch({"--merge", "/nonexistent/runs.json"});
  EXPECT_EQ(absent.exit_code, 2);
  EXPECT_NE(absent.err.find("--merge: File does not exist: /nonexistent/runs.json"),
            std::string::npos)
      << absent.err;
  const Completed threads = RunBenchSearch(MergeArgs(KnownRuns(), {"--threads", "2"}));
  EXPECT_EQ(threads.exit_code, 2) << threads.err;
}

// The measured runs tests/bench/README.md quotes: every file still reads, and no two disagree
// (bench_scaling's scaling-*.json are its own: bench_scaling_merge_test).
TEST(SearchMerge, TheKeptResultsMerge) {
  std::vector<std::string> files;
  for (const auto& entry :
       std::filesystem::directory_iterator(PUMATUNE_SOURCE_DIR "/tests/bench/results")) {
    if (entry.path().filename().string().starts_with("scaling-")) continue;
    files.push_back(entry.path().string());
  }
  ASSERT_FALSE(files.empty());
  const Completed c = RunBenchSearch(MergeArgs(files, {"--json"}));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(nlohmann::json::parse(c.out)["runs"].size(), files.size());  // one run a file
}

}  // namespace
}  // namespace pumatune::bench
