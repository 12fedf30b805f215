#include "client/commands/registry.h"

namespace pumatune::cli {

std::vector<Command> AddCommands(CLI::App& app) {
  return {AddSubmitCommand(app), AddWatchCommand(app),   AddJobsCommand(app),
          AddShowCommand(app),   AddHistoryCommand(app), AddBestCommand(app),
          AddCancelCommand(app), AddHealthCommand(app),  AddSimulateCommand(app),
          AddModelCommand(app),  AddGainsCommand(app)};
}

}  // namespace pumatune::cli
