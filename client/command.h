// A subcommand of the pumatune CLI: its CLI11 parser, and the action to run once it has parsed.
#pragma once

#include <functional>

#include "CLI/CLI.hpp"
#include "absl/status/status.h"

namespace pumatune::cli {

struct Command {
  CLI::App* app = nullptr;  // owned by the parent App
  // Runs the command with the parsed options. INVALID_ARGUMENT and OUT_OF_RANGE are bad input
  // (exit code 2), any other error a failure (exit code 1), NOT_FOUND (e.g. no such job on the
  // coordinator) included; the message names the field.
  std::function<absl::Status()> run;
};

}  // namespace pumatune::cli
