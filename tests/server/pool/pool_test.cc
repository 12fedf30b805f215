// The worker pool's dispatch: waiting without workers, results by index, re-dispatch after a
// broken stream or a missed deadline, late results ignored, fairness across jobs, errors and
// cancellation. The workers here answer from the test thread through the pool's own interface.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "absl/synchronization/mutex.h"
#include "absl/time/clock.h"
#include "server/pool/worker_pool.h"

namespace pumatune::server {
namespace {

// Records what the pool sends to one worker.
class RecordingLink : public WorkerLink {
 public:
  bool Send(const v1::CoordinatorMessage& message) override {
    absl::MutexLock lock(&mu_);
    if (message.has_problem()) problems_.push_back(message.problem().problem_id());
    for (const v1::Task& task : message.batch().tasks()) tasks_.push_back(task);
    return true;
  }
  void Close() override {
    absl::MutexLock lock(&mu_);
    closed_ = true;
  }
  bool closed() {
    absl::MutexLock lock(&mu_);
    return closed_;
  }
  // The tasks that have arrived, without waiting.
  size_t pending() {
    absl::MutexLock lock(&mu_);
    return tasks_.size();
  }
  // Waits until at least n tasks have arrived, then takes them all.
  std::vector<v1::Task> Take(size_t n) {
    absl::MutexLock lock(&mu_);
    std::pair<std::vector<v1::Task>*, size_t> arg(&tasks_, n);
    const auto enough = [](std::pair<std::vector<v1::Task>*, size_t>* a) {
      return a->first->size() >= a->second;
    };
    mu_.AwaitWithTimeout(absl::Condition(+enough, &arg), absl::Seconds(10));
    std::vector<v1::Task> taken = std::move(tasks_);
    tasks_.clear();
    return taken;
  }
  std::vector<std::string> problems() {
    absl::MutexLock lock(&mu_);
    return problems_;
  }

 private:
  absl::Mutex mu_;
  std::vector<v1::Task> tasks_;
  std::vector<std::string> problems_;
  bool closed_ = false;
};

// fitness = sum of the genome, diagnostics = {task id}.
v1::Results Answer(const std::vector<v1::Task>& tasks) {
  v1::Results results;
  for (const v1::Task& task : tasks) {
    v1::Result* r = results.add_results();
    r->set_task_id(task.task_id());
    r->set_attempt(task.attempt());
    double sum = 0;
    for (double g : task.genome()) sum += g;
    r->set_fitness(sum);
  }
  return results;
}

v1::ProblemSpec Problem(const std::string& id) {
  v1::ProblemSpec spec;
  spec.set_problem_id(id);
  spec.mutable_benchmark()->set_dimension(2);
  return spec;
}

// Runs Evaluate of n genomes (genome i = {i, 0.5}) on a thread.
class PendingBatch {
 public:
  PendingBatch(WorkerPool& pool, int64_t job_id, int n, const std::string& problem = "p1",
               ResultCheck check = {}, const std::vector<std::set<std::string>>& barred = {})
      : genomes_(2 * n), out_(n, {-7, {}}) {
    for (int i = 0; i < n; ++i) {
      genomes_[2 * i] = i;
      genomes_[2 * i + 1] = 0.5;
    }
    thread_ = std::thread([&pool, this, job_id, problem, check, barred] {
      status_ = pool.Evaluate(job_id, Problem(problem), genomes_, 2, absl::MakeSpan(out_),
                              [this] { return cancel_.load(); }, check, {barred, &producers_});
      done_ = true;
    });
  }
  ~PendingBatch() {
    if (thread_.joinable()) thread_.join();
  }
  absl::Status Wait() {
    thread_.join();
    return status_;
  }
  void Cancel() { cancel_ = true; }
  bool done() const { return done_; }
  const std::vector<ga::Evaluation>& out() const { return out_; }
  const std::vector<std::string>& producers() const { return producers_; }

