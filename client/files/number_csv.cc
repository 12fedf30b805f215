#include "client/files/number_csv.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"

namespace pumatune::cli {

absl::StatusOr<std::vector<NumberRow>> ParseNumberCsv(const std::string& source,
                                                      const std::string& text,
                                                      absl::Span<const std::string> fields) {
  const size_t n = fields.size();
  const std::string header = absl::StrJoin(fields, ",");
  std::vector<NumberRow> rows;
  bool header_seen = false;
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_number;
    line = absl::StripAsciiWhitespace(line);
    if (line.empty()) continue;
    const std::vector<absl::string_view> cells = absl::StrSplit(line, ',');
    auto error = [&](const std::string& problem) {
      return absl::InvalidArgumentError(
          absl::StrFormat("%s line %d: %s", source, line_number, problem));
    };
    if (cells.size() != n) {
      return error(absl::StrFormat("expected %d comma-separated fields (%s), got %d", n, header,
                                   cells.size()));
    }
    NumberRow row{line_number, std::vector<double>(n)};
    size_t parsed = 0;
    for (size_t f = 0; f < n; ++f) {
      const absl::string_view cell = absl::StripAsciiWhitespace(cells[f]);
      if (absl::SimpleAtod(cell, &row.values[f]) && std::isfinite(row.values[f])) {
        ++parsed;
      } else if (header_seen) {
        return error(absl::StrFormat("field %s: '%s' is not a finite number", fields[f], cell));
      }
    }
    if (!header_seen) {
      if (parsed == n)
        return error(absl::StrCat("expected a header line (", header, "), got numbers"));
      header_seen = true;
      continue;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

absl::StatusOr<std::string> ReadTextFile(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, " '", path, "': cannot read (", std::strerror(errno), ")"));
  }
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace pumatune::cli
