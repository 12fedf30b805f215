// `pumatune health [--service S]`: grpc.health.v1 Health/Check on the coordinator; prints its
// status (SERVING, NOT_SERVING, ...), or with --json {"status": "SERVING"}. Exit code 0 only when
// SERVING.
#include <iostream>
#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "client/commands/registry.h"
#include "client/rpc/connection.h"
#include "client/rpc/coordinator_client.h"
#include "nlohmann/json.hpp"

namespace pumatune::cli {
namespace {

using grpc::health::v1::HealthCheckResponse;

struct HealthOptions {
  std::string service;
  bool json = false;
  ConnectionOptions connection;
};

absl::Status RunHealth(const HealthOptions& o) {
  const absl::StatusOr<CoordinatorClient> client = CoordinatorClient::Open(o.connection);
  if (!client.ok()) return client.status();
  const absl::StatusOr<HealthCheckResponse> response = client->CheckHealth(o.service);
  if (!response.ok()) return client->connection().Error(response.status());
  const std::string name = HealthCheckResponse::ServingStatus_Name(response->status());
  if (o.json) {
    std::cout << nlohmann::ordered_json{{"status", name}}.dump() << "\n";
  } else {
    std::cout << name << "\n";
  }
  if (response->status() == HealthCheckResponse::SERVING) return absl::OkStatus();
  return absl::UnavailableError(
      absl::StrCat("the coordinator at ", client->connection().address(), " is ", name));
}

}  // namespace

Command AddHealthCommand(CLI::App& app) {
  CLI::App* health = app.add_subcommand("health", "Check that the coordinator is serving");
  auto o = std::make_shared<HealthOptions>();
  health->add_option("--service", o->service, "Service to check (default: the whole server)");
  health->add_flag("--json", o->json, "Print {\"status\": ...} as JSON");
  AddConnectionFlags(*health, o->connection);
  return {health, [o]() { return RunHealth(*o); }};
}

}  // namespace pumatune::cli
