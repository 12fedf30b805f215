// `pumatune history JOB [--point K ...] [--csv | --json]`: the job's committed generations, one
// row per generation and island (client/output/history_rows.h); for a path job its waypoints, or
// with
// --point the generations of those points' GAs (client/output/path_history_rows.h).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client/commands/registry.h"
#include "client/output/fitness_text.h"
#include "client/output/history_rows.h"
#include "client/output/path_history_rows.h"
#include "client/rpc/connection.h"
#include "client/rpc/coordinator_client.h"
#include "client/rpc/job_target.h"

namespace pumatune::cli {
namespace {

struct HistoryOptions {
  std::string job;
  bool csv = false;
  bool json = false;
  std::vector<uint32_t> points;
  ConnectionOptions connection;
};

void Print(const HistoryOptions& o, int64_t job_id, const NumberTable& table) {
  if (o.json) {
    std::cout << TableJson(job_id, table).dump(2) << "\n";
  } else {
    std::cout << (o.csv ? TableCsv(table) : TableText(table));
  }
}

absl::Status PathHistory(const HistoryOptions& o, const CoordinatorClient& client, int64_t job_id) {
  v1::GetPathRequest request;
  request.set_job_id(job_id);
  request.mutable_history_points()->Add(o.points.begin(), o.points.end());
  const absl::StatusOr<v1::GetPathResponse> path = client.GetPath(request);
  if (!path.ok()) return client.connection().Error(path.status(), o.job);
  Print(o, job_id, o.points.empty() ? WaypointRows(*path) : PointGenerationRows(*path));
  return absl::OkStatus();
}

absl::Status RunHistory(const HistoryOptions& o) {
  const absl::StatusOr<JobTarget> target = OpenJobTarget(o.job, o.connection);
  if (!target.ok()) return target.status();
  const int64_t id = target->id;
  const CoordinatorClient& client = target->client;
  const absl::StatusOr<v1::Job> job = FetchJob(client, id);
  if (!job.ok()) return job.status();
  if (job->spec().has_path()) return PathHistory(o, client, id);
  if (!o.points.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("--point: job ", id, " is a tuning job; --point is for path jobs"));
  }
  const absl::StatusOr<v1::GetGenerationsResponse> history = client.GetGenerations(id);
  if (!history.ok()) return client.connection().Error(history.status(), std::to_string(id));
  if (o.json) {
    std::cout << HistoryJson(id, *history).dump(2) << "\n";
  } else {
    std::cout << (o.csv ? HistoryCsv(*history)
                        : HistoryTable(*history, EncodesViolation(job->spec())));
  }
  return absl::OkStatus();
}

}  // namespace

Command AddHistoryCommand(CLI::App& app) {
  CLI::App* history =
      app.add_subcommand("history",
                         "A job's generations: per island best, mean, worst, std (a path job: "
                         "its waypoints, or with --point the GA history of points)");
  auto o = std::make_shared<HistoryOptions>();
  history->add_option("JOB", o->job, "Job id")->required();
  CLI::Option* csv = history->add_flag("--csv", o->csv, "Print CSV with a header");
  CLI::Option* json = history->add_flag("--json", o->json, "Print {\"job\", \"rows\": [...]}");
  csv->excludes(json);
  history->add_option("--point", o->points,
                      "Path jobs: the generations of this point's GA (1..N; repeatable)");
  AddConnectionFlags(*history, o->connection);
  return {history, [o]() { return RunHistory(*o); }};
}

}  // namespace pumatune::cli
