// Bad input (issue 4): with a token configured, a call without it or with a wrong one gets
// UNAUTHENTICATED, on the Coordinator service and on the WorkerPool service alike.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "absl/time/clock.h"
#include "pumatune/v1/worker.grpc.pb.h"
#include "tests/integration/cluster.h"
#include "tests/integration/job_specs.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

constexpr char kToken[] = "s3cret-token";

class AuthTest : public ClusterTest {
 protected:
  void SetUp() override {
    ClusterTest::SetUp();
    CoordinatorConfig config;
    config.token = kToken;
    ASSERT_OK(StartCoordinator(config));
  }

  // The status of a WorkerPool.Connect stream that sends Hello with `token` (none if empty).
  grpc::Status ConnectWorker(const std::string& token) {
    auto stub = v1::WorkerPool::NewStub(
        grpc::CreateChannel(worker_address(), grpc::InsecureChannelCredentials()));
    grpc::ClientContext context;
    if (!token.empty()) context.AddMetadata("authorization", "Bearer " + token);
    context.set_deadline(absl::ToChronoTime(absl::Now() + absl::Seconds(10)));
    auto stream = stub->Connect(&context);
    v1::WorkerMessage hello;
    hello.mutable_hello()->set_threads(1);
    stream->Write(hello);
    v1::CoordinatorMessage reply;
    while (stream->Read(&reply)) {
      // A Welcome means the stream was accepted: end it.
      if (reply.has_welcome()) context.TryCancel();
    }
    return stream->Finish();
  }
};

TEST_F(AuthTest, ClientCallsWithoutTheTokenAreUnauthenticated) {
  for (const std::string token : {"", "wrong-token"}) {
    SCOPED_TRACE("token '" + token + "'");
    CoordinatorClient client = Client(token);
    EXPECT_EQ(client.Submit(BenchmarkJob(1, 2, 1, 10)).status().code(),
              absl::StatusCode::kUnauthenticated);
    EXPECT_EQ(client.GetJob(1).status().code(), absl::StatusCode::kUnauthenticated);
    EXPECT_EQ(client.ListAllJobs().status().code(), absl::StatusCode::kUnauthenticated);
    EXPECT_EQ(client.Cancel(1).status().code(), absl::StatusCode::kUnauthenticated);
    EXPECT_EQ(client.GetGenerations(1).status().code(), absl::StatusCode::kUnauthenticated);
    EXPECT_EQ(client.GetBest(1).status().code(), absl::StatusCode::kUnauthenticated);
    EXPECT_EQ(client.WaitForEnd(1, absl::Seconds(10)).status().code(),
              absl::StatusCode::kUnauthenticated);
  }
  ASSERT_OK_AND_ASSIGN(const std::vector<v1::Job> jobs, Client(kToken).ListAllJobs());
  EXPECT_TRUE(jobs.empty());
}

TEST_F(AuthTest, WorkerStreamsWithoutTheTokenAreUnauthenticated) {
  EXPECT_EQ(ConnectWorker("").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(ConnectWorker("wrong-token").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(ConnectWorker(kToken).error_code(), grpc::StatusCode::CANCELLED);
}

TEST_F(AuthTest, WithTheTokenAJobRunsOnAWorkerThatHasItToo) {
  ASSERT_OK(StartWorker("wrong-token").status());
  ASSERT_OK(StartWorker(kToken).status());
  CoordinatorClient client = Client(kToken);
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(BenchmarkJob(1, 3, 1, 10)));
  ASSERT_OK_AND_ASSIGN(const v1::Job end, client.WaitForEnd(job.id(), kJobTimeout));
  EXPECT_EQ(end.state(), v1::JOB_STATE_SUCCEEDED) << end.reason();
}

using TokenFileTest = ClusterTest;

TEST_F(TokenFileTest, TheTokenCanComeFromAFile) {
  const std::string path = dir() + "/token";
  std::ofstream(path) << kToken << "\n";
  CoordinatorConfig config;
  config.extra_args = {"--token-file=" + path};
  ASSERT_OK(StartCoordinator(config));
  EXPECT_TRUE(Client(kToken).ListAllJobs().ok());
  EXPECT_EQ(Client("").ListAllJobs().status().code(), absl::StatusCode::kUnauthenticated);
}

}  // namespace
}  // namespace pumatune::integration
