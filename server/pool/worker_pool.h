// The coordinator's pool of connected workers (SPEC 7 Workers): jobs hand it batches of genomes,
// it dispatches them as tasks to workers with free capacity, round-robin across jobs, and hands
// back each genome's result by index. Every dispatch has a deadline; a missed deadline or a broken
// stream puts the task back in the queue with the next attempt number; results of superseded
// attempts are ignored. Every attempt is recorded. It works with no workers (batches wait) and
// with workers joining and leaving at any time.
//
// Workers are not trusted. A result that fails its batch's ResultCheck (not finite, below the
// problem's least fitness, diagnostics of the wrong count) is rejected: the task goes to another
// worker, and the worker is quarantined (its stream closed, Admit refusing its name for
// `quarantine`). A worker's error sends the task to another worker too; the same error from two
// distinct workers is deterministic and gives the genome kErrorFitness; a task that fails
// kMaxFailures times otherwise fails its batch. A task goes back to a worker it failed on (by
// error, rejection, deadline or broken stream) only when every connected worker has failed it.
//
// Thread-safe: the service layer calls Connect/Disconnect/OnResults from stream threads, jobs call
// Evaluate from their own threads, a timer calls CheckDeadlines.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "absl/types/span.h"
#include "pumatune/v1/worker.pb.h"
#include "server/ga/evaluator.h"
#include "server/pool/attempt.h"
#include "server/pool/worker_link.h"

namespace pumatune::server {

// How many tasks a worker holds: the least of what it can use, threads × a window per thread that
// grows as evaluations get cheaper (window = clamp(queue_time / mean evaluation time,
// tasks_per_thread, max_tasks_per_thread), the mean over the worker's recent results,
// exponentially weighted, weight 1/8), and what it has earned, since a claim costs a liar
// nothing: tasks_per_thread per thread for at most kUnprovenThreads threads at first, one more
// per result it delivers (doubling per round trip,
// as TCP's slow start), halved when it misses a deadline. A worker that has left a task
// unanswered for kMaxMissedDeadlines deadlines is disconnected; while it owes an answer past a
// deadline, no barred task (a verification replica) waits for it.
struct WorkerPoolOptions {
  absl::Duration task_deadline = absl::Seconds(30);  // from dispatch to result
  int tasks_per_thread = 2;                          // the window at first, and its minimum
  int max_tasks_per_thread = 64;
  absl::Duration queue_time = absl::Milliseconds(5);
  absl::Duration quarantine = absl::Minutes(10);  // how long Admit refuses a liar's name
  // Sees every attempt as it is recorded (metrics), under the pool's lock: it must be quick and
  // must not call the pool. Empty: none.
  std::function<void(const Attempt&)> on_attempt = nullptr;
};

// What the pool holds now.
struct PoolStats {
  int workers_connected = 0;       // streams open, quarantined ones excluded
  int64_t candidates_pending = 0;  // genomes handed to Evaluate and not yet answered
};

// What a result must be to be used: the problem's shape (problems::ResultShapeOf).
struct ResultCheck {
  int diagnostics = -1;  // Their count; -1: any.
  double min_fitness = -std::numeric_limits<double>::infinity();
};

// The fitness of a genome that two distinct workers fail to evaluate with the same error: worse
// than any a problem gives, so that the GA ranks it last.
inline constexpr double kErrorFitness = 1e30;
// Threads a worker's claim counts for until its results have earned it more.
inline constexpr int kUnprovenThreads = 4;
// Deadlines a worker may leave a task unanswered for before it is disconnected.
inline constexpr int kMaxMissedDeadlines = 3;
// Errors and rejections a task may have before it fails its batch.
inline constexpr int kMaxFailures = 5;

// Where a batch's genomes may go, and who answered them (the replicas of result verification,
// server/pool/remote_evaluator.h).
struct Placement {
  // Per genome, or empty for none: the workers (names, so that a worker that reconnects is still
  // barred) that must not evaluate it. Such a genome never goes back to a worker that failed it
  // either; once every connected worker is barred or has failed it, it is not evaluated: its out
  // entry is left as it was.
  std::vector<std::set<std::string>> barred;
  // If set, resized to the batch: per genome the name of the worker whose result was used, or ""
  // for a barred genome that no connected worker could take.
  std::vector<std::string>* producers = nullptr;
};

class WorkerPool {
 public:
  explicit WorkerPool(WorkerPoolOptions options = {});

  // PERMISSION_DENIED naming the reason while the worker `name` is quarantined.
  absl::Status Admit(const std::string& name, absl::Time now) const;
  // A worker's stream opened with Hello{threads}, under an id unique among the connected workers;
  // `name` is what quarantine refuses (empty: the id). `link` must stay valid until Disconnect.
  void Connect(const std::string& worker_id, int threads, WorkerLink* link,
               const std::string& name = "");
  // Its stream closed: its tasks in flight go back in the queue.
  void Disconnect(const std::string& worker_id);
  void OnResults(const std::string& worker_id, const v1::Results& results);
  // The worker `name` lied (a result that other workers contradict): Admit refuses the name for
  // `quarantine`, and if it is connected its stream is closed and its tasks go to other workers.
  // `reason` says why.
  void Quarantine(const std::string& name, const std::string& reason);
  // Re-dispatches every task whose deadline has passed by `now`.
  void CheckDeadlines(absl::Time now);

