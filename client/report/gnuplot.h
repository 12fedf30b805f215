// Runs gnuplot (Debian gnuplot-nox, with its svg and pngcairo terminals) on a figure's script.
#pragma once

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace pumatune::cli::report {

// The gnuplot executable on PATH; FAILED_PRECONDITION saying how to install it when there is none.
absl::StatusOr<std::string> FindGnuplot();

// Runs `gnuplot script` with `dir` as the working directory, so that the script's relative file
// names (its .dat inputs and image outputs) stay inside `dir`. INTERNAL with gnuplot's output when
// it exits with an error.
absl::Status RunGnuplot(const std::string& gnuplot, const std::string& dir,
                        const std::string& script);

}  // namespace pumatune::cli::report
