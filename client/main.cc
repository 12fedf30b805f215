// pumatune: the command-line client. Builds the CLI11 App with every command and runs it.
#include "client/cli.h"
#include "client/commands/registry.h"
#include "worker/sim/portable_libm.h"

int main(int argc, char** argv) {
  pumatune::sim::UsePortableLibm(argv);  // libm as on every other machine (portable_libm.h)
  CLI::App app("", "pumatune");
  pumatune::cli::ConfigureApp(app);
  const std::vector<pumatune::cli::Command> commands = pumatune::cli::AddCommands(app);
  return pumatune::cli::Run(app, commands, argc, argv);
}
