// What the dashboard answers (`pumatune-coordinator --http-listen`): its page and its assets, and a
// read-only JSON API over JobQueries, which the page polls. Pure: a request in, a response out, so
// the rules are tested without a socket (dashboard_server.h serves them).
//   GET /                                the page (index.html, dashboard.js, .css, chart.min.js)
//   GET /api/jobs                        ListJobsResponse, the 100 newest jobs
//   GET /api/jobs/{id}                   Job
//   GET /api/jobs/{id}/generations?from=G   GetGenerationsResponse from generation G
//   GET /api/jobs/{id}/best              GetBestResponse
//   GET /api/jobs/{id}/validation        Validation
//   GET /api/jobs/{id}/path              GetPathResponse (path jobs)
//   GET /api/jobs/{id}/events            {"events": [JobEvent...]}, the last 100
// Thread-safe (JobQueries and the store are): the server calls Handle from its threads.
// JSON is protobuf's JSON mapping (lowerCamelCase, int64 as strings). Errors are JSON
// {"error": "..."} with 400 (a bad id or parameter), 404 (no such path or job), 409 (nothing yet,
// e.g. no validation before the job succeeds), 405 (a method other than GET or HEAD), 413 (a body
// beyond kMaxRequestBody), 401 (no or a wrong token), 500 or 503 (the store).
// The token, when set, is the API's: "Authorization: Bearer TOKEN", or the cookie that
// GET /?token=TOKEN sets (HttpOnly, SameSite=Strict) with the page.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "server/jobs/queries/job_queries.h"
#include "server/store/job_store.h"

namespace pumatune::server {

inline constexpr int64_t kMaxRequestBody = 64 << 10;

struct HttpRequest {
  std::string method;         // "GET"
  std::string path;           // "/api/jobs/3", decoded
  std::string query;          // "from=4", undecoded
  std::string authorization;  // the header's value, or ""
  std::string cookie;         // the Cookie header's value, or ""
  int64_t content_length = 0;
};

struct HttpResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;  // beyond Content-Type and -Length
};

class DashboardRoutes {
 public:
  // `token` empty: every request is allowed.
  DashboardRoutes(store::JobStore* store, std::string token);

  HttpResponse Handle(const HttpRequest& request);

 private:
  bool Authorized(const HttpRequest& request) const;
  HttpResponse Api(const HttpRequest& request);

  store::JobStore* store_;
  JobQueries queries_;
  std::string token_;
};

}  // namespace pumatune::server
