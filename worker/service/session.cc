#include "worker/service/session.h"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <utility>

#include "absl/strings/str_cat.h"
#include "grpcpp/client_context.h"
#include "worker/problems/problem_registry.h"
#include "worker/service/log.h"

namespace pumatune::worker {
namespace {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

// Welcome.heartbeat_interval_s when the coordinator leaves it at 0.
constexpr Seconds kDefaultHeartbeatInterval{5.0};
// How long the coordinator has to end the call after our WritesDone before we cancel it.
constexpr Seconds kCloseGrace{2.0};

}  // namespace

struct Session::State {
  grpc::ClientContext context;
  std::unique_ptr<grpc::ClientReaderWriter<v1::WorkerMessage, v1::CoordinatorMessage>> stream;
  problems::ProblemRegistry registry;

  std::mutex mutex;
  std::condition_variable changed;
  std::deque<v1::Result> outbox;  // results not yet written
  uint32_t in_flight = 0;         // tasks received and not yet answered or dropped
  bool welcomed = false;
  bool draining = false;
  bool read_done = false;  // the reader has seen the end of the stream
  bool closed = false;     // nothing more is written: later results are discarded
  Seconds heartbeat_interval = kDefaultHeartbeatInterval;
};

// Evaluates one task on a pool thread. `received` is when its Batch arrived.
void Session::RunTask(State& state, const v1::Task& task, Clock::time_point received) {
  {
    std::lock_guard<std::mutex> lock(state.mutex);
    if (state.closed) {
      --state.in_flight;
      return;
    }
  }
  // Task.deadline_s: past it the coordinator has given the task to another worker.
  const bool late = task.deadline_s() > 0 && Clock::now() - received > Seconds(task.deadline_s());
  v1::Result result;
  if (!late) result = state.registry.Evaluate(task);
  {
    std::lock_guard<std::mutex> lock(state.mutex);
    --state.in_flight;
    if (!late && !state.closed) state.outbox.push_back(std::move(result));
  }
  state.changed.notify_all();
}

Session::Session(v1::WorkerPool::Stub& stub, const WorkerOptions& options, TaskPool& pool)
    : stub_(stub), options_(options), pool_(pool), state_(std::make_shared<State>()) {}

Session::~Session() = default;

SessionEnd Session::Run(const std::function<void(const v1::Welcome&)>& on_welcome) {
  State& s = *state_;
  // SPEC 7 Security: call credentials are dropped on insecure channels in gRPC 1.51, so the token
  // goes in the call's metadata.
  if (!options_.token.empty()) s.context.AddMetadata("authorization", "Bearer " + options_.token);
  s.context.AddMetadata("pumatune-worker-name", options_.name);
  s.stream = stub_.Connect(&s.context);

  v1::WorkerMessage hello;
  hello.mutable_hello()->set_threads(pool_.threads());
  hello.mutable_hello()->set_version(PUMATUNE_VERSION);
  SessionEnd end;
  if (!s.stream->Write(hello)) {
    end.status = s.stream->Finish();
    return end;
  }

  std::thread writer([this] { WriteLoop(); });
  v1::CoordinatorMessage message;
  int ignored = 0;
  while (s.stream->Read(&message)) {
    switch (message.message_case()) {
      case v1::CoordinatorMessage::kWelcome: {
        const double interval = message.welcome().heartbeat_interval_s();
        {
          std::lock_guard<std::mutex> lock(s.mutex);
          s.welcomed = true;
          if (interval > 0) s.heartbeat_interval = Seconds(interval);
        }
        s.changed.notify_all();
        end.welcomed = true;
        on_welcome(message.welcome());
        break;
      }
      case v1::CoordinatorMessage::kProblem:
        if (absl::Status status = s.registry.Add(message.problem()); !status.ok()) {
          Log(absl::StrCat("problem '", message.problem().problem_id(),
                           "' rejected; its tasks get the error: ", status.message()));
        }
        break;
      case v1::CoordinatorMessage::kForgetProblemId:
        s.registry.Forget(message.forget_problem_id());
        break;
      case v1::CoordinatorMessage::kBatch: {
        const Clock::time_point received = Clock::now();
        auto& tasks = *message.mutable_batch()->mutable_tasks();
        std::lock_guard<std::mutex> lock(s.mutex);
        if (s.draining) {
          ignored += tasks.size();  // re-dispatched by the coordinator when the stream closes
          break;
        }
        s.in_flight += tasks.size();
        for (v1::Task& task : tasks) {
          pool_.Submit([state = state_, task = std::move(task), received] {
            RunTask(*state, task, received);
          });
        }
        break;
      }
      case v1::CoordinatorMessage::MESSAGE_NOT_SET:
        break;
    }
  }
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    s.read_done = true;
    s.closed = true;
  }
  s.changed.notify_all();
  // The call has ended, so a write in progress fails at once.
  writer.join();
  if (ignored > 0) Log(absl::StrCat("left ", ignored, " tasks received while draining"));
  end.status = s.stream->Finish();
  return end;
}

void Session::Drain() {
  {
    std::lock_guard<std::mutex> lock(state_->mutex);
    state_->draining = true;
  }
  state_->changed.notify_all();
}

void Session::Cancel() { state_->context.TryCancel(); }

void Session::WriteLoop() {
  State& s = *state_;
  std::unique_lock<std::mutex> lock(s.mutex);
  Clock::time_point last_write = Clock::now();
  auto write = [&](const v1::WorkerMessage& message) {
    lock.unlock();
    const bool ok = s.stream->Write(message);
    lock.lock();
    last_write = Clock::now();
    if (!ok) s.closed = true;  // the stream broke: the reader sees its end
  };
  while (!s.closed) {
    if (!s.outbox.empty()) {
      v1::WorkerMessage message;
      for (v1::Result& result : s.outbox)
        *message.mutable_results()->add_results() = std::move(result);
      s.outbox.clear();
      write(message);
      continue;
    }
    if (s.draining && s.in_flight == 0) {
      lock.unlock();
      s.stream->WritesDone();
      lock.lock();
      if (!s.changed.wait_for(lock, kCloseGrace, [&] { return s.read_done; })) {
        s.context.TryCancel();
      }
      s.closed = true;
      return;
    }
    if (!s.welcomed) {
      s.changed.wait(lock);
      continue;
    }
    const Clock::time_point due =
        last_write + std::chrono::duration_cast<Clock::duration>(s.heartbeat_interval);
    if (Clock::now() < due) {
      s.changed.wait_until(lock, due);
      continue;
    }
    v1::WorkerMessage heartbeat;
    heartbeat.mutable_heartbeat()->set_in_flight(s.in_flight);
    write(heartbeat);
  }
}

}  // namespace pumatune::worker
