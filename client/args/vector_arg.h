// Joint-space vectors given on the command line as comma-separated numbers,
// e.g. --q 0,0.785398,3.141593,0,0.785398,0 (rad).
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "worker/robot/types.h"

namespace pumatune::cli {

// Parses exactly 6 finite numbers separated by commas (whitespace around each is allowed).
// INVALID_ARGUMENT names `flag`, e.g. "--q: expected 6 comma-separated numbers, got 5" or
// "--qd: element 3 is not a finite number ('nan')".
absl::StatusOr<robot::Vector6> ParseVector6(absl::string_view flag, absl::string_view text);

}  // namespace pumatune::cli
