// `pumatune validate JOB [--json]`: a succeeded MRAC tuning job's best on the validation set
// (worker/sim/validation.h), as the coordinator stored it; `pumatune validate --gains FILE`
// runs the same set in process, with the adaptation options given as flags.
#include <iostream>
#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "client/args/job_id.h"
#include "client/commands/registry.h"
#include "client/files/gains_file.h"
#include "client/output/proto_json.h"
#include "client/output/validation_table.h"
#include "client/rpc/connection.h"
#include "pumatune/v1/coordinator.grpc.pb.h"
#include "worker/control/adaptation.h"
#include "worker/problems/validation_runs.h"
#include "worker/robot/puma560.h"

namespace pumatune::cli {
namespace {

struct ValidateOptions {
  std::string job;
  std::string gains;
  std::string model = "puma560-akb";
  double sigma = 0;
  bool project = false;
  bool anti_windup = false;
  bool json = false;
  ConnectionOptions connection;
};

absl::StatusOr<v1::Validation> InProcess(const ValidateOptions& o) {
  absl::StatusOr<robot::Model> model = robot::MakeModel(o.model);
  if (!model.ok())
    return absl::InvalidArgumentError(absl::StrCat("--model: ", model.status().message()));
  sim::SimOptions options;
  options.adaptation.sigma = o.sigma;
  options.adaptation.project = o.project;
  if (o.project) {
    options.adaptation.lo[control::kKp] = 0;
    options.adaptation.lo[control::kKv] = 0;
  }
  options.adaptation.freeze_on_saturation = o.anti_windup;
  if (absl::Status status = control::ValidateAdaptationOptions(options.adaptation); !status.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("--", status.message()));
  }
  absl::StatusOr<control::MracGains> gains = ReadGainsFile(o.gains);
  if (!gains.ok()) return gains.status();
  return problems::ValidateGains(*model, *gains, options);
}

absl::StatusOr<v1::Validation> OnCoordinator(const ValidateOptions& o) {
  const absl::StatusOr<int64_t> id = ParseJobId(o.job);
  if (!id.ok()) return id.status();
  const absl::StatusOr<Connection> connection = Connection::Open(o.connection);
  if (!connection.ok()) return connection.status();
  v1::GetValidationRequest request;
  request.set_job_id(*id);
  v1::Validation validation;
  const grpc::Status status =
      v1::Coordinator::NewStub(connection->channel())
          ->GetValidation(connection->UnaryContext().get(), request, &validation);
  if (!status.ok()) return connection->Error(status, o.job);
  return validation;
}

absl::Status RunValidate(const ValidateOptions& o) {
  if (o.job.empty() == o.gains.empty()) {
    return absl::InvalidArgumentError("expected a job id (JOB) or --gains FILE, not both");
  }
  if (!o.job.empty() && (o.sigma != 0 || o.project || o.anti_windup)) {
    return absl::InvalidArgumentError(
        "--sigma, --project, --anti-windup: with --gains only (a job validates with its own)");
  }
  absl::StatusOr<v1::Validation> validation = o.job.empty() ? InProcess(o) : OnCoordinator(o);
  if (!validation.ok()) return validation.status();
  if (o.json) {
    std::cout << ProtoToJson(*validation).dump(2) << "\n";
  } else {
    std::cout << ValidationTable(*validation);
  }
  return absl::OkStatus();
}

}  // namespace

Command AddValidateCommand(CLI::App& app) {
  CLI::App* validate = app.add_subcommand(
      "validate",
      "A tuned controller on the validation set: 3 scenarios x {unlimited, Table 4} x payload "
      "{0, 1.25, 2.5 kg} x friction {0.8, 1.2}, plus a 20 s sinusoid");
  auto o = std::make_shared<ValidateOptions>();
  validate->add_option("JOB", o->job, "A succeeded MRAC tuning job's id");
  validate->add_option("--gains", o->gains, "Validate this gains file in process instead");
  validate->add_option("--model", o->model, "With --gains: the robot model")->capture_default_str();
  validate->add_option("--sigma", o->sigma, "With --gains: sigma-modification's leakage, 1/s");
  validate->add_flag("--project", o->project, "With --gains: keep Kp(t), Kv(t) >= 0 by projection");
  validate->add_flag("--anti-windup", o->anti_windup,
                     "With --gains: curb adaptation while a joint saturates");
  validate->add_flag("--json", o->json, "Print the Validation as JSON");
  AddConnectionFlags(*validate, o->connection);
  return {validate, [o]() { return RunValidate(*o); }};
}

}  // namespace pumatune::cli
