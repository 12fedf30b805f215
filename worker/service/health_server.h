// Standard gRPC health checking (grpc.health.v1.Health) on its own port: the overall service ""
// is SERVING while the worker holds a stream to the coordinator, NOT_SERVING otherwise.
#pragma once

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "grpcpp/generic/async_generic_service.h"
#include "grpcpp/server.h"

namespace pumatune::worker {

class HealthServer {
 public:
  // Listens on `address` (HOST:PORT; port 0 picks a free one), NOT_SERVING to start with.
  static absl::StatusOr<std::unique_ptr<HealthServer>> Start(const std::string& address);
  ~HealthServer();

  void SetServing(bool serving);
  int port() const { return port_; }

 private:
  HealthServer() = default;
  // Answers UNIMPLEMENTED to any other method. gRPC 1.51 will not build a server whose only
  // service is the default health service (it is added after the builder's check for one).
  grpc::CallbackGenericService unimplemented_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
};

}  // namespace pumatune::worker
