// CSV files of numbers, as the CLI reads them (custom trajectories, path points): a header line
// naming the fields, then one row of as many finite numbers per line. Blank lines are skipped.
#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace pumatune::cli {

// Far above what a job takes (the coordinator checks its own limits), far below a client's memory.
inline constexpr size_t kMaxCsvRows = 100000;

struct NumberRow {
  int line = 0;  // 1-based line of the text, for errors about the row's values
  std::vector<double> values;
};

// The rows of `text`; `source` names it in errors. INVALID_ARGUMENT names the line and the
// field, e.g. "path.csv line 4, field y: 'abc' is not a finite number" (a cell quoted to 32
// bytes), a missing header, or more than kMaxCsvRows rows.
absl::StatusOr<std::vector<NumberRow>> ParseNumberCsv(const std::string& source,
                                                      const std::string& text,
                                                      absl::Span<const std::string> fields);

}  // namespace pumatune::cli
