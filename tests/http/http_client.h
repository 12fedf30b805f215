// A blocking HTTP/1.1 client for tests of the project's HTTP endpoints (metrics, dashboard) on
// 127.0.0.1: one request per connection ("Connection: close"), the whole reply read until the
// server closes, with a receive timeout.
#pragma once

#include <map>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"

namespace pumatune::testing_http {

struct HttpResponse {
  int status = 0;                              // e.g. 200
  std::map<std::string, std::string> headers;  // names in lower case
  std::string body;
};

// Sends `request` (a whole HTTP request, headers and body) to 127.0.0.1:`port` and parses the
// reply. UNAVAILABLE when nothing listens, DEADLINE_EXCEEDED after `timeout` without the reply's
// end.
absl::StatusOr<HttpResponse> Send(int port, const std::string& request,
                                  absl::Duration timeout = absl::Seconds(10));

// GET `path` with `headers` (each "Name: value").
absl::StatusOr<HttpResponse> Get(int port, const std::string& path,
                                 const std::map<std::string, std::string>& headers = {});

}  // namespace pumatune::testing_http
