// A worker that lies, for the tests of untrusted workers (tests/integration/rogue_worker_test.cc):
// it speaks the real WorkerPool protocol (the token, Hello, Results for each Batch) and evaluates
// every task honestly with the worker's own problem library, then answers as --mode says:
//   nan, inf, negative   every fitness NaN, +infinity or -1;
//   poison               the first result -5, the others honest;
//   zero, halve          every fitness 0, or half the true one: plausible, caught only by
//                        verification;
//   error                every result an error, "rogue error";
//   diagnostics          honest, with one diagnostic too many;
//   oversized            honest, with 100,000 diagnostics more (800 kB a result);
//   duplicate            honest, each result sent twice, and one for a task never sent;
//   silent               sends no Hello, and waits for the coordinator to end the stream;
//   hang                 claims 4096 threads and answers nothing;
//   slow                 honest, but answers each batch's tasks one at a time, last first, each
//                        after (task id × 7 mod 10) × 20 ms: completions in another order.
// Usage: rogue_worker --coordinator=HOST:PORT --name=NAME --mode=MODE [--token=TOKEN]
// Prints (on stdout) "connected" once welcomed and "refused: <message>" when the coordinator ends
// the stream with an error; exits 0 when the stream ends, 1 when it was refused, 2 on bad
// arguments.
#include <grpcpp/grpcpp.h>

#include <chrono>
#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <thread>

#include "absl/strings/match.h"
#include "pumatune/v1/worker.grpc.pb.h"
#include "worker/problems/problem_registry.h"

namespace {

using pumatune::v1::CoordinatorMessage;
using pumatune::v1::Result;
using pumatune::v1::WorkerMessage;

// The honest result of `task`, then the lie of `mode`; `first` is the stream's first result.
void Lie(const std::string& mode, bool first, Result& r) {
  if (mode == "nan") r.set_fitness(std::numeric_limits<double>::quiet_NaN());
  if (mode == "inf") r.set_fitness(std::numeric_limits<double>::infinity());
  if (mode == "negative") r.set_fitness(-1);
  if (mode == "poison" && first) r.set_fitness(-5);
  if (mode == "zero") r.set_fitness(0);
  if (mode == "halve") r.set_fitness(r.fitness() / 2);
  if (mode == "error") r.set_error("rogue error");
  if (mode == "diagnostics") r.add_diagnostics(0);
  if (mode == "oversized") {
    for (int i = 0; i < 100000; ++i) r.add_diagnostics(i);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> flags;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const size_t eq = arg.find('=');
    if (!absl::StartsWith(arg, "--") || eq == std::string::npos) {
      std::fprintf(stderr, "rogue_worker: expected --name=value, got %s\n", arg.c_str());
      return 2;
    }
    flags[arg.substr(2, eq - 2)] = arg.substr(eq + 1);
  }
  const std::string mode = flags["mode"];
  auto channel = grpc::CreateChannel(flags["coordinator"], grpc::InsecureChannelCredentials());
  auto stub = pumatune::v1::WorkerPool::NewStub(channel);
  grpc::ClientContext context;
  if (!flags["token"].empty()) context.AddMetadata("authorization", "Bearer " + flags["token"]);
  context.AddMetadata("pumatune-worker-name", flags["name"]);
  auto stream = stub->Connect(&context);
  if (mode != "silent") {
    WorkerMessage hello;
    hello.mutable_hello()->set_threads(mode == "hang" ? 4096 : 1);
    hello.mutable_hello()->set_version("rogue");
    stream->Write(hello);
  }

  pumatune::problems::ProblemRegistry registry;
  bool first = true;
  CoordinatorMessage message;
  while (stream->Read(&message)) {
    if (message.has_welcome()) {
      std::printf("connected\n");
      std::fflush(stdout);
    }
    if (message.has_problem()) (void)registry.Add(message.problem());
    if (!message.has_batch() || mode == "hang") continue;
    if (mode == "slow") {
      const auto& tasks = message.batch().tasks();
      bool written = true;
      for (int t = tasks.size() - 1; t >= 0 && written; --t) {
        std::this_thread::sleep_for(std::chrono::milliseconds(tasks[t].task_id() * 7 % 10 * 20));
        WorkerMessage one;
        *one.mutable_results()->add_results() = registry.Evaluate(tasks[t]);
        written = stream->Write(one);
      }
      if (!written) break;
      continue;
    }
    WorkerMessage results;
    for (const pumatune::v1::Task& task : message.batch().tasks()) {
      Result r = registry.Evaluate(task);
      Lie(mode, first, r);
      first = false;
      *results.mutable_results()->add_results() = r;
      if (mode == "duplicate") *results.mutable_results()->add_results() = r;
    }
    if (mode == "duplicate") {
      Result& unknown = *results.mutable_results()->add_results();
      unknown.set_task_id(1u << 30);
      unknown.set_attempt(1);
      unknown.set_fitness(0);
    }
    if (!stream->Write(results)) break;
  }
  const grpc::Status status = stream->Finish();
  if (!status.ok() && status.error_code() != grpc::StatusCode::CANCELLED) {
    std::printf("refused: %s\n", status.error_message().c_str());
    return 1;
  }
  std::printf("stream ended\n");
  return 0;
}