  // Evaluates `genomes` (n × n_genes, row-major, problem units) of `problem` for `job_id` and
  // writes out[i] for genome i, each result passing `check`. Blocks until every genome has its
  // result, a task fails kMaxFailures times (INVALID_ARGUMENT with its last error), or
  // `cancelled()` turns true (CANCELLED); it checks `cancelled` at least every 100 ms. A genome
  // goes only to workers that `placement` does not bar.
  absl::Status Evaluate(int64_t job_id, const v1::ProblemSpec& problem,
                        absl::Span<const double> genomes, int n_genes,
                        absl::Span<ga::Evaluation> out, const std::function<bool()>& cancelled,
                        const ResultCheck& check = {}, const Placement& placement = {});

  // `problem_id` will be named by no more tasks: the pool drops its spec, and tells the workers
  // that have it so that they can drop theirs (a path job has one problem per point).
  void Forget(const std::string& problem_id);

  // The attempts recorded for `job_id` since the last call, in order.
  std::vector<Attempt> TakeAttempts(int64_t job_id);

  PoolStats Stats() const;

 private:
  struct Batch;
  struct TaskState {
    int64_t job_id;
    std::string problem_id;
    std::vector<double> genome;
    Batch* batch;
    int index;
    uint32_t attempt = 0;
    std::string worker_id;  // of the current attempt; empty while queued
    absl::Time started;
    absl::Time deadline;
    std::set<std::string> failed_on;  // workers whose attempt failed: error, rejected, lost
    std::set<std::string> barred;     // names of workers that must never take it (Placement)
    std::string error;                // the first error, from error_worker
    std::string error_worker;
    int failures = 0;  // errors and rejections
  };
  struct Batch {
    absl::Span<ga::Evaluation> out;
    ResultCheck check;
    int remaining = 0;
    std::string error;
    std::vector<uint64_t> task_ids;
    std::vector<std::string>* producers = nullptr;
  };
  struct Worker {
    std::string name;
    bool quarantined = false;  // closed; its results are ignored until it disconnects
    int threads = 1;
    int capacity = 1;
    int64_t earned = 1;            // the most tasks its delivered results justify
    int window = 1;                // per thread
    double mean_evaluation_s = 0;  // 0 until the first result
    WorkerLink* link = nullptr;
    std::set<uint64_t> in_flight;  // task ids whose current attempt is here
    // (task id, attempt) → job id and dispatch time of every task sent and not answered,
    // superseded ones included: a worker that stopped answering keeps its slots full and is given
    // nothing more.
    struct Sent {
      int64_t job_id;
      absl::Time at;
    };
    std::map<std::pair<uint64_t, uint32_t>, Sent> outstanding;
    // Whether it has let a task sent at or before `sent_by` go unanswered.
    bool Owes(absl::Time sent_by) const;
    std::set<std::string> problems;  // ids of the ProblemSpecs sent on this stream
  };

  struct Refusal {
    absl::Time until;
    std::string reason;
  };

  void DispatchLocked() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // The next queued task `worker_id` may take, round-robin across jobs; 0 for none.
  uint64_t NextTaskLocked(const std::string& worker_id) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  void UpdateWindow(Worker& worker, double evaluation_s) const;
  // capacity = min(threads × window, earned).
  static void UpdateCapacity(Worker& worker);
  void RequeueLocked(uint64_t task_id, AttemptOutcome outcome, absl::Time now,
                     const std::string& note = "") ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  void RecordLocked(uint64_t task_id, const TaskState& task, AttemptOutcome outcome,
                    absl::Time finished, const std::string& note = "")
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // A failed attempt (error or rejection) of the task: requeued, or its batch failed once it has
  // failed kMaxFailures times.
  void FailLocked(uint64_t task_id, AttemptOutcome outcome, absl::Time now, const std::string& note)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // Closes the worker's stream and sends its tasks elsewhere; its name is refused until `now` +
  // quarantine.
  void QuarantineLocked(Worker& worker, const std::string& reason, absl::Time now)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // Finishes, unevaluated, the queued barred tasks that no connected worker may take.
  void DropUnplaceableLocked(absl::Time now) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // The task is done: its result is in its batch.
  void FinishLocked(std::map<uint64_t, TaskState>::iterator task)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  const WorkerPoolOptions options_;
  mutable absl::Mutex mu_;
  uint64_t next_task_id_ ABSL_GUARDED_BY(mu_) = 1;
  std::map<std::string, Worker> workers_ ABSL_GUARDED_BY(mu_);
  std::map<uint64_t, TaskState> tasks_ ABSL_GUARDED_BY(mu_);
  std::set<uint64_t> barred_tasks_ ABSL_GUARDED_BY(mu_);  // live tasks with a Placement bar
  // Queued task ids per job; dispatch takes one from each job in turn, starting after last_job_.
  std::map<int64_t, std::deque<uint64_t>> queued_ ABSL_GUARDED_BY(mu_);
  int64_t last_job_ ABSL_GUARDED_BY(mu_) = 0;
  std::map<std::string, v1::ProblemSpec> problems_ ABSL_GUARDED_BY(mu_);
  std::map<int64_t, std::vector<Attempt>> attempts_ ABSL_GUARDED_BY(mu_);
  std::map<std::string, Refusal> quarantined_ ABSL_GUARDED_BY(mu_);  // by worker name
};

}  // namespace pumatune::server
