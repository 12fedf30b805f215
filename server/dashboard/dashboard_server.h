// The dashboard's HTTP server (civetweb): DashboardRoutes on a few threads of its own, so that a
// slow or stalled browser holds one of them and nothing of the gRPC services or the jobs.
// Requests time out after 10 s; request headers may hold 16 KiB (civetweb answers 413 beyond).
#pragma once

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "server/dashboard/routes.h"

struct mg_context;

namespace pumatune::server {

class DashboardServer {
 public:
  // Serves `routes` (which must outlive the server) on `address` (HOST:PORT; port 0 picks a
  // free one). UNAVAILABLE naming --http-listen when it cannot be bound.
  static absl::StatusOr<std::unique_ptr<DashboardServer>> Start(const std::string& address,
                                                                DashboardRoutes* routes);
  ~DashboardServer();
  DashboardServer(const DashboardServer&) = delete;
  DashboardServer& operator=(const DashboardServer&) = delete;

  int port() const { return port_; }

 private:
  DashboardServer(mg_context* context, int port) : context_(context), port_(port) {}

  mg_context* context_;
  int port_;
};

}  // namespace pumatune::server
