#include "client/output/history_rows.h"

#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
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

std::string HistoryTable(const v1::GetGenerationsResponse& history) {
  TextTable table(kColumns);
  ForEachRow(history, [&table](const v1::GenerationRecord& g, const v1::IslandStats& i) {
    table.AddRow({absl::StrCat(g.generation()), absl::StrCat(i.island()), FormatNumber(i.best()),
                  FormatNumber(i.mean()), FormatNumber(i.worst()), FormatNumber(i.std()),
                  absl::StrCat(i.evaluations()), FormatNumber(i.wall_time_s())});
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
