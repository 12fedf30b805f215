// `pumatune report JOB -o DIR [--local] [--points 1,148]`: the paper's figures for a stored job
// (client/report/report.h): PNG and SVG images drawn by gnuplot, their .gp scripts and .dat data,
// and DIR/index.html with the figures, the diagnostics tables, the spec, seed and best genes.
// `pumatune report JOB1 JOB2 ... -o DIR`: up to 4 MRAC jobs compared (client/report/comparison.h).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client/args/job_id.h"
#include "client/commands/registry.h"
#include "client/report/report.h"
#include "client/rpc/connection.h"
#include "client/rpc/coordinator_client.h"

namespace pumatune::cli {
namespace {

struct ReportCommandOptions {
  std::vector<std::string> jobs;
  std::string dir;
  bool local = false;
  std::vector<uint32_t> points;
  ConnectionOptions connection;
};

absl::Status RunReport(const ReportCommandOptions& o) {
  std::vector<int64_t> ids;
  for (const std::string& job : o.jobs) {
    const absl::StatusOr<int64_t> id = ParseJobId(job);
    if (!id.ok()) return id.status();
    ids.push_back(*id);
  }
  if (ids.size() > 1 && !o.points.empty()) {
    return absl::InvalidArgumentError("--points: for the report of one path job, not a comparison");
  }
  const absl::StatusOr<CoordinatorClient> client = CoordinatorClient::Open(o.connection);
  if (!client.ok()) return client.status();
  report::ReportOptions options;
  options.job_id = ids[0];
  options.compare.assign(ids.begin() + 1, ids.end());
  options.dir = o.dir;
  options.local = o.local;
  options.points = o.points;
  const absl::StatusOr<std::vector<std::string>> files = report::WriteReport(*client, options);
  if (!files.ok()) return files.status();
  std::cout << "wrote " << files->size() << " files and their data to " << o.dir << "; open "
            << o.dir << "/" << files->back() << "\n";
  return absl::OkStatus();
}

}  // namespace

Command AddReportCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "report", "The paper's figures for a job: images, gnuplot scripts, data and index.html");
  auto o = std::make_shared<ReportCommandOptions>();
  sub->add_option("JOB", o->jobs, "Job id; 2 to 4 ids compare MRAC jobs side by side")
      ->required()
      ->expected(1, 4);
  sub->add_option("-o,--output", o->dir, "Directory to write the report in (created)")->required();
  sub->add_flag("--local", o->local,
                "Re-simulate the best gains in process instead of on the coordinator "
                "(TraceGenome); the result is the same");
  sub->add_option("--points", o->points,
                  "Path jobs: the points whose GA convergence Fig. 20 shows, e.g. 1,148 "
                  "(default: the first and the last)")
      ->delimiter(',');
  AddConnectionFlags(*sub, o->connection);
  return {sub, [o]() { return RunReport(*o); }};
}

}  // namespace pumatune::cli
