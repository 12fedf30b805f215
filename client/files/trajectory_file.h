// Desired joint trajectories from CSV, for the `custom` scenario (SPEC 3): a header line, then one
// row per sample "t,q1,q2,q3,q4,q5,q6" (s, rad), times strictly increasing.
#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "worker/robot/types.h"

namespace pumatune::cli {

struct TrajectorySamples {
  std::vector<double> t;          // s
  std::vector<robot::Vector6> q;  // θd at t, rad
};

// Parses the CSV text; `source` names it in errors. INVALID_ARGUMENT names the line and the
// field, e.g. "traj.csv line 4, field q3: 'abc' is not a finite number". Blank lines are skipped;
// at least two samples are needed.
absl::StatusOr<TrajectorySamples> ParseTrajectoryCsv(const std::string& source,
                                                     const std::string& text);

// Reads and parses the CSV file at `path`.
absl::StatusOr<TrajectorySamples> ReadTrajectoryCsv(const std::string& path);

}  // namespace pumatune::cli
