// The dashboard's rules without a socket: the token, methods, sizes, paths, and the API's JSON
// over a real store file.
#include "server/dashboard/routes.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "absl/strings/match.h"
#include "server/store/job_store.h"

namespace pumatune::server {
namespace {

class DashboardRoutesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = std::filesystem::temp_directory_path() /
            ("dashboard_routes_test_" + std::to_string(::getpid()) + ".db");
    std::filesystem::remove(path_);
    store_ = *store::JobStore::Open(path_.string());
  }
  void TearDown() override {
    store_.reset();
    for (const char* suffix : {"", "-wal", "-shm"})
      std::filesystem::remove(path_.string() + suffix);
  }

  static HttpRequest Get(const std::string& path, const std::string& authorization = "") {
    HttpRequest r;
    r.method = "GET";
    r.path = path;
    r.authorization = authorization;
    return r;
  }

  std::filesystem::path path_;
  std::unique_ptr<store::JobStore> store_;
};

TEST_F(DashboardRoutesTest, WithoutATokenEverythingIsOpen) {
  DashboardRoutes routes(store_.get(), "");
  const HttpResponse page = routes.Handle(Get("/"));
  EXPECT_EQ(page.status, 200);
  EXPECT_EQ(page.content_type, "text/html; charset=utf-8");
  EXPECT_TRUE(absl::StrContains(page.body, "/chart.min.js"));
  EXPECT_EQ(routes.Handle(Get("/dashboard.css")).content_type, "text/css; charset=utf-8");
  EXPECT_EQ(routes.Handle(Get("/api/jobs")).status, 200);
}

TEST_F(DashboardRoutesTest, TheTokenComesAsABearerOrAsTheCookieThatTheQuerySets) {
  DashboardRoutes routes(store_.get(), "tok");
  EXPECT_EQ(routes.Handle(Get("/api/jobs")).status, 401);
  EXPECT_EQ(routes.Handle(Get("/api/jobs", "Bearer to")).status, 401);
  EXPECT_EQ(routes.Handle(Get("/api/jobs", "Bearer tokk")).status, 401);
  EXPECT_EQ(routes.Handle(Get("/api/jobs", "Basic tok")).status, 401);
  EXPECT_EQ(routes.Handle(Get("/api/jobs", "Bearer tok")).status, 200);

  HttpRequest query = Get("/");
  query.query = "x=1&token=tok";
  const HttpResponse page = routes.Handle(query);
  ASSERT_EQ(page.status, 200);
  std::string cookie;
  for (const auto& [name, value] : page.headers) {
    if (name == "Set-Cookie") cookie = value;
  }
  EXPECT_EQ(cookie, "pumatune_token=tok; Path=/; HttpOnly; SameSite=Strict");
  // The query opens the page only, not the API.
  HttpRequest api_query = Get("/api/jobs");
  api_query.query = "token=tok";
  EXPECT_EQ(routes.Handle(api_query).status, 401);

  HttpRequest with_cookie = Get("/api/jobs");
  with_cookie.cookie = "theme=dark; pumatune_token=tok";
  EXPECT_EQ(routes.Handle(with_cookie).status, 200);
  with_cookie.cookie = "pumatune_token=tok2";
  EXPECT_EQ(routes.Handle(with_cookie).status, 401);
}

TEST_F(DashboardRoutesTest, ReadOnlySmallAndKnownPathsOnly) {
  DashboardRoutes routes(store_.get(), "");
  HttpRequest post = Get("/api/jobs");
  post.method = "POST";
  EXPECT_EQ(routes.Handle(post).status, 405);
  HttpRequest big = Get("/api/jobs");
  big.content_length = kMaxRequestBody + 1;
  EXPECT_EQ(routes.Handle(big).status, 413);
  HttpRequest head = Get("/");
  head.method = "HEAD";
  EXPECT_EQ(routes.Handle(head).status, 200);
  for (const char* path : {"/index.htm", "/api", "/api/", "/api/workers", "/api/jobs/1/x/y",
                           "/api/jobs/7", "/api/jobs/7/events"}) {
    EXPECT_EQ(routes.Handle(Get(path)).status, 404) << path;
  }
  for (const char* path : {"/api/jobs/0", "/api/jobs/-3", "/api/jobs/1e3", "/api/jobs/x/best"}) {
    const HttpResponse r = routes.Handle(Get(path));
    EXPECT_EQ(r.status, 400) << path;
    EXPECT_TRUE(absl::StrContains(r.body, "job id: expected a positive integer")) << r.body;
  }
}

TEST_F(DashboardRoutesTest, AJobItsEventsAndAnErrorAsJson) {
  v1::JobSpec spec;
  spec.set_name("routes \"quoted\"");
  spec.mutable_benchmark()->set_dimension(2);
  const int64_t id = *store_->CreateJob(spec);
  DashboardRoutes routes(store_.get(), "");
  const HttpResponse job = routes.Handle(Get("/api/jobs/" + std::to_string(id)));
  EXPECT_EQ(job.status, 200);
  EXPECT_TRUE(absl::StrContains(job.body, "\"state\":\"JOB_STATE_QUEUED\"")) << job.body;
  EXPECT_TRUE(absl::StrContains(job.body, "routes \\\"quoted\\\"")) << job.body;
  const HttpResponse events = routes.Handle(Get("/api/jobs/" + std::to_string(id) + "/events"));
  EXPECT_EQ(events.status, 200);
  EXPECT_TRUE(absl::StartsWith(events.body, "{\"events\": [")) << events.body;
  // Before any generation: 409, the message a JSON string.
  const HttpResponse best = routes.Handle(Get("/api/jobs/" + std::to_string(id) + "/best"));
  EXPECT_EQ(best.status, 409) << best.body;
  EXPECT_TRUE(absl::StartsWith(best.body, "{\"error\": \"")) << best.body;
}

}  // namespace
}  // namespace pumatune::server
