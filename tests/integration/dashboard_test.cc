// The coordinator's web dashboard (issue 17): its HTTP rules with a token, a stalled browser that
// costs the jobs nothing, and the page in headless Chromium, whose fitness curve grows while a job
// runs (two screenshots kept under the build as test artefacts) and whose progress counts a hybrid
// polish apart from the islands' generations.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "tests/http/http_client.h"
#include "tests/integration/cluster.h"
#include "tests/integration/job_specs.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

namespace fs = std::filesystem;
using testing_http::Get;
using testing_http::HttpResponse;

constexpr char kDashboardToken[] = "s3cret";
constexpr absl::Duration kChromiumTimeout = absl::Seconds(60);

class DashboardTest : public ClusterTest {
 protected:
  absl::Status Start() {
    CoordinatorConfig config;
    config.token = kDashboardToken;
    config.extra_args = {"--http-listen=127.0.0.1:0"};
    if (absl::Status s = StartCoordinator(config); !s.ok()) return s;
    const std::string out = coordinator().Stdout();
    const size_t at = out.find(" http=");
    if (at == std::string::npos) return absl::InternalError("no http= on the listening line");
    const std::string address = out.substr(at + 6, out.find_first_of(" \n", at + 6) - at - 6);
    if (!absl::SimpleAtoi(address.substr(address.rfind(':') + 1), &port_)) {
      return absl::InternalError(absl::StrCat("bad http= address ", address));
    }
    return absl::OkStatus();
  }

  absl::StatusOr<HttpResponse> Authorized(const std::string& path) {
    return Get(port_, path, {{"Authorization", absl::StrCat("Bearer ", kDashboardToken)}});
  }

  // Opens `fragment` (e.g. "#/jobs/1") in headless Chromium, with the token unless told not to;
  // its stderr. With `screenshot`, a PNG there; else the DOM after the page's scripts ran, in
  // `dom`.
  absl::StatusOr<std::string> Chromium(const std::string& fragment, const std::string& screenshot,
                                       std::string* dom = nullptr, bool with_token = true) {
    // A profile per run: no cookie from an earlier run opens the page.
    const std::string profile = absl::StrCat(dir(), "/chromium-profile-", ++runs_);
    std::vector<std::string> args = {"--headless",
                                     "--no-sandbox",
                                     "--disable-gpu",
                                     "--enable-logging=stderr",
                                     "--v=0",
                                     "--user-data-dir=" + profile,
                                     "--virtual-time-budget=4000",
                                     "--window-size=1280,1400"};
    args.push_back(screenshot.empty() ? "--dump-dom" : "--screenshot=" + screenshot);
    args.push_back(absl::StrCat("http://127.0.0.1:", port_, "/",
                                with_token ? absl::StrCat("?token=", kDashboardToken) : "",
                                fragment));
    absl::StatusOr<std::unique_ptr<Process>> p =
        Process::Start("/usr/bin/chromium", args, absl::StrCat(dir(), "/chromium-", runs_));
    if (!p.ok()) return p.status();
    const std::optional<int> status = (*p)->WaitExit(kChromiumTimeout);
    if (!status.has_value()) return absl::DeadlineExceededError("chromium did not end");
    if (DescribeWaitStatus(*status) != "exit 0") {
      return absl::InternalError(
          absl::StrCat("chromium: ", DescribeWaitStatus(*status), "\n", (*p)->Stderr()));
    }
    if (dom != nullptr) *dom = (*p)->Stdout();
    return (*p)->Stderr();
  }

  int port_ = 0;
  int runs_ = 0;
};

// The generations the page's chart holds: its data-generations attribute.
int ChartGenerations(const std::string& dom) {
  const std::string key = "data-generations=\"";
  const size_t at = dom.find(key);
  int n = -1;
  if (at != std::string::npos) {
    (void)absl::SimpleAtoi(
        dom.substr(at + key.size(), dom.find('"', at + key.size()) - at - key.size()), &n);
  }
  return n;
}

