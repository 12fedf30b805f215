#include "server/dashboard/routes.h"

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include <optional>
#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "server/dashboard/assets.h"

namespace pumatune::server {
namespace {

constexpr char kCookie[] = "pumatune_token";
constexpr int kEvents = 100;
constexpr int kJobs = 100;

HttpResponse Error(int status, absl::string_view message) {
  HttpResponse r;
  r.status = status;
  // The message as a JSON string: protobuf's mapping of a Value escapes it.
  google::protobuf::Value text;
  text.set_string_value(std::string(message));
  std::string quoted;
  (void)google::protobuf::util::MessageToJsonString(text, &quoted);
  r.body = absl::StrCat("{\"error\": ", quoted, "}");
  return r;
}

int HttpStatusOf(const absl::Status& status) {
  switch (status.code()) {
    case absl::StatusCode::kNotFound:
      return 404;
    case absl::StatusCode::kInvalidArgument:
      return 400;
    case absl::StatusCode::kFailedPrecondition:
      return 409;
    case absl::StatusCode::kUnavailable:
      return 503;
    default:
      return 500;
  }
}

HttpResponse Json(const google::protobuf::Message& message) {
  HttpResponse r;
  if (!google::protobuf::util::MessageToJsonString(message, &r.body).ok()) {
    return Error(500, "the reply does not convert to JSON");
  }
  return r;
}

template <typename T>
HttpResponse JsonOr(const absl::StatusOr<T>& result) {
  if (!result.ok()) return Error(HttpStatusOf(result.status()), result.status().message());
  return Json(*result);
}

// Equal in a time that does not depend on where they differ.
bool SameToken(absl::string_view a, absl::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

// The value of `name` in a query string or a Cookie header (`separator` '&' or ';').
std::optional<std::string> Parameter(absl::string_view text, char separator,
                                     absl::string_view name) {
  for (absl::string_view pair : absl::StrSplit(text, separator)) {
    pair = absl::StripAsciiWhitespace(pair);
    if (absl::ConsumePrefix(&pair, name) && absl::ConsumePrefix(&pair, "=")) {
      return std::string(pair);
    }
  }
  return std::nullopt;
}

}  // namespace

DashboardRoutes::DashboardRoutes(store::JobStore* store, std::string token)
    : store_(store), queries_(store), token_(std::move(token)) {}

bool DashboardRoutes::Authorized(const HttpRequest& request) const {
  if (token_.empty()) return true;
  absl::string_view bearer = request.authorization;
  if (absl::ConsumePrefix(&bearer, "Bearer ") && SameToken(bearer, token_)) return true;
  const std::optional<std::string> cookie = Parameter(request.cookie, ';', kCookie);
  return cookie.has_value() && SameToken(*cookie, token_);
}

HttpResponse DashboardRoutes::Handle(const HttpRequest& request) {
  if (request.content_length > kMaxRequestBody) {
    return Error(413, absl::StrCat("a request body may hold at most ", kMaxRequestBody,
                                   " bytes; the dashboard takes none"));
  }
  if (request.method != "GET" && request.method != "HEAD") {
    HttpResponse r = Error(405, "the dashboard is read-only: GET or HEAD");
    r.headers.emplace_back("Allow", "GET, HEAD");
    return r;
  }
  // GET /?token=T: the page, and the browser keeps the token as a cookie (the page's script then
  // drops it from the address bar).
  std::optional<std::string> set_cookie;
  if (request.path == "/" && !token_.empty()) {
    if (const std::optional<std::string> token = Parameter(request.query, '&', "token")) {
      if (!SameToken(*token, token_)) return Error(401, "wrong token");
      set_cookie = absl::StrCat(kCookie, "=", token_, "; Path=/; HttpOnly; SameSite=Strict");
    }
  }
  if (!set_cookie && !Authorized(request)) {
    HttpResponse r = Error(401,
                           "this coordinator has a token: open /?token=TOKEN, or send "
                           "'Authorization: Bearer TOKEN'");
    r.headers.emplace_back("WWW-Authenticate", "Bearer");
    return r;
  }
  if (absl::StartsWith(request.path, "/api/")) return Api(request);
  if (const std::optional<Asset> asset = FindAsset(request.path)) {
    HttpResponse r;
    r.content_type = std::string(asset->content_type);
    r.body = std::string(asset->body);
    r.headers.emplace_back("Cache-Control", "no-cache");
    if (set_cookie) r.headers.emplace_back("Set-Cookie", *set_cookie);
    return r;
  }
  return Error(404, absl::StrCat("no such page: ", request.path));
}

HttpResponse DashboardRoutes::Api(const HttpRequest& request) {
  const std::vector<absl::string_view> parts =
      absl::StrSplit(absl::StripPrefix(request.path, "/api/"), '/');
  if (parts[0] != "jobs" || parts.size() > 3) {
    return Error(404, absl::StrCat("no such API: ", request.path));
  }
  if (parts.size() == 1) {
    v1::ListJobsRequest list;
    list.set_page_size(kJobs);
    return JsonOr(queries_.ListJobs(list));
  }
  int64_t job_id = 0;
  if (!absl::SimpleAtoi(parts[1], &job_id) || job_id < 1) {
    return Error(400, absl::StrCat("job id: expected a positive integer, got '", parts[1], "'"));
  }
  if (parts.size() == 2) return JsonOr(queries_.Job(job_id));
  const absl::string_view what = parts[2];
  if (what == "generations") {
    v1::GetGenerationsRequest generations;
    generations.set_job_id(job_id);
    if (const std::optional<std::string> from = Parameter(request.query, '&', "from")) {
      uint32_t g = 0;
      if (!absl::SimpleAtoi(*from, &g)) {
        return Error(400, absl::StrCat("from: expected a generation number, got '", *from, "'"));
      }
      generations.set_from_generation(g);
    }
    return JsonOr(queries_.Generations(generations));
  }
  if (what == "best") return JsonOr(queries_.Best(job_id));
  if (what == "validation") return JsonOr(queries_.Validation(job_id));
  if (what == "path") {
    v1::GetPathRequest path;
    path.set_job_id(job_id);
    return JsonOr(queries_.Path(path));
  }
  if (what == "events") {
    absl::StatusOr<std::vector<v1::JobEvent>> events = store_->RecentEvents(job_id, kEvents);
    if (!events.ok()) return Error(HttpStatusOf(events.status()), events.status().message());
    HttpResponse r;
    r.body = "{\"events\": [";
    for (size_t i = 0; i < events->size(); ++i) {
      std::string one;
      if (!google::protobuf::util::MessageToJsonString((*events)[i], &one).ok()) {
        return Error(500, "an event does not convert to JSON");
      }
      absl::StrAppend(&r.body, i > 0 ? ", " : "", one);
    }
    absl::StrAppend(&r.body, "]}");
    return r;
  }
  return Error(404, absl::StrCat("no such API: ", request.path));
}

}  // namespace pumatune::server
