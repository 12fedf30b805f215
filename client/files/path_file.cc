#include "client/files/path_file.h"

#include "absl/strings/str_format.h"
#include "client/files/number_csv.h"
#include "client/files/text_file.h"

namespace pumatune::cli {

absl::StatusOr<std::vector<v1::Point3>> ParsePathCsv(const std::string& source,
                                                     const std::string& text) {
  const std::vector<std::string> fields = {"x", "y", "z"};
  absl::StatusOr<std::vector<NumberRow>> rows = ParseNumberCsv(source, text, fields);
  if (!rows.ok()) return rows.status();
  if (rows->empty()) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s: needs a header line (x,y,z) and at least 1 point, got none", source));
  }
  std::vector<v1::Point3> points;
  for (const NumberRow& row : *rows) {
    v1::Point3& p = points.emplace_back();
    p.set_x(row.values[0]);
    p.set_y(row.values[1]);
    p.set_z(row.values[2]);
  }
  return points;
}

absl::StatusOr<std::vector<v1::Point3>> ReadPathCsv(const std::string& path) {
  absl::StatusOr<std::string> text = ReadTextFile(path, "path");
  if (!text.ok()) return text.status();
  return ParsePathCsv(path, *text);
}

}  // namespace pumatune::cli