void ExpectNoPageErrors(const std::string& chromium_stderr) {
  for (const char* error : {"Uncaught", "Failed to load resource", "CONSOLE"}) {
    EXPECT_FALSE(absl::StrContains(chromium_stderr, error)) << chromium_stderr;
  }
}

TEST_F(DashboardTest, TheTokenGuardsEveryPathAndBadRequestsGetTheirCodes) {
  ASSERT_OK(Start());
  // Without the token, or with a wrong one: 401, for the page and the API alike.
  for (const std::string path : {"/", "/api/jobs", "/dashboard.js", "/nope"}) {
    ASSERT_OK_AND_ASSIGN(const HttpResponse none, Get(port_, path));
    EXPECT_EQ(none.status, 401) << path;
    EXPECT_EQ(none.headers.at("www-authenticate"), "Bearer") << path;
    ASSERT_OK_AND_ASSIGN(const HttpResponse wrong,
                         Get(port_, path, {{"Authorization", "Bearer s3creT"}}));
    EXPECT_EQ(wrong.status, 401) << path;
  }
  ASSERT_OK_AND_ASSIGN(const HttpResponse wrong_query, Get(port_, "/?token=nope"));
  EXPECT_EQ(wrong_query.status, 401);
  // The token in the query: the page, and a cookie that opens the API.
  ASSERT_OK_AND_ASSIGN(const HttpResponse page,
                       Get(port_, absl::StrCat("/?token=", kDashboardToken)));
  EXPECT_EQ(page.status, 200);
  EXPECT_TRUE(absl::StrContains(page.body, "<canvas id=\"fitness\">"));
  const std::string cookie = page.headers.at("set-cookie");
  EXPECT_TRUE(absl::StrContains(cookie, "HttpOnly")) << cookie;
  ASSERT_OK_AND_ASSIGN(const HttpResponse by_cookie,
                       Get(port_, "/api/jobs", {{"Cookie", cookie.substr(0, cookie.find(';'))}}));
  EXPECT_EQ(by_cookie.status, 200) << by_cookie.body;

  ASSERT_OK_AND_ASSIGN(const HttpResponse chart, Authorized("/chart.min.js"));
  EXPECT_EQ(chart.status, 200);
  EXPECT_TRUE(absl::StrContains(chart.body, "Chart.js v3.9.1"));

  // Unknown paths and jobs, bad ids, other methods, oversized bodies.
  for (const auto& [path, status] :
       std::vector<std::pair<std::string, int>>{{"/nope", 404},
                                                {"/api/nope", 404},
                                                {"/api/jobs/999", 404},
                                                {"/api/jobs/abc", 400},
                                                {"/api/jobs/1/nope", 404},
                                                {"/api/jobs/999/events", 404}}) {
    ASSERT_OK_AND_ASSIGN(const HttpResponse r, Authorized(path));
    EXPECT_EQ(r.status, status) << path << ": " << r.body;
    EXPECT_TRUE(absl::StrContains(r.body, "\"error\"")) << path << ": " << r.body;
  }
  const std::string auth = absl::StrCat("Authorization: Bearer ", kDashboardToken, "\r\n");
  ASSERT_OK_AND_ASSIGN(
      const HttpResponse post,
      testing_http::Send(port_, absl::StrCat("POST /api/jobs HTTP/1.1\r\nHost: x\r\n", auth,
                                             "Content-Length: 2\r\nConnection: close\r\n\r\n{}")));
  EXPECT_EQ(post.status, 405);
  const std::string big(200 << 10, 'x');
  ASSERT_OK_AND_ASSIGN(
      const HttpResponse oversized,
      testing_http::Send(port_, absl::StrCat("POST /api/jobs HTTP/1.1\r\nHost: x\r\n", auth,
                                             "Content-Length: ", big.size(),
                                             "\r\nConnection: close\r\n\r\n", big)));
  EXPECT_EQ(oversized.status, 413);

  // A job's pages: its JSON, and 409 for a validation it cannot have.
  ASSERT_OK(StartWorker(kDashboardToken).status());
  CoordinatorClient client = Client(kDashboardToken);
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(BenchmarkJob(/*seed=*/2, /*generations=*/3,
                                                                     /*islands=*/2,
                                                                     /*population=*/10)));
  ASSERT_OK(client.WaitForEnd(job.id(), kJobTimeout).status());
  const std::string base = absl::StrCat("/api/jobs/", job.id());
  ASSERT_OK_AND_ASSIGN(const HttpResponse one, Authorized(base));
  EXPECT_EQ(one.status, 200);
  EXPECT_TRUE(absl::StrContains(one.body, "JOB_STATE_SUCCEEDED")) << one.body;
  ASSERT_OK_AND_ASSIGN(const HttpResponse generations, Authorized(base + "/generations?from=2"));
  EXPECT_EQ(generations.status, 200);
  EXPECT_TRUE(absl::StrContains(generations.body, "\"generation\":2")) << generations.body;
  EXPECT_FALSE(absl::StrContains(generations.body, "\"generation\":1,")) << generations.body;
  ASSERT_OK_AND_ASSIGN(const HttpResponse bad_from, Authorized(base + "/generations?from=x"));
  EXPECT_EQ(bad_from.status, 400);
  ASSERT_OK_AND_ASSIGN(const HttpResponse validation, Authorized(base + "/validation"));
  EXPECT_EQ(validation.status, 409) << validation.body;
  ASSERT_OK_AND_ASSIGN(const HttpResponse events, Authorized(base + "/events"));
  EXPECT_EQ(events.status, 200);
  EXPECT_TRUE(absl::StrContains(events.body, "generation 3 committed")) << events.body;
}

