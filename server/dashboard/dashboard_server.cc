#include "server/dashboard/dashboard_server.h"

#include <civetweb.h>

#include <mutex>

#include "absl/strings/str_cat.h"

namespace pumatune::server {
namespace {

const char* ReasonOf(int status) {
  switch (status) {
    case 200:
      return "OK";
    case 303:
      return "See Other";
    case 400:
      return "Bad Request";
    case 401:
      return "Unauthorized";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    case 409:
      return "Conflict";
    case 413:
      return "Payload Too Large";
    case 503:
      return "Service Unavailable";
    default:
      return "Internal Server Error";
  }
}

int Handle(mg_connection* connection, void* data) {
  auto* routes = static_cast<DashboardRoutes*>(data);
  const mg_request_info* info = mg_get_request_info(connection);
  HttpRequest request;
  request.method = info->request_method != nullptr ? info->request_method : "";
  request.path = info->local_uri != nullptr ? info->local_uri : "";
  request.query = info->query_string != nullptr ? info->query_string : "";
  if (const char* a = mg_get_header(connection, "Authorization")) request.authorization = a;
  if (const char* c = mg_get_header(connection, "Cookie")) request.cookie = c;
  request.content_length = info->content_length;
  const HttpResponse response = routes->Handle(request);
  std::string head = absl::StrCat("HTTP/1.1 ", response.status, " ", ReasonOf(response.status),
                                  "\r\nContent-Type: ", response.content_type,
                                  "\r\nContent-Length: ", response.body.size(),
                                  "\r\nX-Content-Type-Options: nosniff\r\nConnection: close\r\n");
  for (const auto& [name, value] : response.headers)
    absl::StrAppend(&head, name, ": ", value, "\r\n");
  absl::StrAppend(&head, "\r\n");
  mg_write(connection, head.data(), head.size());
  if (request.method != "HEAD") mg_write(connection, response.body.data(), response.body.size());
  return static_cast<int>(response.status);
}

}  // namespace

absl::StatusOr<std::unique_ptr<DashboardServer>> DashboardServer::Start(const std::string& address,
                                                                        DashboardRoutes* routes) {
  static std::once_flag init;
  std::call_once(init, [] { mg_init_library(0); });
  const char* options[] = {"listening_ports",
                           address.c_str(),
                           "num_threads",
                           "4",
                           "request_timeout_ms",
                           "10000",
                           "max_request_size",
                           "16384",
                           "enable_keep_alive",
                           "no",
                           nullptr};
  mg_callbacks callbacks{};
  // civetweb logs to stderr otherwise; its errors reach us as a failed start.
  callbacks.log_message = [](const mg_connection*, const char*) { return 1; };
  mg_context* context = mg_start(&callbacks, nullptr, options);
  if (context == nullptr) {
    return absl::UnavailableError(absl::StrCat("--http-listen: cannot listen on ", address));
  }
  mg_set_request_handler(context, "/", Handle, routes);
  mg_server_port ports[1]{};
  if (mg_get_server_ports(context, 1, ports) < 1) {
    mg_stop(context);
    return absl::UnavailableError(absl::StrCat("--http-listen: cannot listen on ", address));
  }
  return std::unique_ptr<DashboardServer>(new DashboardServer(context, ports[0].port));
}

DashboardServer::~DashboardServer() { mg_stop(context_); }

}  // namespace pumatune::server
