#include "client/output/history_rows.h"

#include <array>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "client/output/fitness_text.h"
#include "client/output/search_label.h"
#include "client/output/text_table.h"

namespace pumatune::cli {
namespace {

const std::vector<std::string> kColumns = {"generation", "island", "best",        "mean",
                                           "worst",      "std",    "evaluations", "wall_time_s"};

// Calls row(generation, island) for every island of every generation, in order.
template <typename Row>
void ForEachRow(const v1::GetGenerationsResponse& history, Row row) {
  for (const v1::GenerationRecord& generation : history.generations()) {
    for (const v1::IslandStats& island : generation.islands()) row(generation, island);
  }
}

std::string Exact(double x) { return absl::StrFormat("%.17g", x); }

}  // namespace

std::string HistoryCsv(const v1::GetGenerationsResponse& history) {
  std::string csv = absl::StrJoin(kColumns, ",") + "\n";
  ForEachRow(history, [&csv](const v1::GenerationRecord& g, const v1::IslandStats& i) {
    absl::StrAppend(&csv, g.generation(), ",", i.island(), ",", Exact(i.best()), ",",
                    Exact(i.mean()), ",", Exact(i.worst()), ",", Exact(i.std()), ",",
                    i.evaluations(), ",", Exact(i.wall_time_s()), "\n");
  });
  return csv;
}

std::string HistoryTable(const v1::GetGenerationsResponse& history, bool encoded) {
  // Jobs with CMA-ES islands or a polish say what ran where.
  const bool search = AnyBeyondGa(history);
  std::vector<std::string> columns = kColumns;
  if (search) columns.push_back("search");
  TextTable table(columns);
  ForEachRow(history, [&](const v1::GenerationRecord& g, const v1::IslandStats& i) {
    const std::array<std::string, 4> fitness = IslandCells(i, encoded);  // best, mean, worst, std
    std::vector<std::string> row = {absl::StrCat(g.generation()), absl::StrCat(i.island())};
    row.insert(row.end(), fitness.begin(), fitness.end());
    row.push_back(absl::StrCat(i.evaluations()));
    row.push_back(FormatNumber(i.wall_time_s()));
    if (search) row.push_back(SearchLabel(i));
    table.AddRow(std::move(row));
  });
  return table.Format();
}

nlohmann::ordered_json HistoryJson(int64_t job_id, const v1::GetGenerationsResponse& history) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  ForEachRow(history, [&rows](const v1::GenerationRecord& g, const v1::IslandStats& i) {
    rows.push_back({{"generation", g.generation()},
                    {"island", i.island()},
                    {"best", i.best()},
                    {"mean", i.mean()},
                    {"worst", i.worst()},
                    {"std", i.std()},
                    {"evaluations", i.evaluations()},
                    {"wall_time_s", i.wall_time_s()}});
  });
  return {{"job", job_id}, {"rows", rows}};
}

}  // namespace pumatune::cli
