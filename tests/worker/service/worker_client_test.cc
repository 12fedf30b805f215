// The worker's wiring over a real channel, against a scripted in-process WorkerPool: Hello with
// the threads and token, results for a batch, heartbeats when idle, a worker started before its
// coordinator, reconnection after the coordinator goes away, and the drain on Stop.
#include "worker/service/worker_client.h"

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include "grpcpp/security/server_credentials.h"
#include "grpcpp/server.h"
#include "grpcpp/server_builder.h"
#include "worker/problems/benchmark.h"

namespace pumatune::worker {
namespace {

using std::chrono::seconds;

// Welcomes every worker, sends one sphere problem and one batch, and records what comes back.
class FakeCoordinator final : public v1::WorkerPool::Service {
 public:
  grpc::Status Connect(
      grpc::ServerContext* context,
      grpc::ServerReaderWriter<v1::CoordinatorMessage, v1::WorkerMessage>* stream) override {
    v1::WorkerMessage message;
    if (!stream->Read(&message) || !message.has_hello()) {
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "hello: expected first");
    }
    const auto auth = context->client_metadata().find("authorization");
    Record(message, auth == context->client_metadata().end()
                        ? ""
                        : std::string(auth->second.data(), auth->second.size()));
    v1::CoordinatorMessage welcome;
    welcome.mutable_welcome()->set_worker_id("w1");
    welcome.mutable_welcome()->set_heartbeat_interval_s(0.2);
    v1::CoordinatorMessage problem;
    problem.mutable_problem()->set_problem_id("sphere");
    problem.mutable_problem()->mutable_benchmark()->set_function(v1::BENCHMARK_FUNCTION_SPHERE);
    problem.mutable_problem()->mutable_benchmark()->set_dimension(2);
    v1::CoordinatorMessage batch;
    for (uint64_t id = 1; id <= 3; ++id) {
      v1::Task* task = batch.mutable_batch()->add_tasks();
      task->set_task_id(id);
      task->set_attempt(1);
      task->set_problem_id("sphere");
      task->add_genome(static_cast<double>(id));
      task->add_genome(1.0);
      task->set_deadline_s(10);
    }
    stream->Write(welcome);
    stream->Write(problem);
    stream->Write(batch);
    while (stream->Read(&message)) Record(message, "");
    return grpc::Status::OK;
  }

  // Waits up to 10 s for `predicate` over what the workers sent.
  template <typename Predicate>
  bool WaitFor(Predicate predicate) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, seconds(10), [&] { return predicate(*this); });
  }

  std::vector<v1::Hello> hellos;
  std::vector<std::string> authorizations;
  std::map<uint64_t, v1::Result> results;
  int heartbeats = 0;

 private:
  void Record(const v1::WorkerMessage& message, const std::string& authorization) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (message.has_hello()) {
        hellos.push_back(message.hello());
        authorizations.push_back(authorization);
      }
      for (const v1::Result& result : message.results().results()) {
        results[result.task_id()] = result;
      }
      if (message.has_heartbeat()) ++heartbeats;
    }
    changed_.notify_all();
  }

  std::mutex mutex_;
  std::condition_variable changed_;
};

std::unique_ptr<grpc::Server> Serve(FakeCoordinator& service, const std::string& address,
                                    int* port = nullptr) {
  grpc::ServerBuilder builder;
  builder.AddListeningPort(address, grpc::InsecureServerCredentials(), port);
  builder.RegisterService(&service);
  return builder.BuildAndStart();
}

// A free loopback port: bound once by a server that is then shut down.
int FreePort() {
  FakeCoordinator service;
  int port = 0;
  std::unique_ptr<grpc::Server> server = Serve(service, "127.0.0.1:0", &port);
  server->Shutdown();
  return port;
}

class WorkerClientTest : public ::testing::Test {
 protected:
  void StartWorker(const std::string& coordinator) {
    options_.coordinator = coordinator;
    options_.threads = 2;
    options_.token = "s3cret";
    options_.name = "test-worker";
    client_ = std::make_unique<WorkerClient>(
        options_,
        [this](bool connected) {
          std::lock_guard<std::mutex> lock(mutex_);
          connected_ = connected;
          connections_ += connected ? 1 : 0;
        },
        metrics_);
    run_ = std::thread([this] { client_->Run(); });
  }

  void StopWorker() {
    client_->Stop();
    run_.join();
  }

  bool Connected() {
    std::lock_guard<std::mutex> lock(mutex_);
    return connected_;
  }

  WorkerOptions options_;
  metrics::WorkerMetrics metrics_{2};
  std::unique_ptr<WorkerClient> client_;
  std::thread run_;
  std::mutex mutex_;
  bool connected_ = false;
  int connections_ = 0;
};

bool HasAllResults(const FakeCoordinator& c) { return c.results.size() == 3; }

TEST_F(WorkerClientTest, EvaluatesABatchSendsHeartbeatsAndDrainsOnStop) {
  FakeCoordinator coordinator;
  int port = 0;
  std::unique_ptr<grpc::Server> server = Serve(coordinator, "127.0.0.1:0", &port);
  StartWorker("127.0.0.1:" + std::to_string(port));

  ASSERT_TRUE(coordinator.WaitFor(HasAllResults));
  ASSERT_EQ(coordinator.hellos.size(), 1u);
  EXPECT_EQ(coordinator.hellos[0].threads(), 2u);
  EXPECT_EQ(coordinator.authorizations[0], "Bearer s3cret");
  for (uint64_t id = 1; id <= 3; ++id) {
    const v1::Result& result = coordinator.results.at(id);
    EXPECT_EQ(result.error(), "");
    EXPECT_EQ(result.attempt(), 1u);
    EXPECT_EQ(result.fitness(),
              problems::Sphere(std::vector<double>{static_cast<double>(id), 1.0}));
  }
  EXPECT_TRUE(Connected());
  EXPECT_TRUE(coordinator.WaitFor([](const FakeCoordinator& c) { return c.heartbeats >= 2; }));

  StopWorker();  // returns once the coordinator has seen the end of the stream
  EXPECT_FALSE(Connected());
  server->Shutdown();
}

TEST_F(WorkerClientTest, WaitsForALateCoordinatorAndReconnectsAfterItRestarts) {
  const std::string address = "127.0.0.1:" + std::to_string(FreePort());
  StartWorker(address);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // dialing a closed port

  for (int life = 1; life <= 2; ++life) {
    FakeCoordinator coordinator;
    std::unique_ptr<grpc::Server> server = Serve(coordinator, address);
    ASSERT_NE(server, nullptr);
    ASSERT_TRUE(coordinator.WaitFor(HasAllResults)) << "life " << life;
    server->Shutdown(std::chrono::system_clock::now() + seconds(1));  // the coordinator goes away
  }
  StopWorker();
  EXPECT_EQ(connections_, 2);
}

}  // namespace
}  // namespace pumatune::worker
