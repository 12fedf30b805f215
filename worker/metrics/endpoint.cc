#include "worker/metrics/endpoint.h"

#include <exception>
#include <utility>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"

namespace pumatune::metrics {

absl::StatusOr<std::unique_ptr<Endpoint>> Endpoint::Start(
    const std::string& address, std::shared_ptr<prometheus::Collectable> metrics,
    const std::string& flag) {
  const size_t colon = address.rfind(':');
  int port = -1;
  if (colon == std::string::npos || !absl::SimpleAtoi(address.substr(colon + 1), &port) ||
      port < 0 || port > 65535) {
    return absl::InvalidArgumentError(
        absl::StrCat(flag, ": expected host:port (port 0 picks a free one), got '", address, "'"));
  }
  std::unique_ptr<prometheus::Exposer> exposer;
  try {
    // One thread: a scrape is a few microseconds of formatting.
    exposer = std::make_unique<prometheus::Exposer>(address, 1);
  } catch (const std::exception& e) {
    return absl::UnavailableError(
        absl::StrCat(flag, ": cannot listen on ", address, ": ", e.what()));
  }
  const std::vector<int> ports = exposer->GetListeningPorts();
  if (ports.empty()) {
    return absl::UnavailableError(absl::StrCat(flag, ": cannot listen on ", address));
  }
  exposer->RegisterCollectable(metrics);
  return std::unique_ptr<Endpoint>(new Endpoint(std::move(exposer), std::move(metrics), ports[0]));
}

Endpoint::Endpoint(std::unique_ptr<prometheus::Exposer> exposer,
                   std::shared_ptr<prometheus::Collectable> metrics, int port)
    : metrics_(std::move(metrics)), exposer_(std::move(exposer)), port_(port) {}

}  // namespace pumatune::metrics
