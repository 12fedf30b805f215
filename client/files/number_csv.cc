#include "client/files/number_csv.h"

#include <cmath>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"

namespace pumatune::cli {
namespace {

// A cell as an error message quotes it: at most 32 bytes of it.
std::string Quoted(absl::string_view cell) {
  if (cell.size() <= 32) return absl::StrCat("'", cell, "'");
  return absl::StrFormat("'%s...' (%d bytes)", cell.substr(0, 32), cell.size());
}

}  // namespace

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
        return error(
            absl::StrFormat("field %s: %s is not a finite number", fields[f], Quoted(cell)));
      }
    }
    if (!header_seen) {
      if (parsed == n)
        return error(absl::StrCat("expected a header line (", header, "), got numbers"));
      header_seen = true;
      continue;
    }
    if (rows.size() == kMaxCsvRows) {
      return error(absl::StrFormat("more than %d rows", kMaxCsvRows));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace pumatune::cli
