#include "server/pool/worker_pool.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"

namespace pumatune::server {
namespace {

constexpr absl::Duration kCancelPoll = absl::Milliseconds(100);

// Why `result` fails `check`; empty if it passes.
std::string CheckResult(const v1::Result& result, const ResultCheck& check) {
  if (!std::isfinite(result.fitness())) {
    return absl::StrFormat("fitness %g is not finite", result.fitness());
  }
  if (result.fitness() < check.min_fitness) {
    return absl::StrFormat("fitness %g is below the problem's least, %g", result.fitness(),
                           check.min_fitness);
  }
  if (check.diagnostics >= 0 && result.diagnostics_size() != check.diagnostics) {
    return absl::StrFormat("%d diagnostics, where the problem has %d", result.diagnostics_size(),
                           check.diagnostics);
  }
  return "";
}

}  // namespace

WorkerPool::WorkerPool(WorkerPoolOptions options) : options_(options) {}

absl::Status WorkerPool::Admit(const std::string& name, absl::Time now) const {
  absl::MutexLock lock(&mu_);
  auto it = quarantined_.find(name);
  if (it == quarantined_.end() || it->second.until <= now) return absl::OkStatus();
  return absl::PermissionDeniedError(
      absl::StrCat("worker '", name, "' is quarantined for ",
                   absl::FormatDuration(absl::Ceil(it->second.until - now, absl::Seconds(1))),
                   " more: ", it->second.reason));
}

void WorkerPool::Connect(const std::string& worker_id, int threads, WorkerLink* link,
                         const std::string& name) {
  absl::MutexLock lock(&mu_);
  Worker& worker = workers_[worker_id];
  worker.name = name.empty() ? worker_id : name;
  worker.threads = std::max(1, threads);
  worker.window = options_.tasks_per_thread;
  worker.earned = int64_t{options_.tasks_per_thread} * std::min(worker.threads, kUnprovenThreads);
  UpdateCapacity(worker);
  worker.link = link;
  DispatchLocked();
}

void WorkerPool::Disconnect(const std::string& worker_id) {
  absl::MutexLock lock(&mu_);
  auto it = workers_.find(worker_id);
  if (it == workers_.end()) return;
  const std::set<uint64_t> in_flight = it->second.in_flight;
  workers_.erase(it);
  const absl::Time now = absl::Now();
  for (uint64_t task_id : in_flight) RequeueLocked(task_id, AttemptOutcome::kDisconnected, now);
  DispatchLocked();
}

void WorkerPool::OnResults(const std::string& worker_id, const v1::Results& results) {
  absl::MutexLock lock(&mu_);
  auto w = workers_.find(worker_id);
  if (w == workers_.end()) return;
  Worker& worker = w->second;
  const absl::Time now = absl::Now();
  for (const v1::Result& result : results.results()) {
    const auto key = std::make_pair(result.task_id(), result.attempt());
    auto sent = worker.outstanding.find(key);
    if (sent == worker.outstanding.end()) continue;  // never sent here, or answered already
    const int64_t job_id = sent->second.job_id;
    worker.outstanding.erase(sent);
    if (worker.quarantined) continue;  // its tasks went to other workers
    UpdateWindow(worker, result.wall_time_s());
    auto t = tasks_.find(result.task_id());
    if (t == tasks_.end() || t->second.attempt != result.attempt() ||
        t->second.worker_id != worker_id) {
      // A superseded attempt, or a batch that ended without it: the result is not used.
      Attempt late{
          job_id, result.task_id(), result.attempt(), worker_id, now, now, AttemptOutcome::kLate,
          ""};
      attempts_[job_id].push_back(late);
      if (options_.on_attempt) options_.on_attempt(late);
      continue;
    }
    TaskState& task = t->second;
    worker.in_flight.erase(result.task_id());
    if (!result.error().empty()) {
      if (!task.error.empty() && task.error == result.error() && task.error_worker != worker_id) {
        // Two distinct workers agree: the genome cannot be evaluated.
        RecordLocked(
            result.task_id(), task, AttemptOutcome::kError, now,
            absl::StrCat("deterministic error, fitness ", kErrorFitness, ": ", result.error()));
        task.batch->out[task.index] = {kErrorFitness, {}};
        FinishLocked(t);
        continue;
      }
      if (task.error.empty()) {
        task.error = result.error();
        task.error_worker = worker_id;
      }
      FailLocked(result.task_id(), AttemptOutcome::kError, now, result.error());
      continue;
    }
    if (const std::string why = CheckResult(result, task.batch->check); !why.empty()) {
      const std::string note = absl::StrCat("worker ", worker_id, " quarantined for ",
                                            absl::FormatDuration(options_.quarantine), ": task ",
                                            result.task_id(), ": ", why);
      FailLocked(result.task_id(), AttemptOutcome::kRejected, now, note);
      QuarantineLocked(worker, why, now);
      continue;
    }
    RecordLocked(result.task_id(), task, AttemptOutcome::kOk, now);
    ++worker.earned;
    UpdateCapacity(worker);
    ga::Evaluation& out = task.batch->out[task.index];
    out.fitness = result.fitness();
    out.diagnostics.assign(result.diagnostics().begin(), result.diagnostics().end());
    if (task.batch->producers != nullptr) (*task.batch->producers)[task.index] = worker.name;
    FinishLocked(t);
  }
  DispatchLocked();
}

void WorkerPool::Quarantine(const std::string& name, const std::string& reason) {
  absl::MutexLock lock(&mu_);
  const absl::Time now = absl::Now();
  for (auto& [id, worker] : workers_) {
    if (worker.name != name || worker.quarantined) continue;
    QuarantineLocked(worker, reason, now);
    DispatchLocked();
    return;
  }
  quarantined_[name] = {now + options_.quarantine, reason};  // gone already: refused on return
}

void WorkerPool::QuarantineLocked(Worker& worker, const std::string& reason, absl::Time now) {
  quarantined_[worker.name] = {now + options_.quarantine, reason};
  worker.quarantined = true;
  // Its other tasks go to other workers now; its stream ends.
  const std::set<uint64_t> in_flight = std::move(worker.in_flight);
  worker.in_flight.clear();
  for (uint64_t id : in_flight) RequeueLocked(id, AttemptOutcome::kDisconnected, now);
  worker.link->Close();
}

void WorkerPool::FinishLocked(std::map<uint64_t, TaskState>::iterator task) {
  --task->second.batch->remaining;
  barred_tasks_.erase(task->first);
  tasks_.erase(task);
}

void WorkerPool::FailLocked(uint64_t task_id, AttemptOutcome outcome, absl::Time now,
                            const std::string& note) {
  TaskState& task = tasks_[task_id];
  if (++task.failures < kMaxFailures) {
    RequeueLocked(task_id, outcome, now, note);
    return;
  }
  RecordLocked(task_id, task, outcome, now, note);
  Batch& batch = *task.batch;
  if (batch.error.empty()) batch.error = task.error.empty() ? note : task.error;
  FinishLocked(tasks_.find(task_id));
}

void WorkerPool::UpdateWindow(Worker& worker, double evaluation_s) const {
  if (!(evaluation_s > 0)) return;  // no measurement
  worker.mean_evaluation_s =
      worker.mean_evaluation_s == 0
          ? evaluation_s
          : worker.mean_evaluation_s + (evaluation_s - worker.mean_evaluation_s) / 8;
  const double wanted =
      absl::ToDoubleSeconds(options_.queue_time) / std::max(worker.mean_evaluation_s, 1e-9);
  worker.window = static_cast<int>(
      std::clamp(wanted, double(options_.tasks_per_thread), double(options_.max_tasks_per_thread)));
  UpdateCapacity(worker);
}

bool WorkerPool::Worker::Owes(absl::Time sent_by) const {
  for (const auto& [key, sent] : outstanding) {
    if (sent.at <= sent_by) return true;
  }
  return false;
}

void WorkerPool::UpdateCapacity(Worker& worker) {
  worker.capacity =
      static_cast<int>(std::min<int64_t>(int64_t{worker.threads} * worker.window, worker.earned));
}

void WorkerPool::CheckDeadlines(absl::Time now) {
  absl::MutexLock lock(&mu_);
  std::vector<uint64_t> expired;
  for (const auto& [task_id, task] : tasks_) {
    if (!task.worker_id.empty() && task.deadline <= now) expired.push_back(task_id);
  }
  std::set<std::string> late_workers;
  for (uint64_t task_id : expired) {
    const std::string worker_id = tasks_[task_id].worker_id;
    workers_[worker_id].in_flight.erase(task_id);
    late_workers.insert(worker_id);
    RequeueLocked(task_id, AttemptOutcome::kDeadline, now);
  }
  for (const std::string& worker_id : late_workers) {
    Worker& worker = workers_[worker_id];
    worker.earned = std::max<int64_t>(options_.tasks_per_thread, worker.earned / 2);
    UpdateCapacity(worker);
  }
  for (auto& [worker_id, worker] : workers_) {
    if (!worker.quarantined && worker.Owes(now - kMaxMissedDeadlines * options_.task_deadline)) {
      worker.link->Close();  // Disconnect follows, from its stream's thread
    }
  }
  if (!expired.empty()) DispatchLocked();
}

void WorkerPool::RecordLocked(uint64_t task_id, const TaskState& task, AttemptOutcome outcome,
                              absl::Time finished, const std::string& note) {
  const Attempt& attempt = attempts_[task.job_id].emplace_back(Attempt{
      task.job_id, task_id, task.attempt, task.worker_id, task.started, finished, outcome, note});
  if (options_.on_attempt) options_.on_attempt(attempt);
}

PoolStats WorkerPool::Stats() const {
  absl::MutexLock lock(&mu_);
  PoolStats stats;
  for (const auto& [id, worker] : workers_) stats.workers_connected += worker.quarantined ? 0 : 1;
  stats.candidates_pending = static_cast<int64_t>(tasks_.size());
  return stats;
}

void WorkerPool::RequeueLocked(uint64_t task_id, AttemptOutcome outcome, absl::Time now,
                               const std::string& note) {
  TaskState& task = tasks_[task_id];
  RecordLocked(task_id, task, outcome, now, note);
  task.failed_on.insert(task.worker_id);
  task.worker_id.clear();
  // Retries go first, so that a generation is not held up behind fresh work.
  queued_[task.job_id].push_front(task_id);
}

uint64_t WorkerPool::NextTaskLocked(const std::string& worker_id) {
  // A worker may take a task it failed only when every connected worker has failed it.
  const std::string& name = workers_.at(worker_id).name;
  const auto may_take = [&](const TaskState& task) {
    if (task.barred.contains(name)) return false;
    if (!task.failed_on.contains(worker_id)) return true;
    for (const auto& [id, worker] : workers_) {
      if (!worker.quarantined && !task.failed_on.contains(id)) return false;
    }
    return true;
  };
  auto job = queued_.upper_bound(last_job_);
  for (size_t n = 0; n < queued_.size(); ++n, ++job) {
    if (job == queued_.end()) job = queued_.begin();
    std::deque<uint64_t>& queue = job->second;
    for (auto it = queue.begin(); it != queue.end(); ++it) {
      if (!may_take(tasks_[*it])) continue;
      const uint64_t task_id = *it;
      queue.erase(it);
      last_job_ = job->first;
      if (queue.empty()) queued_.erase(job);
      return task_id;
    }
  }
  return 0;
}

void WorkerPool::DispatchLocked() {
  const absl::Time now = absl::Now();
  for (auto& [worker_id, worker] : workers_) {
    if (worker.quarantined) continue;
    v1::CoordinatorMessage message;
    v1::Batch* batch = message.mutable_batch();
    while (static_cast<int>(worker.outstanding.size()) < worker.capacity) {
      // The next job after the one served last, round-robin.
      const uint64_t task_id = NextTaskLocked(worker_id);
      if (task_id == 0) break;

      TaskState& task = tasks_[task_id];
      if (worker.problems.insert(task.problem_id).second) {
        // The spec goes once per stream, before the first task that names it.
        if (batch->tasks_size() > 0) {
          worker.link->Send(message);
          batch->clear_tasks();
        }
        v1::CoordinatorMessage spec;
        *spec.mutable_problem() = problems_[task.problem_id];
        worker.link->Send(spec);
      }
      ++task.attempt;
      task.worker_id = worker_id;
      task.started = now;
      task.deadline = now + options_.task_deadline;
      worker.in_flight.insert(task_id);
      worker.outstanding[{task_id, task.attempt}] = {task.job_id, now};

      v1::Task* t = batch->add_tasks();
      t->set_task_id(task_id);
      t->set_attempt(task.attempt);
      t->set_problem_id(task.problem_id);
      t->mutable_genome()->Add(task.genome.begin(), task.genome.end());
      t->set_deadline_s(absl::ToDoubleSeconds(options_.task_deadline));
    }
    if (batch->tasks_size() > 0) worker.link->Send(message);
  }
  DropUnplaceableLocked(now);
}

void WorkerPool::DropUnplaceableLocked(absl::Time now) {
  if (barred_tasks_.empty()) return;
  // Not quarantined, owing no answer past its deadline.
  std::vector<std::pair<const std::string*, const Worker*>> available;
  for (const auto& [id, worker] : workers_) {
    if (!worker.quarantined && !worker.Owes(now - options_.task_deadline)) {
      available.emplace_back(&id, &worker);
    }
  }
  if (available.empty()) return;  // the task waits for a worker, as every task does
  std::vector<uint64_t> dropped;
  for (uint64_t task_id : barred_tasks_) {
    const TaskState& task = tasks_[task_id];
    if (!task.worker_id.empty()) continue;  // in flight
    bool placeable = false;
    for (auto w = available.begin(); !placeable && w != available.end(); ++w) {
      placeable = !task.barred.contains(w->second->name) && !task.failed_on.contains(*w->first);
    }
    if (!placeable) dropped.push_back(task_id);
  }
  for (uint64_t task_id : dropped) {
    auto t = tasks_.find(task_id);
    std::deque<uint64_t>& queue = queued_[t->second.job_id];
    queue.erase(std::find(queue.begin(), queue.end(), task_id));
    if (queue.empty()) queued_.erase(t->second.job_id);
    FinishLocked(t);
  }
}

void WorkerPool::Forget(const std::string& problem_id) {
  absl::MutexLock lock(&mu_);
  problems_.erase(problem_id);
  v1::CoordinatorMessage message;
  message.set_forget_problem_id(problem_id);
  for (auto& [id, worker] : workers_) {
    if (worker.problems.erase(problem_id) > 0) worker.link->Send(message);
  }
}

absl::Status WorkerPool::Evaluate(int64_t job_id, const v1::ProblemSpec& problem,
                                  absl::Span<const double> genomes, int n_genes,
                                  absl::Span<ga::Evaluation> out,
                                  const std::function<bool()>& cancelled, const ResultCheck& check,
                                  const Placement& placement) {
  Batch batch;
  batch.out = out;
  batch.check = check;
  batch.remaining = static_cast<int>(out.size());
  batch.producers = placement.producers;
  if (batch.producers != nullptr) batch.producers->assign(out.size(), "");
  {
    absl::MutexLock lock(&mu_);
    problems_[problem.problem_id()] = problem;
    for (size_t i = 0; i < out.size(); ++i) {
      const uint64_t task_id = next_task_id_++;
      TaskState& task = tasks_[task_id];
      task.job_id = job_id;
      task.problem_id = problem.problem_id();
      task.genome.assign(genomes.begin() + i * n_genes, genomes.begin() + (i + 1) * n_genes);
      task.batch = &batch;
      task.index = static_cast<int>(i);
      if (!placement.barred.empty() && !placement.barred[i].empty()) {
        task.barred = placement.barred[i];
        barred_tasks_.insert(task_id);
      }
      queued_[job_id].push_back(task_id);
      batch.task_ids.push_back(task_id);
    }
    DispatchLocked();
  }

  const auto done = [](Batch* b) { return b->remaining == 0 || !b->error.empty(); };
  absl::Status status = absl::OkStatus();
  absl::MutexLock lock(&mu_);
  while (!mu_.AwaitWithTimeout(absl::Condition(+done, &batch), kCancelPoll)) {
    if (cancelled()) {
      status = absl::CancelledError("cancelled");
      break;
    }
  }
  if (status.ok() && !batch.error.empty()) {
    status = absl::InvalidArgumentError(absl::StrCat("evaluation failed: ", batch.error));
  }
  // Whatever is left of the batch (after an error or a cancellation) is dropped; answers to it
  // arrive late and are ignored.
  for (uint64_t task_id : batch.task_ids) {
    auto t = tasks_.find(task_id);
    if (t == tasks_.end()) continue;
    if (!t->second.worker_id.empty()) workers_[t->second.worker_id].in_flight.erase(task_id);
    auto q = queued_.find(job_id);
    if (q != queued_.end()) {
      q->second.erase(std::remove(q->second.begin(), q->second.end(), task_id), q->second.end());
      if (q->second.empty()) queued_.erase(q);
    }
    barred_tasks_.erase(task_id);
    tasks_.erase(t);
  }
  return status;
}

std::vector<Attempt> WorkerPool::TakeAttempts(int64_t job_id) {
  absl::MutexLock lock(&mu_);
  std::vector<Attempt> taken;
  auto it = attempts_.find(job_id);
  if (it != attempts_.end()) {
    taken = std::move(it->second);
    attempts_.erase(it);
  }
  return taken;
}

}  // namespace pumatune::server
