// `pumatune history JOB [--csv | --json]`: the job's committed generations, one row per generation
// and island (client/history_rows.h).
#include <iostream>
#include <memory>
#include <string>

#include "client/commands/registry.h"
#include "client/connection.h"
#include "client/history_rows.h"
#include "client/job_id.h"
#include "pumatune/v1/coordinator.grpc.pb.h"

namespace pumatune::cli {
namespace {

struct HistoryOptions {
  std::string job;
  bool csv = false;
  bool json = false;
  ConnectionOptions connection;
};

absl::Status RunHistory(const HistoryOptions& o) {
  const absl::StatusOr<int64_t> id = ParseJobId(o.job);
  if (!id.ok()) return id.status();
  const absl::StatusOr<Connection> connection = Connection::Open(o.connection);
  if (!connection.ok()) return connection.status();
  v1::GetGenerationsRequest request;
  request.set_job_id(*id);
  v1::GetGenerationsResponse history;
  const grpc::Status status =
      v1::Coordinator::NewStub(connection->channel())
          ->GetGenerations(connection->UnaryContext().get(), request, &history);
  if (!status.ok()) return connection->Error(status, o.job);
  if (o.json) {
    std::cout << HistoryJson(*id, history).dump(2) << "\n";
  } else {
    std::cout << (o.csv ? HistoryCsv(history) : HistoryTable(history));
  }
  return absl::OkStatus();
}

}  // namespace

Command AddHistoryCommand(CLI::App& app) {
  CLI::App* history =
      app.add_subcommand("history", "A job's generations: per island best, mean, worst, std");
  auto o = std::make_shared<HistoryOptions>();
  history->add_option("JOB", o->job, "Job id")->required();
  CLI::Option* csv = history->add_flag("--csv", o->csv, "Print CSV with a header");
  CLI::Option* json = history->add_flag("--json", o->json, "Print {\"job\", \"rows\": [...]}");
  csv->excludes(json);
  AddConnectionFlags(*history, o->connection);
  return {history, [o]() { return RunHistory(*o); }};
}

}  // namespace pumatune::cli
