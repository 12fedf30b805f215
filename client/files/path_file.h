// Path points from CSV, for `pumatune plan --path FILE.csv` (SPEC 6): a header line "x,y,z", then
// one flange position per line, m, in the world frame.
#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "pumatune/v1/job.pb.h"

namespace pumatune::cli {

// Parses the CSV text; `source` names it in errors. INVALID_ARGUMENT names the line and the
// field, e.g. "circle.csv line 4, field y: 'abc' is not a finite number". At least one point.
absl::StatusOr<std::vector<v1::Point3>> ParsePathCsv(const std::string& source,
                                                     const std::string& text);

// Reads and parses the CSV file at `path`.
absl::StatusOr<std::vector<v1::Point3>> ReadPathCsv(const std::string& path);

}  // namespace pumatune::cli
