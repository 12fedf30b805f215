// Every subcommand of pumatune. A command is one file, commands/<name>_command.cc, defining its
// Add function below; AddCommands lists them in the order `pumatune --help` shows them.
#pragma once

#include <vector>

#include "CLI/CLI.hpp"
#include "client/command.h"

namespace pumatune::cli {

// Adds every command to `app` and returns them.
std::vector<Command> AddCommands(CLI::App& app);

// `pumatune simulate`: runs gains on a scenario locally and prints J and the diagnostics.
Command AddSimulateCommand(CLI::App& app);

// `pumatune model fk|jacobian|rne|mass|gravity|accel`: queries a robot model.
Command AddModelCommand(CLI::App& app);

// `pumatune gains hand-tuned`: writes a gains file.
Command AddGainsCommand(CLI::App& app);

// The job commands, talking to the coordinator (client/rpc/connection.h).
// `pumatune submit`: submits a job file or a preset; --watch.
Command AddSubmitCommand(CLI::App& app);
// `pumatune watch JOB`: follows a job to its end.
Command AddWatchCommand(CLI::App& app);
// `pumatune jobs`: lists jobs.
Command AddJobsCommand(CLI::App& app);
// `pumatune show JOB`: one job.
Command AddShowCommand(CLI::App& app);
// `pumatune history JOB`: its generations.
Command AddHistoryCommand(CLI::App& app);
// `pumatune best JOB [--pick ...]`: its best gains (or a Pareto point's) as a gains file.
Command AddBestCommand(CLI::App& app);
// `pumatune pareto JOB`: a multi-objective job's Pareto front.
Command AddParetoCommand(CLI::App& app);
// `pumatune validate JOB | --gains FILE`: a controller on the validation set.
Command AddValidateCommand(CLI::App& app);
// `pumatune cancel JOB`.
Command AddCancelCommand(CLI::App& app);
// `pumatune backup FILE`: a copy of the coordinator's database.
Command AddBackupCommand(CLI::App& app);
// `pumatune health`: the coordinator's gRPC health status.
Command AddHealthCommand(CLI::App& app);
// `pumatune plan --path ...`: submits a path job (commands/plan_command.cc).
Command AddPlanCommand(CLI::App& app);
// `pumatune report JOB -o DIR`: the paper's figures as SVG and PNG, and an HTML page.
Command AddReportCommand(CLI::App& app);

}  // namespace pumatune::cli
