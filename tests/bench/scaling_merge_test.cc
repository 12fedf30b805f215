// bench_scaling --merge, run as a process on files of rows: the speedups it prints are those of
// the rows (t(1) / t(W) on each clock, none without a W = 1 row or a time; per search, the
// islands' searches default-Kx included), a row recorded twice must agree on what its seed
// determines, and a bad file gets exit code 2 naming the file, the row and the field.
#include <sys/wait.h>

#include <fstream>
#include <optional>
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

Completed RunBenchScaling(const std::vector<std::string>& args) {
  static int run = 0;
  const std::string log = testing::TempDir() + "/bench_scaling." + std::to_string(run++);
  auto process = integration::Process::Start(BENCH_SCALING_BINARY, args, log);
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

nlohmann::json Row(const std::string& search, int workers, double target,
                   const nlohmann::json& time, const nlohmann::json& steps, double best = 1.0) {
  return {{"search", search},   {"workers", workers}, {"target", target},
          {"seed", 1},          {"budget", 100},      {"time_to_target", time},
          {"evaluations", 100}, {"best", best},       {"steps_to_target", steps},
          {"cpu_s", 12.5}};
}

std::string WriteRows(const std::string& name, const nlohmann::json& rows) {
  const std::string path = testing::TempDir() + "/" + name;
  std::ofstream(path) << nlohmann::json{{"rows", rows}}.dump(2);
  return path;
}

// default at target 1: 10 s and 1000 steps on W = 1, 4 s and 200 steps on W = 4; never at 0.5 on
// W = 1, 3 s on W = 4. pagmo at 1: W = 4 only. Split over two files.
std::vector<std::string> KnownRows() {
  const nlohmann::json first = nlohmann::json::array(
      {Row("default", 1, 1.0, 10.0, 1000.0), Row("default", 1, 0.5, nullptr, nullptr)});
  const nlohmann::json second =
      nlohmann::json::array({Row("default", 4, 1.0, 4.0, 200.0), Row("default", 4, 0.5, 3.0, 150.0),
                             Row("pagmo-archipelago-cmaes-14", 4, 1.0, 8.0, 400.0)});
  return {WriteRows("first.json", first), WriteRows("second.json", second)};
}

std::vector<std::string> MergeArgs(const std::vector<std::string>& files,
                                   std::vector<std::string> more = {}) {
  std::vector<std::string> args = {"--merge"};
  args.insert(args.end(), files.begin(), files.end());
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

// The merged row of (search, workers, target).
nlohmann::json Find(const nlohmann::json& rows, const std::string& search, int workers,
                    double target) {
  for (const nlohmann::json& r : rows) {
    if (r["search"] == search && r["workers"] == workers && r["target"] == target) return r;
  }
  ADD_FAILURE() << search << " W " << workers << " target " << target << " not in " << rows;
  return {};
}

TEST(ScalingMerge, SpeedupsComeFromTheOneWorkerRowOfTheSameSearchAndTarget) {
  const Completed c = RunBenchScaling(MergeArgs(KnownRows(), {"--json"}));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const nlohmann::json rows = nlohmann::json::parse(c.out)["rows"];
  ASSERT_EQ(rows.size(), 5u);
  // Default first, then by workers, then targets from the highest.
  EXPECT_EQ(rows[0]["workers"], 1);
  EXPECT_EQ(rows[0]["target"], 1.0);
  EXPECT_EQ(rows[4]["search"], "pagmo-archipelago-cmaes-14");

  const nlohmann::json w1 = Find(rows, "default", 1, 1.0);
  EXPECT_DOUBLE_EQ(w1["speedup"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(w1["efficiency"].get<double>(), 1.0);
  const nlohmann::json w4 = Find(rows, "default", 4, 1.0);
  EXPECT_DOUBLE_EQ(w4["speedup"].get<double>(), 10.0 / 4.0);
  EXPECT_DOUBLE_EQ(w4["efficiency"].get<double>(), 10.0 / 4.0 / 4);
  EXPECT_DOUBLE_EQ(w4["speedup_steps"].get<double>(), 1000.0 / 200.0);
  EXPECT_DOUBLE_EQ(w4["efficiency_steps"].get<double>(), 1000.0 / 200.0 / 4);
  EXPECT_DOUBLE_EQ(w4["time_to_target"].get<double>(), 4.0);
  // W = 1 never reached 0.5: no speedup, though W = 4 did.
  EXPECT_TRUE(Find(rows, "default", 1, 0.5)["time_to_target"].is_null());
  EXPECT_TRUE(Find(rows, "default", 4, 0.5)["speedup"].is_null());
  // pagmo has no W = 1 row, and default's is not its.
  EXPECT_TRUE(Find(rows, "pagmo-archipelago-cmaes-14", 4, 1.0)["speedup"].is_null());
}

TEST(ScalingMerge, PrintsATablePerSearch) {
  const Completed c = RunBenchScaling(MergeArgs(KnownRows()));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find("\ndefault, seed 1, budget 100\n"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("\npagmo-archipelago-cmaes-14, seed 1, budget 100\n"), std::string::npos)
      << c.out;
  EXPECT_NE(c.out.find("      1        0.5        never        -      -          never"),
            std::string::npos)
      << c.out;
  EXPECT_NE(c.out.find("      4          1            4      2.5  0.625            200        5  "
                       "1.250"),
            std::string::npos)
      << c.out;
}

TEST(ScalingMerge, SelectsRowsByTheFlags) {
  const Completed c = RunBenchScaling(
      MergeArgs(KnownRows(), {"--json", "--only", "default", "--targets", "1", "--workers", "4"}));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const nlohmann::json rows = nlohmann::json::parse(c.out)["rows"];
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_TRUE(rows[0]["speedup"].is_null());  // its W = 1 row was not selected

  const Completed none = RunBenchScaling(MergeArgs(KnownRows(), {"--workers", "2"}));
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("the flags select no row of these files"), std::string::npos) << none.err;
  const Completed seed = RunBenchScaling(MergeArgs(KnownRows(), {"--seed", "2"}));
  EXPECT_EQ(seed.exit_code, 2) << seed.err;  // --merge runs nothing
}

// default-8x (bench_scaling --islands 8) is a search of its own, selected by --only default:
// its speedups are over its own W = 1.
TEST(ScalingMerge, AnIslandsSearchIsADefaultSearchOfItsOwn) {
  const std::string islands =
      WriteRows("islands.json", nlohmann::json::array({Row("default-8x", 1, 1.0, 16.0, 1600.0),
                                                       Row("default-8x", 4, 1.0, 5.0, 400.0),
                                                       Row("default-8x-ga", 4, 1.0, 6.0, 500.0)}));
  std::vector<std::string> files = KnownRows();
  files.push_back(islands);
  const Completed c = RunBenchScaling(MergeArgs(files, {"--json", "--only", "default"}));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const nlohmann::json rows = nlohmann::json::parse(c.out)["rows"];
  ASSERT_EQ(rows.size(), 7u);  // the four of default, three of the islands' searches
  EXPECT_DOUBLE_EQ(Find(rows, "default-8x", 4, 1.0)["speedup"].get<double>(), 16.0 / 5.0);
  EXPECT_DOUBLE_EQ(Find(rows, "default-8x", 4, 1.0)["speedup_steps"].get<double>(), 4.0);
  EXPECT_TRUE(Find(rows, "default-8x-ga", 4, 1.0)["speedup"].is_null());
  EXPECT_DOUBLE_EQ(Find(rows, "default", 4, 1.0)["speedup"].get<double>(), 10.0 / 4.0);

  const Completed table = RunBenchScaling(MergeArgs(files));
  ASSERT_EQ(table.exit_code, 0) << table.err;
  const size_t at = table.out.find("\ndefault-8x, seed 1, budget 100\n");
  EXPECT_NE(at, std::string::npos) << table.out;
  EXPECT_LT(at, table.out.find("\npagmo-archipelago-cmaes-14, seed 1, budget 100\n"));
  const Completed pagmo = RunBenchScaling(MergeArgs(files, {"--json", "--only", "pagmo"}));
  ASSERT_EQ(pagmo.exit_code, 0) << pagmo.err;
  EXPECT_EQ(nlohmann::json::parse(pagmo.out)["rows"].size(), 1u);
  // --merge runs nothing: no islands to choose.
  EXPECT_EQ(RunBenchScaling(MergeArgs(files, {"--islands", "8"})).exit_code, 2);
}

TEST(ScalingMerge, ARowRecordedTwiceMustAgreeOnWhatItsSeedDetermines) {
  const std::vector<std::string> files = KnownRows();
  // Another CPU time for the same row is a measurement: the first file's is kept.
  const std::string other_time =
      WriteRows("other_time.json", nlohmann::json::array({Row("default", 4, 1.0, 5.0, 200.0)}));
  const Completed same = RunBenchScaling(MergeArgs({files[1], other_time}, {"--json"}));
  ASSERT_EQ(same.exit_code, 0) << same.err;
  EXPECT_DOUBLE_EQ(
      Find(nlohmann::json::parse(same.out)["rows"], "default", 4, 1.0)["time_to_target"]
          .get<double>(),
      4.0);

  const std::string other_steps =
      WriteRows("other_steps.json", nlohmann::json::array({Row("default", 4, 1.0, 4.0, 201.0)}));
  const Completed steps = RunBenchScaling(MergeArgs({files[1], other_steps}));
  EXPECT_EQ(steps.exit_code, 2);
  EXPECT_NE(steps.err.find("default, W 4, target 1, seed 1, budget 100: '" + files[1] +
                           "' says best 1 after 100 evaluations, target at 200 steps, '" +
                           other_steps + "' best 1 after 100, at 201"),
            std::string::npos)
      << steps.err;

  const std::string other_best =
      WriteRows("other_best.json",
                nlohmann::json::array({Row("default", 4, 1.0, 4.0, 200.0, 1.0000000000000002)}));
  const Completed best = RunBenchScaling(MergeArgs({files[1], other_best}));
  EXPECT_EQ(best.exit_code, 2) << best.err;
}

TEST(ScalingMerge, BadFilesGetExitCode2NamingTheFileTheRowAndTheField) {
  const auto with = [](const std::string& field, const nlohmann::json& value) {
    nlohmann::json row = Row("default", 1, 1.0, 10.0, 1000.0);
    row[field] = value;
    return nlohmann::json::array({row});
  };
  nlohmann::json missing = Row("default", 1, 1.0, 10.0, 1000.0);
  missing.erase("steps_to_target");
  const struct {
    std::string content;  // of the file
    std::string message;  // after "results file '<path>': "
  } cases[] = {
      {"{\"rows\": [", "malformed JSON: [json.exception.parse_error.101]"},
      {"{\"runs\": []}",
       "expected an object with an array \"rows\", as bench_scaling --json prints"},
      {"{\"rows\": [7]}", "rows[0]: expected an object, got number"},
      {nlohmann::json{{"rows", {missing}}}.dump(), "rows[0].steps_to_target: missing"},
      {nlohmann::json{{"rows", with("search", "pagmo")}}.dump(),
       "rows[0].search: unknown, 'pagmo'"},
      {nlohmann::json{{"rows", with("search", "default-08x")}}.dump(),
       "rows[0].search: unknown, 'default-08x'"},
      {nlohmann::json{{"rows", with("search", "default-0x")}}.dump(),
       "rows[0].search: unknown, 'default-0x'"},
      {nlohmann::json{{"rows", with("search", "default-x-ga")}}.dump(),
       "rows[0].search: unknown, 'default-x-ga'"},
      {nlohmann::json{{"rows", with("workers", 0)}}.dump(), "rows[0].workers: outside 1..1048576"},
      {nlohmann::json{{"rows", with("evaluations", 101)}}.dump(),
       "rows[0].evaluations: outside 0..budget"},
      {nlohmann::json{{"rows", with("time_to_target", -1)}}.dump(),
       "rows[0].time_to_target: below 0"},
      {nlohmann::json{{"rows", with("time_to_target", "never")}}.dump(),
       "rows[0].time_to_target: expected a number or null, got string"},
      {nlohmann::json{{"rows", with("best", nullptr)}}.dump(),
       "rows[0].best: expected a number, got null"},
  };
  int k = 0;
  for (const auto& bad : cases) {
    const std::string path = testing::TempDir() + "/bad_rows" + std::to_string(k++) + ".json";
    std::ofstream(path) << bad.content;
    const Completed c = RunBenchScaling({"--merge", path});
    EXPECT_EQ(c.exit_code, 2) << bad.content;
    EXPECT_NE(c.err.find("bench_scaling: --merge: results file '" + path + "': " + bad.message),
              std::string::npos)
        << c.err;
  }
}

}  // namespace
}  // namespace pumatune::bench
