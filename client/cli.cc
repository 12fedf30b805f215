#include "client/cli.h"

#include <iostream>

namespace pumatune::cli {

void ConfigureApp(CLI::App& app) {
  app.description(
      "pumatune: tune a model-reference adaptive controller (MRAC) for the PUMA 560 with a "
      "genetic algorithm, and query the robot model and simulator.");
  app.footer("Exit codes: 0 success, 1 failure, 2 bad usage or input.");
  app.set_version_flag("--version", PUMATUNE_VERSION);
  app.require_subcommand(1);
}

int ExitCode(const absl::Status& status) {
  switch (status.code()) {
    case absl::StatusCode::kOk:
      return kExitSuccess;
    case absl::StatusCode::kInvalidArgument:
    case absl::StatusCode::kOutOfRange:
      return kExitUsage;
    default:
      return kExitFailure;
  }
}

int Run(CLI::App& app, const std::vector<Command>& commands, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with exit code 0; every other one is bad usage.
    return app.exit(e) == 0 ? kExitSuccess : kExitUsage;
  }
  for (const Command& command : commands) {
    if (!command.app->parsed()) continue;
    const absl::Status status = command.run();
    if (!status.ok()) {
      std::cerr << app.get_name() << " " << command.app->get_name() << ": " << status.message()
                << "\n";
    }
    return ExitCode(status);
  }
  return kExitUsage;  // unreachable: the App requires one subcommand
}

}  // namespace pumatune::cli
