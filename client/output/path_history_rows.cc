#include "client/output/path_history_rows.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "client/output/text_table.h"

namespace pumatune::cli {
namespace {

std::string Cell(double x, bool integer, bool exact) {
  if (integer) return absl::StrCat(static_cast<int64_t>(x));
  return exact ? absl::StrFormat("%.17g", x) : FormatNumber(x);
}

}  // namespace

NumberTable WaypointRows(const v1::GetPathResponse& path) {
  NumberTable t{{"point", "target_x", "target_y", "target_z", "theta1", "theta2", "theta3",
                 "theta4", "theta5", "theta6", "error_mm", "kinetic_energy", "max_torque_ratio",
                 "fitness", "generations", "evaluations", "within_tolerance", "wall_time_s"},
                {true, false, false, false, false, false, false, false, false, false, false, false,
                 false, false, true, true, true, false},
                {}};
  for (const v1::Waypoint& w : path.waypoints()) {
    std::vector<double> row = {static_cast<double>(w.index()), w.target().x(), w.target().y(),
                               w.target().z()};
    row.insert(row.end(), w.theta().begin(), w.theta().end());
    row.insert(row.end(),
               {1e3 * w.position_error_m(), w.kinetic_energy(), w.max_torque_ratio(), w.fitness(),
                static_cast<double>(w.generations()), static_cast<double>(w.evaluations()),
                w.within_tolerance() ? 1.0 : 0.0, w.wall_time_s()});
    t.rows.push_back(std::move(row));
  }
  return t;
}

NumberTable PointGenerationRows(const v1::GetPathResponse& path) {
  NumberTable t{
      {"point", "generation", "best", "mean", "evaluations"}, {true, true, false, false, true}, {}};
  for (const v1::PathPointGeneration& g : path.history()) {
    t.rows.push_back({static_cast<double>(g.point()), static_cast<double>(g.generation()), g.best(),
                      g.mean(), static_cast<double>(g.evaluations())});
  }
  return t;
}

std::string TableCsv(const NumberTable& table) {
  std::string csv = absl::StrJoin(table.columns, ",") + "\n";
  for (const std::vector<double>& row : table.rows) {
    for (size_t c = 0; c < row.size(); ++c) {
      absl::StrAppend(&csv, c == 0 ? "" : ",", Cell(row[c], table.integer[c], true));
    }
    csv += "\n";
  }
  return csv;
}

std::string TableText(const NumberTable& table) {
  TextTable text(table.columns);
  for (const std::vector<double>& row : table.rows) {
    std::vector<std::string> cells;
    for (size_t c = 0; c < row.size(); ++c) cells.push_back(Cell(row[c], table.integer[c], false));
    text.AddRow(std::move(cells));
  }
  return text.Format();
}

nlohmann::ordered_json TableJson(int64_t job_id, const NumberTable& table) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const std::vector<double>& row : table.rows) {
    nlohmann::ordered_json object;
    for (size_t c = 0; c < row.size(); ++c) {
      if (table.integer[c]) {
        object[table.columns[c]] = static_cast<int64_t>(row[c]);
      } else {
        object[table.columns[c]] = row[c];
      }
    }
    rows.push_back(std::move(object));
  }
  return {{"job", job_id}, {"rows", rows}};
}

}  // namespace pumatune::cli