// Sockets that send half a request and then nothing: each holds a server thread until the
// request timeout.
std::vector<int> StalledBrowsers(int port, int n) {
  std::vector<int> fds;
  for (int i = 0; i < n; ++i) {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port = htons(static_cast<uint16_t>(port));
    if (connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0) {
      const char partial[] = "GET /api/jobs HTTP/1.1\r\nHost: x\r\n";
      (void)send(fd, partial, sizeof(partial) - 1, MSG_NOSIGNAL);
    }
    fds.push_back(fd);
  }
  return fds;
}

TEST_F(DashboardTest, StalledBrowsersCostTheJobsAndTheApiNothing) {
  ASSERT_OK(Start());
  ASSERT_OK(StartWorker(kDashboardToken).status());
  const std::vector<int> stalled = StalledBrowsers(port_, 16);  // more than its 4 threads
  CoordinatorClient client = Client(kDashboardToken);
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(BenchmarkJob(/*seed=*/4, /*generations=*/5,
                                                                     /*islands=*/2,
                                                                     /*population=*/10)));
  ASSERT_OK_AND_ASSIGN(const v1::Job end, client.WaitForEnd(job.id(), kJobTimeout));
  EXPECT_EQ(end.state(), v1::JOB_STATE_SUCCEEDED) << end.reason();
  ASSERT_OK_AND_ASSIGN(const std::vector<v1::Job> jobs, client.ListAllJobs());
  EXPECT_EQ(jobs.size(), 1u);
  for (int fd : stalled) close(fd);
}

