#include "worker/service/session.h"

#include <deque>
#include <thread>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "grpcpp/client_context.h"
#include "worker/problems/problem_registry.h"
#include "worker/process/log.h"

namespace pumatune::worker {

using process::Log;
namespace {

// Welcome.heartbeat_interval_s when the coordinator leaves it at 0.
constexpr absl::Duration kDefaultHeartbeatInterval = absl::Seconds(5);
// How long the coordinator has to end the call after our WritesDone before we cancel it.
constexpr absl::Duration kCloseGrace = absl::Seconds(2);

}  // namespace

struct Session::State {
  explicit State(metrics::WorkerMetrics& m) : metrics(m) {}

  metrics::WorkerMetrics& metrics;
  grpc::ClientContext context;
  std::unique_ptr<grpc::ClientReaderWriter<v1::WorkerMessage, v1::CoordinatorMessage>> stream;
  problems::ProblemRegistry registry;

  absl::Mutex mutex;
  absl::CondVar changed;
  std::deque<v1::Result> outbox ABSL_GUARDED_BY(mutex);  // results not yet written
  // Tasks received and not yet answered or dropped.
  uint32_t in_flight ABSL_GUARDED_BY(mutex) = 0;
  bool welcomed ABSL_GUARDED_BY(mutex) = false;
  bool draining ABSL_GUARDED_BY(mutex) = false;
  // The reader has seen the end of the stream.
  bool read_done ABSL_GUARDED_BY(mutex) = false;
  // Nothing more is written: later results are discarded.
  bool closed ABSL_GUARDED_BY(mutex) = false;
  absl::Duration heartbeat_interval ABSL_GUARDED_BY(mutex) = kDefaultHeartbeatInterval;
};

// Evaluates one task on a pool thread. `received` is when its Batch arrived.
void Session::RunTask(State& state, const v1::Task& task, absl::Time received) {
  {
    absl::MutexLock lock(&state.mutex);
    if (state.closed) {
      --state.in_flight;
      return;
    }
  }
  // Task.deadline_s: past it the coordinator has given the task to another worker.
  const bool late =
      task.deadline_s() > 0 && absl::Now() - received > absl::Seconds(task.deadline_s());
  v1::Result result;
  if (late) {
    state.metrics.DroppedLate();
  } else {
    state.metrics.Started();
    const absl::Time start = absl::Now();
    result = state.registry.Evaluate(task);
    state.metrics.Finished(result.error().empty(), absl::Now() - start);
  }
  {
    absl::MutexLock lock(&state.mutex);
    --state.in_flight;
    if (!late && !state.closed) state.outbox.push_back(std::move(result));
  }
  state.changed.SignalAll();
}

Session::Session(v1::WorkerPool::Stub& stub, const WorkerOptions& options, TaskPool& pool,
                 metrics::WorkerMetrics& metrics)
    : stub_(stub), options_(options), pool_(pool), state_(std::make_shared<State>(metrics)) {}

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
          absl::MutexLock lock(&s.mutex);
          s.welcomed = true;
          if (interval > 0) s.heartbeat_interval = absl::Seconds(interval);
        }
        s.changed.SignalAll();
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
        const absl::Time received = absl::Now();
        auto& tasks = *message.mutable_batch()->mutable_tasks();
        absl::MutexLock lock(&s.mutex);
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
    absl::MutexLock lock(&s.mutex);
    s.read_done = true;
    s.closed = true;
  }
  s.changed.SignalAll();
  // The call has ended, so a write in progress fails at once.
  writer.join();
  if (ignored > 0) Log(absl::StrCat("left ", ignored, " tasks received while draining"));
  end.status = s.stream->Finish();
  return end;
}

void Session::Drain() {
  {
    absl::MutexLock lock(&state_->mutex);
    state_->draining = true;
  }
  state_->changed.SignalAll();
}

void Session::Cancel() { state_->context.TryCancel(); }

void Session::WriteLoop() {
  State& s = *state_;
  absl::MutexLock lock(&s.mutex);
  absl::Time last_write = absl::Now();
  // Writes without holding the mutex: a write may block on flow control.
  auto write = [&](const v1::WorkerMessage& message) ABSL_EXCLUSIVE_LOCKS_REQUIRED(s.mutex) {
    s.mutex.Unlock();
    const bool ok = s.stream->Write(message);
    s.mutex.Lock();
    last_write = absl::Now();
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
      s.mutex.Unlock();
      s.stream->WritesDone();
      s.mutex.Lock();
      const absl::Time grace = absl::Now() + kCloseGrace;
      while (!s.read_done && !s.changed.WaitWithDeadline(&s.mutex, grace)) {
      }
      if (!s.read_done) s.context.TryCancel();
      s.closed = true;
      return;
    }
    if (!s.welcomed) {
      s.changed.Wait(&s.mutex);
      continue;
    }
    const absl::Time due = last_write + s.heartbeat_interval;
    if (absl::Now() < due) {
      s.changed.WaitWithDeadline(&s.mutex, due);
      continue;
    }
    v1::WorkerMessage heartbeat;
    heartbeat.mutable_heartbeat()->set_in_flight(s.in_flight);
    write(heartbeat);
  }
}

}  // namespace pumatune::worker
