#include "client/output/history_rows.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "absl/strings/str_split.h"
#include "worker/sim/tuning.h"

namespace pumatune::cli {
namespace {

v1::GetGenerationsResponse TwoGenerationsOfTwoIslands() {
  v1::GetGenerationsResponse history;
  for (uint32_t g = 0; g < 2; ++g) {
    v1::GenerationRecord& record = *history.add_generations();
    record.set_generation(g);
    for (uint32_t i = 0; i < 2; ++i) {
      v1::IslandStats& s = *record.add_islands();
      s.set_island(i);
      s.set_best(0.1 + g + i);
      s.set_mean(1.0 / 3);
      s.set_worst(5);
      s.set_std(0.25);
      s.set_evaluations(70 - 10 * g);
      s.set_wall_time_s(1.5);
    }
  }
  return history;
}

TEST(History, CsvHasAHeaderAndOneExactRowPerGenerationAndIsland) {
  EXPECT_EQ(HistoryCsv(TwoGenerationsOfTwoIslands()),
            "generation,island,best,mean,worst,std,evaluations,wall_time_s\n"
            "0,0,0.10000000000000001,0.33333333333333331,5,0.25,70,1.5\n"
            "0,1,1.1000000000000001,0.33333333333333331,5,0.25,70,1.5\n"
            "1,0,1.1000000000000001,0.33333333333333331,5,0.25,60,1.5\n"
            "1,1,2.1000000000000001,0.33333333333333331,5,0.25,60,1.5\n");
}

TEST(History, JsonRows) {
  const nlohmann::ordered_json json = HistoryJson(7, TwoGenerationsOfTwoIslands());
  EXPECT_EQ(json["job"], 7);
  ASSERT_EQ(json["rows"].size(), 4u);
  EXPECT_EQ(json["rows"][3].dump(),
            R"({"generation":1,"island":1,"best":2.1,"mean":0.3333333333333333,"worst":5.0,)"
            R"("std":0.25,"evaluations":60,"wall_time_s":1.5})");
}

TEST(History, TableHasTheSameColumns) {
  const std::string table = HistoryTable(TwoGenerationsOfTwoIslands(), false);
  EXPECT_EQ(table.substr(0, table.find('\n')),
            "generation  island  best      mean  worst   std  evaluations  wall_time_s");
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 5);
}

// The islands' searches as the coordinator summarises them (IslandStats.search, which
// tests/server/jobs/island_search_test.cc decodes from the packed states).
TEST(History, TableSaysWhichSearchRanWhereWhenNotOnlyTheGa) {
  v1::GetGenerationsResponse history = TwoGenerationsOfTwoIslands();
  for (int g = 0; g < 2; ++g) {
    v1::IslandSearch::Cmaes& cmaes =
        *history.mutable_generations(g)->mutable_islands(1)->mutable_search()->mutable_cmaes();
    cmaes.set_lambda(7);
    cmaes.set_sigma(0.0213);
    cmaes.set_restarts(2);
  }
  v1::IslandSearch& polish = *history.mutable_generations(1)->mutable_islands(0)->mutable_search();
  polish.mutable_polish()->set_mesh(0.0125);
  polish.mutable_polish()->set_budget(10);
  const std::string table = HistoryTable(history, false);
  EXPECT_NE(table.find("search\n"), std::string::npos) << table;
  EXPECT_NE(table.find("  ga\n"), std::string::npos) << table;
  EXPECT_NE(table.find("  cmaes lambda 7 sigma 0.0213, restart 2\n"), std::string::npos) << table;
  EXPECT_NE(table.find("  polish mesh 0.0125\n"), std::string::npos) << table;
  // A state the coordinator could not decode is named, not fatal.
  history.mutable_generations(1)->mutable_islands(1)->mutable_search()->set_unreadable(true);
  EXPECT_NE(HistoryTable(history, false).find("  cmaes ?\n"), std::string::npos);
  polish.set_unreadable(true);
  EXPECT_NE(HistoryTable(history, false).find("  polish ?\n"), std::string::npos);
  // The GA-only table keeps its columns.
  EXPECT_EQ(HistoryTable(TwoGenerationsOfTwoIslands(), false).find("search"), std::string::npos);
}

// An MRAC tuning job's history: island 1 of generation 0 wholly infeasible, island 0 of
// generation 1 feasible at its best only.
v1::GetGenerationsResponse PartlyInfeasible() {
  v1::GetGenerationsResponse history = TwoGenerationsOfTwoIslands();
  v1::IslandStats& infeasible = *history.mutable_generations(0)->mutable_islands(1);
  infeasible.set_best(sim::kInfeasible * (1 + 2.5));
  infeasible.set_mean(sim::kInfeasible * (1 + 4));
  infeasible.set_worst(sim::kInfeasible * (1 + 8));
  infeasible.set_std(1.5 * sim::kInfeasible);
  v1::IslandStats& mixed = *history.mutable_generations(1)->mutable_islands(0);
  mixed.set_mean(0.5 * sim::kInfeasible);
  mixed.set_worst(sim::kInfeasible * (1 + 0.31));
  mixed.set_std(0.9 * sim::kInfeasible);
  return history;
}

TEST(History, AnMracJobsTableReadsInfeasibleFitnessAsSuch) {
  const v1::GetGenerationsResponse history = PartlyInfeasible();
  const std::vector<std::string> lines = absl::StrSplit(HistoryTable(history, true), '\n');
  EXPECT_EQ(lines,
            (std::vector<std::string>{"generation  island                       best        mean   "
                                      "    worst   std  evaluations  wall_time_s",
                                      "0                0                        0.1    0.333333   "
                                      "        5  0.25           70          1.5",
                                      "0                1  infeasible, violation 2.5  infeasible  "
                                      "infeasible     -           70          1.5",
                                      "1                0                        1.1           -  "
                                      "infeasible     -           60          1.5",
                                      "1                1                        2.1    0.333333   "
                                      "        5  0.25           60          1.5",
                                      ""}));
}

TEST(History, CsvJsonAndABenchmarksTableKeepTheRawValues) {
  const v1::GetGenerationsResponse history = PartlyInfeasible();
  EXPECT_NE(HistoryCsv(history).find("\n0,1,3500000000,5000000000,9000000000,1500000000,70,1.5\n"),
            std::string::npos)
      << HistoryCsv(history);
  EXPECT_EQ(HistoryJson(7, history)["rows"][1]["best"], 3.5e9);
  const std::string table = HistoryTable(history, false);
  EXPECT_EQ(table.find("infeasible"), std::string::npos) << table;
  EXPECT_NE(table.find("3.5e+09"), std::string::npos) << table;
}

TEST(History, EmptyHistoryIsTheHeaderAlone) {
  EXPECT_EQ(HistoryCsv({}), "generation,island,best,mean,worst,std,evaluations,wall_time_s\n");
  EXPECT_TRUE(HistoryJson(1, {})["rows"].empty());
}

}  // namespace
}  // namespace pumatune::cli
