// `pumatune gains hand-tuned`: writes the hand-set gains of a model as a gains file (SPEC 2):
// per joint Kp = ω² M_ii(qz), Kv = 2ζω M_ii(qz), Ma = M_ii(qz), everything else 0.
#include <iostream>
#include <memory>
#include <string>

#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "client/commands/registry.h"
#include "client/files/gains_file.h"
#include "worker/robot/dynamics.h"
#include "worker/robot/puma560.h"

namespace pumatune::cli {
namespace {

struct HandTunedOptions {
  std::string model = std::string(robot::kPuma560Akb);
  double zeta = 0.95;   // damping ratio of the reference model
  double omega = 10.0;  // natural frequency of the reference model, rad/s
  std::string output;
};

absl::Status RunHandTuned(const HandTunedOptions& o) {
  if (!(o.zeta > 0) || !(o.omega > 0)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("--zeta, --omega: must be positive, got %g and %g", o.zeta, o.omega));
  }
  const absl::StatusOr<robot::Model> model = robot::MakeModel(o.model);
  if (!model.ok()) return model.status();
  const auto data = std::make_unique<robot::Data>();
  const robot::Matrix6& M = robot::Crba(*model, *data, robot::Qz());
  const control::MracGains gains = control::HandTunedGains(M, robot::Vector6::Constant(o.zeta),
                                                           robot::Vector6::Constant(o.omega));
  const nlohmann::ordered_json annotations = {
      {"comment", absl::StrFormat("Hand-set gains: Kp = ω²·M_ii(qz), Kv = 2ζω·M_ii(qz), Ma = "
                                  "M_ii(qz), all else 0, with ζ = %g, ω = %g rad/s",
                                  o.zeta, o.omega)},
      {"model", o.model}};
  if (o.output.empty()) {
    std::cout << GainsToJson(gains, annotations).dump(2) << "\n";
    return absl::OkStatus();
  }
  return WriteGainsFile(o.output, gains, annotations);
}

}  // namespace

Command AddGainsCommand(CLI::App& app) {
  CLI::App* gains = app.add_subcommand("gains", "Write gains files");
  gains->require_subcommand(1);
  CLI::App* hand_tuned = gains->add_subcommand(
      "hand-tuned",
      "Hand-set gains: Kp = ω²·M_ii(qz), Kv = 2ζω·M_ii(qz), Ma = M_ii(qz), all else 0");
  auto o = std::make_shared<HandTunedOptions>();
  hand_tuned
      ->add_option("--model", o->model, "Robot model: " + absl::StrJoin(robot::ModelNames(), ", "))
      ->capture_default_str();
  hand_tuned->add_option("--zeta", o->zeta, "Reference-model damping ratio ζ")
      ->capture_default_str();
  hand_tuned->add_option("--omega", o->omega, "Reference-model natural frequency ω, rad/s")
      ->capture_default_str();
  hand_tuned->add_option("-o,--output", o->output, "Write to this file (default: stdout)");
  return {gains, [o]() { return RunHandTuned(*o); }};
}

}  // namespace pumatune::cli
