// Runs the pumatune CLI: parses the arguments, runs the chosen command, maps the outcome to the
// exit code (SPEC 8): 0 success, 1 failure, 2 bad usage or input.
#pragma once

#include <vector>

#include "CLI/CLI.hpp"
#include "absl/status/status.h"
#include "client/command.h"

namespace pumatune::cli {

inline constexpr int kExitSuccess = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

// The top-level App with its description, footer and --version flag; no commands yet.
void ConfigureApp(CLI::App& app);

// The exit code for a command's outcome.
int ExitCode(const absl::Status& status);

// Parses argv with `app`, runs the command whose parser matched, and returns the exit code.
// Parse errors and --help are printed by CLI11; a command's error goes to stderr as
// "pumatune <command>: <message>".
int Run(CLI::App& app, const std::vector<Command>& commands, int argc, const char* const* argv);

}  // namespace pumatune::cli
