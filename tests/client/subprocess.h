// Runs the pumatune binary as a subprocess and captures what it printed.
#pragma once

#include <string>
#include <vector>

namespace pumatune::cli::test {

struct Completed {
  int exit_code = -1;  // -1 if it did not exit normally
  std::string out, err;
};

// Runs PUMATUNE_BINARY with `args`, stdout and stderr captured through files in `dir`.
Completed RunPumatune(const std::vector<std::string>& args, const std::string& dir);

}  // namespace pumatune::cli::test
