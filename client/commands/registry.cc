#include "client/commands/registry.h"

namespace pumatune::cli {

std::vector<Command> AddCommands(CLI::App& app) {
  return {AddSubmitCommand(app),   AddPlanCommand(app),   AddWatchCommand(app),
          AddJobsCommand(app),     AddShowCommand(app),   AddHistoryCommand(app),
          AddBestCommand(app),     AddParetoCommand(app), AddValidateCommand(app),
          AddCancelCommand(app),   AddBackupCommand(app), AddHealthCommand(app),
          AddSimulateCommand(app), AddModelCommand(app),  AddGainsCommand(app),
          AddReportCommand(app)};
}

}  // namespace pumatune::cli