TEST_F(DashboardTest, ThePageLoadsCleanlyAndItsCurveGrowsWhileTheJobRuns) {
  ASSERT_OK(Start());
  ASSERT_OK(StartWorker(kDashboardToken).status());
  CoordinatorClient client = Client(kDashboardToken);
  ASSERT_OK_AND_ASSIGN(const v1::Job job,
                       client.Submit(MracJob(/*seed=*/5, /*generations=*/200, /*islands=*/2,
                                             /*population=*/8)));
  const std::string fragment = absl::StrCat("#/jobs/", job.id());
  const fs::path artifacts = fs::path(PUMATUNE_TEST_ARTIFACTS);
  fs::remove_all(artifacts);
  fs::create_directories(artifacts);

  ASSERT_OK(client.WaitForGeneration(job.id(), 2, kJobTimeout).status());
  std::string dom;
  ASSERT_OK_AND_ASSIGN(const std::string first_log, Chromium(fragment, "", &dom));
  ExpectNoPageErrors(first_log);
  const int first = ChartGenerations(dom);
  EXPECT_GE(first, 3) << dom;
  EXPECT_TRUE(absl::StrContains(dom, "RUNNING")) << dom;
  ASSERT_OK_AND_ASSIGN(const std::string first_shot,
                       Chromium(fragment, (artifacts / "dashboard-1.png").string()));
  ExpectNoPageErrors(first_shot);

  ASSERT_OK(
      client.WaitForGeneration(job.id(), static_cast<uint32_t>(first + 3), kJobTimeout).status());
  ASSERT_OK_AND_ASSIGN(const std::string second_log, Chromium(fragment, "", &dom));
  ExpectNoPageErrors(second_log);
  EXPECT_GT(ChartGenerations(dom), first) << dom;
  ASSERT_OK_AND_ASSIGN(const std::string second_shot,
                       Chromium(fragment, (artifacts / "dashboard-2.png").string()));
  ExpectNoPageErrors(second_shot);
  for (const char* png : {"dashboard-1.png", "dashboard-2.png"}) {
    EXPECT_GT(fs::file_size(artifacts / png), 10000u) << png;
  }
  // The jobs list too.
  ASSERT_OK_AND_ASSIGN(const std::string list_log, Chromium("#/", "", &dom));
  ExpectNoPageErrors(list_log);
  EXPECT_TRUE(absl::StrContains(dom, absl::StrCat("href=\"#/jobs/", job.id(), "\""))) << dom;
  // A browser without the token gets the refusal, not the page.
  ASSERT_OK(Chromium(fragment, "", &dom, /*with_token=*/false).status());
  EXPECT_TRUE(absl::StrContains(dom, "this coordinator has a token")) << dom;
  EXPECT_FALSE(absl::StrContains(dom, "fitness-box")) << dom;
  std::cout << "dashboard screenshots: " << artifacts.string() << "\n";
  ASSERT_OK(client.Cancel(job.id()).status());
}

TEST_F(DashboardTest, ThePagesCountTheIslandsGenerationsAndThePolishsApart) {
  ASSERT_OK(Start());
  ASSERT_OK(StartWorker(kDashboardToken).status());
  CoordinatorClient client = Client(kDashboardToken);
  ASSERT_OK_AND_ASSIGN(const v1::Job submitted, client.Submit(EarlyPolishedBenchmarkJob(42)));
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.WaitForEnd(submitted.id(), kJobTimeout));
  ASSERT_EQ(job.state(), v1::JOB_STATE_SUCCEEDED) << job.reason();
  ASSERT_TRUE(job.has_polish_from());
  const uint32_t islands = job.polish_from() - 1;
  ASSERT_LT(islands, job.spec().stopping().generations());
  const std::string progress = absl::StrCat(islands, "/", job.spec().stopping().generations(),
                                            " + polish ", job.generation() - islands);
  for (const std::string fragment : {std::string("#/"), absl::StrCat("#/jobs/", job.id())}) {
    std::string dom;
    ASSERT_OK_AND_ASSIGN(const std::string log, Chromium(fragment, "", &dom));
    ExpectNoPageErrors(log);
    EXPECT_TRUE(absl::StrContains(dom, progress)) << fragment << ": " << progress << " in\n" << dom;
  }
}

}  // namespace
}  // namespace pumatune::integration
