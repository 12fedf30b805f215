// `pumatune best JOB [--json] [-o FILE]`: the best genome of a job as a gains file that
// `pumatune simulate --gains` reads (client/rpc/best_gains.h): written to FILE with -o, printed
// with
// --json; otherwise its fitness and a table of its genes.
#include <iostream>
#include <memory>
#include <string>

#include "client/args/job_id.h"
#include "client/commands/registry.h"
#include "client/files/gains_file.h"
#include "client/output/text_table.h"
#include "client/rpc/best_gains.h"
#include "client/rpc/connection.h"
#include "pumatune/v1/coordinator.grpc.pb.h"

namespace pumatune::cli {
namespace {

struct BestOptions {
  std::string job;
  bool json = false;
  std::string output;
  ConnectionOptions connection;
};

void PrintBest(const nlohmann::ordered_json& document) {
  std::cout << "job " << document["job"] << ": best fitness " << FormatNumber(document["fitness"])
            << " (generation " << document["generation"] << ", island " << document["island"]
            << ")\n";
  if (document.contains("verification")) {
    const nlohmann::ordered_json& v = document["verification"];
    std::cout << (v["verified"].get<bool>() ? "verified" : "UNVERIFIED")
              << ": J = " << FormatNumber(v["fitness_verify"])
              << " at tolerances 100 times tighter, "
              << FormatNumber(100 * v["rel_diff"].get<double>()) << " % from the best's\n";
  }
  TextTable table({"gene", "value"});
  for (const auto& [name, value] : document["genes"].items()) {
    table.AddRow({name, FormatNumber(value)});
  }
  std::cout << table.Format();
}

absl::Status RunBest(const BestOptions& o) {
  const absl::StatusOr<int64_t> id = ParseJobId(o.job);
  if (!id.ok()) return id.status();
  const absl::StatusOr<Connection> connection = Connection::Open(o.connection);
  if (!connection.ok()) return connection.status();
  v1::GetBestRequest request;
  request.set_job_id(*id);
  v1::GetBestResponse best;
  const grpc::Status status = v1::Coordinator::NewStub(connection->channel())
                                  ->GetBest(connection->UnaryContext().get(), request, &best);
  if (!status.ok()) return connection->Error(status, o.job);
  const absl::StatusOr<BestGains> gains = BestGainsOf(*id, best);
  if (!gains.ok()) return gains.status();

  if (!o.output.empty()) {
    const absl::Status written = WriteGainsFile(o.output, gains->gains, gains->annotations);
    if (!written.ok()) return written;
  }
  const nlohmann::ordered_json document = GainsToJson(gains->gains, gains->annotations);
  if (o.json) {
    std::cout << document.dump(2) << "\n";
  } else {
    PrintBest(document);
  }
  return absl::OkStatus();
}

}  // namespace

Command AddBestCommand(CLI::App& app) {
  CLI::App* best = app.add_subcommand(
      "best", "A job's best gains, as a gains file for `pumatune simulate --gains`");
  auto o = std::make_shared<BestOptions>();
  best->add_option("JOB", o->job, "Job id")->required();
  best->add_flag("--json", o->json, "Print the gains file");
  best->add_option("-o,--output", o->output, "Write the gains file here");
  AddConnectionFlags(*best, o->connection);
  return {best, [o]() { return RunBest(*o); }};
}

}  // namespace pumatune::cli