 private:
  std::vector<double> genomes_;
  std::vector<ga::Evaluation> out_;
  std::vector<std::string> producers_;
  std::atomic<bool> cancel_{false}, done_{false};
  absl::Status status_;
  std::thread thread_;
};

TEST(WorkerPool, BatchWaitsForAWorkerThenGetsResultsByIndex) {
  WorkerPool pool;
  PendingBatch batch(pool, 1, 5);
  absl::SleepFor(absl::Milliseconds(50));
  EXPECT_FALSE(batch.done());
  RecordingLink link;
  const std::string w = "a";
  pool.Connect(w, 4, &link);
  std::vector<v1::Task> tasks = link.Take(5);
  ASSERT_EQ(tasks.size(), 5u);
  std::reverse(tasks.begin(), tasks.end());
  pool.OnResults(w, Answer(tasks));
  ASSERT_TRUE(batch.Wait().ok());
  for (int i = 0; i < 5; ++i) EXPECT_EQ(batch.out()[i].fitness, i + 0.5);
  EXPECT_EQ(link.problems(), std::vector<std::string>{"p1"});
  for (const Attempt& a : pool.TakeAttempts(1)) EXPECT_EQ(a.outcome, AttemptOutcome::kOk);
}

TEST(WorkerPool, CapacityIsTasksPerThread) {
  WorkerPool pool({.task_deadline = absl::Seconds(30), .tasks_per_thread = 2});
  RecordingLink link;
  const std::string w = "a";
  pool.Connect(w, 1, &link);
  PendingBatch batch(pool, 1, 5);
  std::vector<v1::Task> first = link.Take(2);
  EXPECT_EQ(first.size(), 2u);
  pool.OnResults(w, Answer(first));
  std::vector<v1::Task> second = link.Take(2);
  EXPECT_EQ(second.size(), 2u);
  pool.OnResults(w, Answer(second));
  pool.OnResults(w, Answer(link.Take(1)));
  EXPECT_TRUE(batch.Wait().ok());
}

TEST(WorkerPool, CheapEvaluationsWidenTheWindow) {
  WorkerPool pool({.task_deadline = absl::Seconds(30),
                   .tasks_per_thread = 2,
                   .max_tasks_per_thread = 8,
                   .queue_time = absl::Milliseconds(5)});
  RecordingLink link;
  const std::string w = "a";
  pool.Connect(w, 1, &link);
  PendingBatch batch(pool, 1, 20);
  std::vector<v1::Task> first = link.Take(2);
  ASSERT_EQ(first.size(), 2u);
  v1::Results results = Answer(first);
  for (v1::Result& r : *results.mutable_results()) r.set_wall_time_s(1e-6);
  pool.OnResults(w, results);
  // 5 ms / 1 µs asks for far more than the cap of 8 per thread, but 2 + 2 delivered results have
  // earned 4, then 8.
  std::vector<v1::Task> second = link.Take(4);
  ASSERT_EQ(second.size(), 4u);
  EXPECT_EQ(link.pending(), 0u);
  results = Answer(second);
  for (v1::Result& r : *results.mutable_results()) r.set_wall_time_s(1e-6);
  pool.OnResults(w, results);
  EXPECT_EQ(link.Take(8).size(), 8u);
  EXPECT_EQ(link.pending(), 0u);
  batch.Cancel();
}

TEST(WorkerPool, AClaimOfManyThreadsCountsForFourUntilResultsArrive) {
  WorkerPool pool({.task_deadline = absl::Seconds(30), .tasks_per_thread = 2});
  RecordingLink link;
  pool.Connect("liar", 4096, &link);
  PendingBatch batch(pool, 1, 100);
  EXPECT_EQ(link.Take(8).size(), 8u);
  EXPECT_EQ(link.pending(), 0u);
  batch.Cancel();
}

TEST(WorkerPool, MissedDeadlinesThrottleThenDisconnect) {
  WorkerPool pool({.task_deadline = absl::Seconds(2), .tasks_per_thread = 2});
  RecordingLink link;
  pool.Connect("slow", 4, &link);
  PendingBatch batch(pool, 1, 40);
  // 4 threads × 2.
  const std::vector<v1::Task> held = link.Take(8);
  ASSERT_EQ(held.size(), 8u);
  const absl::Time t0 = absl::Now();
  // Its 8 expire: earned halves to 4, and nothing more is sent, since its slots still count the
  // 8 it has not answered.
  pool.CheckDeadlines(t0 + absl::Seconds(3));
  EXPECT_FALSE(link.closed());
  EXPECT_EQ(link.pending(), 0u);
  pool.CheckDeadlines(t0 + absl::Seconds(5));
  EXPECT_FALSE(link.closed());
  pool.CheckDeadlines(t0 + absl::Seconds(7));
  EXPECT_TRUE(link.closed()) << "a task left unanswered for 3 deadlines";
  pool.Disconnect("slow");
  batch.Cancel();
}

TEST(WorkerPool, BrokenStreamRedispatchesToAnotherWorker) {
  WorkerPool pool;
  RecordingLink a, b;
  const std::string wa = "a";
  pool.Connect(wa, 8, &a);
  PendingBatch batch(pool, 7, 3);
  ASSERT_EQ(a.Take(3).size(), 3u);
  const std::string wb = "b";
  pool.Connect(wb, 8, &b);
  pool.Disconnect(wa);
  std::vector<v1::Task> retried = b.Take(3);
  ASSERT_EQ(retried.size(), 3u);
  for (const v1::Task& t : retried) EXPECT_EQ(t.attempt(), 2u);
  pool.OnResults(wb, Answer(retried));
  ASSERT_TRUE(batch.Wait().ok());
  EXPECT_EQ(batch.out()[2].fitness, 2.5);
  int disconnected = 0, ok = 0;
  for (const Attempt& at : pool.TakeAttempts(7)) {
    disconnected += at.outcome == AttemptOutcome::kDisconnected;
    ok += at.outcome == AttemptOutcome::kOk;
  }
  EXPECT_EQ(disconnected, 3);
  EXPECT_EQ(ok, 3);
}

TEST(WorkerPool, MissedDeadlineRedispatchesAndTheLateAnswerIsIgnored) {
  WorkerPool pool({.task_deadline = absl::Milliseconds(200), .tasks_per_thread = 1});
  RecordingLink hung, healthy;
  const std::string wh = "hung";
  pool.Connect(wh, 2, &hung);
  PendingBatch batch(pool, 3, 2);
  std::vector<v1::Task> stuck = hung.Take(2);
  ASSERT_EQ(stuck.size(), 2u);
  const std::string wg = "healthy";
  pool.Connect(wg, 2, &healthy);
  pool.CheckDeadlines(absl::Now() + absl::Seconds(1));
  std::vector<v1::Task> retried = healthy.Take(2);
  ASSERT_EQ(retried.size(), 2u);
  // The hung worker answers late with a different fitness: ignored.
  v1::Results late = Answer(stuck);
  for (v1::Result& r : *late.mutable_results()) r.set_fitness(-1);
  pool.OnResults(wh, late);
  pool.OnResults(wg, Answer(retried));
  ASSERT_TRUE(batch.Wait().ok());
  EXPECT_EQ(batch.out()[0].fitness, 0.5);
  EXPECT_EQ(batch.out()[1].fitness, 1.5);
  int deadline = 0, late_count = 0;
  for (const Attempt& at : pool.TakeAttempts(3)) {
    deadline += at.outcome == AttemptOutcome::kDeadline;
    late_count += at.outcome == AttemptOutcome::kLate;
  }
  EXPECT_EQ(deadline, 2);
  EXPECT_EQ(late_count, 2);
}

TEST(WorkerPool, JobsShareAWorkerRoundRobin) {
  WorkerPool pool({.task_deadline = absl::Seconds(30), .tasks_per_thread = 1});
  RecordingLink link;
  PendingBatch first(pool, 1, 4, "p1");
  PendingBatch second(pool, 2, 4, "p2");
  absl::SleepFor(absl::Milliseconds(50));
  const std::string w = "a";
  pool.Connect(w, 4, &link);
  // Dispatched in turn: p1, p2, p1, p2, ...
  std::vector<std::string> order;
  while (order.size() < 8) {
    const std::vector<v1::Task> tasks = link.Take(1);
    ASSERT_FALSE(tasks.empty());
    for (const v1::Task& t : tasks) order.push_back(t.problem_id());
    pool.OnResults(w, Answer(tasks));
  }
  int of_first = 0;
  for (size_t i = 0; i < 4; ++i) of_first += order[i] == "p1";
  EXPECT_EQ(of_first, 2);
  EXPECT_TRUE(first.Wait().ok());
  EXPECT_TRUE(second.Wait().ok());
}

TEST(WorkerPool, AnErrorGoesToAnotherWorkerAndTwoAgreeingGiveTheErrorFitness) {
  WorkerPool pool;
  RecordingLink a, b;
  pool.Connect("a", 4, &a);
  PendingBatch batch(pool, 1, 3);
  v1::Results results = Answer(a.Take(3));
  results.mutable_results(1)->set_error("genome has 3 genes, expected 2");
  results.mutable_results(2)->set_error("out of memory");
  pool.Connect("b", 4, &b);
  pool.OnResults("a", results);
  // Both failed tasks go to "b" although "a" has room.
  std::vector<v1::Task> retried = b.Take(2);
  EXPECT_EQ(a.pending(), 0u);
  ASSERT_EQ(retried.size(), 2u);
  v1::Results second = Answer(retried);
  for (int i = 0; i < 2; ++i) {
    // The same error as "a"'s for genome 1: determined.
    if (retried[i].genome(0) == 1) second.mutable_results(i)->set_error(results.results(1).error());
  }
  pool.OnResults("b", second);
  ASSERT_TRUE(batch.Wait().ok());
  EXPECT_EQ(batch.out()[0].fitness, 0.5);
  EXPECT_EQ(batch.out()[1].fitness, kErrorFitness);
  EXPECT_EQ(batch.out()[2].fitness, 2.5);  // "b" evaluated what "a" could not
  int errors = 0;
  for (const Attempt& at : pool.TakeAttempts(1)) {
    if (at.outcome != AttemptOutcome::kError) continue;
    ++errors;
    EXPECT_NE(at.note.find(at.worker_id == "a" ? "" : "deterministic error"), std::string::npos);
  }
  EXPECT_EQ(errors, 3);
  EXPECT_FALSE(a.closed());  // an error is not a lie
}

TEST(WorkerPool, ATaskFailingFiveTimesFailsTheBatch) {
  WorkerPool pool;
  RecordingLink link;
  pool.Connect("a", 4, &link);
  PendingBatch batch(pool, 1, 2);
  for (int attempt = 1; attempt <= kMaxFailures; ++attempt) {
    std::vector<v1::Task> tasks = link.Take(attempt == 1 ? 2 : 1);
    v1::Results results = Answer(tasks);
    for (v1::Result& r : *results.mutable_results()) {
      if (r.task_id() == tasks.back().task_id() && tasks.back().genome(0) == 1) {
        r.set_error("genome has 3 genes, expected 2");
      }
    }
    // The only worker gets the task back: every connected worker has failed it.
    pool.OnResults("a", results);
  }
  const absl::Status status = batch.Wait();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("expected 2"), absl::string_view::npos) << status;
}

TEST(WorkerPool, AResultFailingTheCheckQuarantinesItsWorker) {
  const ResultCheck check{/*diagnostics=*/0, /*min_fitness=*/0};
  const struct {
    double fitness;
    int diagnostics;
    const char* why;
  } lies[] = {{std::nan(""), 0, "fitness nan is not finite"},
              {-5, 0, "fitness -5 is below the problem's least, 0"},
              {HUGE_VAL, 0, "fitness inf is not finite"},
              {1, 3, "3 diagnostics, where the problem has 0"}};
  for (const auto& lie : lies) {
    WorkerPoolOptions options;
    options.quarantine = absl::Minutes(5);
    WorkerPool pool(options);
    RecordingLink rogue, honest;
    pool.Connect("w1-rogue", 4, &rogue, "rogue");
    PendingBatch batch(pool, 3, 3, "p1", check);
    std::vector<v1::Task> tasks = rogue.Take(3);
    v1::Results results;
    v1::Result* r = results.add_results();
    r->set_task_id(tasks[0].task_id());
    r->set_attempt(tasks[0].attempt());
    r->set_fitness(lie.fitness);
    for (int d = 0; d < lie.diagnostics; ++d) r->add_diagnostics(d);
    pool.OnResults("w1-rogue", results);
    EXPECT_TRUE(rogue.closed()) << lie.why;
    const absl::Status refused = pool.Admit("rogue", absl::Now());
    EXPECT_EQ(refused.code(), absl::StatusCode::kPermissionDenied);
    EXPECT_NE(refused.message().find(lie.why), absl::string_view::npos) << refused;
    EXPECT_TRUE(pool.Admit("rogue", absl::Now() + absl::Minutes(6)).ok());
    // Its honest-looking answers to the rest come too late: the tasks are elsewhere already.
    pool.OnResults("w1-rogue", Answer({tasks[1], tasks[2]}));
    pool.Connect("w2-honest", 4, &honest, "honest");
    const std::vector<v1::Task> retried = honest.Take(3);
    ASSERT_EQ(retried.size(), 3u);
    pool.OnResults("w2-honest", Answer(retried));
    ASSERT_TRUE(batch.Wait().ok());
    EXPECT_EQ(batch.out()[0].fitness, 0.5);
    int rejected = 0;
    for (const Attempt& at : pool.TakeAttempts(3)) {
      if (at.outcome != AttemptOutcome::kRejected) continue;
      ++rejected;
      EXPECT_EQ(at.worker_id, "w1-rogue");
      EXPECT_NE(at.note.find("worker w1-rogue quarantined for 5m: task"), std::string::npos)
          << at.note;
    }
    EXPECT_EQ(rejected, 1);
    pool.Disconnect("w1-rogue");
  }
}

TEST(WorkerPool, ABarredGenomeGoesOnlyToAnotherWorkerAndItsProducerIsNamed) {
  WorkerPool pool;
  RecordingLink a, b;
  pool.Connect("a", 4, &a);
  pool.Connect("b", 4, &b);
  PendingBatch batch(pool, 1, 4, "p1", {}, {{"a"}, {"b"}, {"a"}, {}});
  // Dispatch serves a first (8 slots): it takes the genomes not barred from it, 1 and 3.
  const std::vector<v1::Task> at_a = a.Take(2), at_b = b.Take(2);
  ASSERT_EQ(at_a.size(), 2u);
  ASSERT_EQ(at_b.size(), 2u);
  EXPECT_EQ(at_a[0].genome(0), 1);
  EXPECT_EQ(at_a[1].genome(0), 3);
  EXPECT_EQ(at_b[0].genome(0), 0);
  EXPECT_EQ(at_b[1].genome(0), 2);
  pool.OnResults("a", Answer(at_a));
  pool.OnResults("b", Answer(at_b));
  ASSERT_TRUE(batch.Wait().ok());
  EXPECT_EQ(batch.producers()[0], "b");
  EXPECT_EQ(batch.producers()[1], "a");
  EXPECT_EQ(batch.producers()[2], "b");
  EXPECT_EQ(batch.producers()[3], "a");
  for (int i = 0; i < 4; ++i) EXPECT_EQ(batch.out()[i].fitness, i + 0.5);
}

TEST(WorkerPool, AGenomeBarredFromEveryConnectedWorkerIsLeftAsItWas) {
  WorkerPool pool;
  RecordingLink a;
  pool.Connect("a", 4, &a);
  PendingBatch batch(pool, 1, 2, "p1", {}, {{"a"}, {}});
  const std::vector<v1::Task> tasks = a.Take(1);
  ASSERT_EQ(tasks.size(), 1u);
  EXPECT_EQ(tasks[0].genome(0), 1);
  pool.OnResults("a", Answer(tasks));
  ASSERT_TRUE(batch.Wait().ok());
  EXPECT_EQ(batch.producers(), (std::vector<std::string>{"", "a"}));
  EXPECT_EQ(batch.out()[0].fitness, -7) << "not evaluated";
  EXPECT_EQ(batch.out()[1].fitness, 1.5);
}

TEST(WorkerPool, ABarredGenomeThatTheOnlyOtherWorkerFailsIsLeftAsItWas) {
  WorkerPool pool;
  RecordingLink a, b;
  pool.Connect("a", 1, &a);
  pool.Connect("b", 1, &b);
  PendingBatch batch(pool, 1, 1, "p1", {}, {{"a"}});
  const std::vector<v1::Task> tasks = b.Take(1);
  ASSERT_EQ(tasks.size(), 1u);
  v1::Results failed = Answer(tasks);
  failed.mutable_results(0)->set_error("cannot");
  pool.OnResults("b", failed);
  ASSERT_TRUE(batch.Wait().ok());
  EXPECT_EQ(batch.producers()[0], "");
  EXPECT_EQ(batch.out()[0].fitness, -7);
  EXPECT_EQ(a.pending(), 0u) << "never sent to the barred worker";
}

TEST(WorkerPool, WithNoWorkerABarredGenomeWaitsForOne) {
  WorkerPool pool;
  PendingBatch batch(pool, 1, 1, "p1", {}, {{"a"}});
  absl::SleepFor(absl::Milliseconds(50));
  EXPECT_FALSE(batch.done());
  RecordingLink b;
  pool.Connect("b", 1, &b);
  pool.OnResults("b", Answer(b.Take(1)));
  ASSERT_TRUE(batch.Wait().ok());
  EXPECT_EQ(batch.producers()[0], "b");
}

TEST(WorkerPool, QuarantineClosesTheStreamSendsItsTasksElsewhereAndRefusesTheName) {
  WorkerPool pool;
  RecordingLink liar, honest;
  pool.Connect("w1", 2, &liar, "liar");
  PendingBatch batch(pool, 1, 2);
  ASSERT_EQ(liar.Take(2).size(), 2u);
  pool.Quarantine("liar", "outvoted");  // by name, as verification knows its workers
  EXPECT_TRUE(liar.closed());
  const absl::Status refused = pool.Admit("liar", absl::Now());
  EXPECT_EQ(refused.code(), absl::StatusCode::kPermissionDenied);
  EXPECT_NE(refused.message().find("outvoted"), absl::string_view::npos) << refused;
  pool.Connect("w2", 2, &honest, "honest");
  pool.OnResults("w2", Answer(honest.Take(2)));
  ASSERT_TRUE(batch.Wait().ok());
  EXPECT_EQ(batch.producers(), (std::vector<std::string>{"honest", "honest"}));
  pool.Disconnect("w1");
  // A name that is not connected is refused when it comes back.
  pool.Quarantine("gone", "outvoted after it left");
  EXPECT_EQ(pool.Admit("gone", absl::Now()).code(), absl::StatusCode::kPermissionDenied);
}

TEST(WorkerPool, CancellationEndsTheWait) {
  WorkerPool pool;
  PendingBatch batch(pool, 1, 2);
  batch.Cancel();
  EXPECT_EQ(batch.Wait().code(), absl::StatusCode::kCancelled);
  // The pool stays usable for the next batch.
  RecordingLink link;
  const std::string w = "a";
  pool.Connect(w, 4, &link);
  PendingBatch next(pool, 1, 1);
  pool.OnResults(w, Answer(link.Take(1)));
  EXPECT_TRUE(next.Wait().ok());
}

}  // namespace
}  // namespace pumatune::server
