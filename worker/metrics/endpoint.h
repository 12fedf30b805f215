// The HTTP endpoint Prometheus scrapes (`--metrics-listen` of the coordinator and the worker):
// GET /metrics in the text exposition format, served by prometheus-cpp's civetweb threads, so a
// slow scraper holds none of the process's own threads.
#pragma once

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "prometheus/collectable.h"
#include "prometheus/exposer.h"

namespace pumatune::metrics {

class Endpoint {
 public:
  // Listens on `address` (host:port; port 0 picks a free one) and serves `metrics`. UNAVAILABLE
  // naming `flag` when the address cannot be bound, INVALID_ARGUMENT when it is not host:port.
  static absl::StatusOr<std::unique_ptr<Endpoint>> Start(
      const std::string& address, std::shared_ptr<prometheus::Collectable> metrics,
      const std::string& flag = "--metrics-listen");

  // The port it listens on.
  int port() const { return port_; }

 private:
  Endpoint(std::unique_ptr<prometheus::Exposer> exposer,
           std::shared_ptr<prometheus::Collectable> metrics, int port);

  std::shared_ptr<prometheus::Collectable> metrics_;  // the exposer holds a weak pointer
  std::unique_ptr<prometheus::Exposer> exposer_;
  int port_;
};

}  // namespace pumatune::metrics
