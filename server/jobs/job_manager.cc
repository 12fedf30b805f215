#include "server/jobs/job_manager.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "pumatune/v1/job_states.h"
#include "server/jobs/run/path_job.h"
#include "server/jobs/run/tuning_run.h"
#include "server/jobs/spec/job_spec.h"
#include "server/jobs/spec/printable_text.h"
#include "server/jobs/spec/seed_from.h"
#include "server/store/sqlite/status.h"

namespace pumatune::server {

JobManager::JobManager(store::JobStore* store, WorkerPool* pool, JobManagerOptions options)
    : store_(store), pool_(pool), options_(options), compiled_(store) {}

JobManager::~JobManager() { Shutdown(); }

absl::Status JobManager::Start() {
  absl::StatusOr<std::vector<v1::Job>> unfinished = store_->UnfinishedJobs();
  if (!unfinished.ok()) return unfinished.status();
  {
    absl::MutexLock lock(&mu_);
    // Running jobs first: they were started before any queued one.
    for (const v1::Job& job : *unfinished) {
      if (job.state() == v1::JOB_STATE_RUNNING) queue_.push_back(job.id());
    }
    for (const v1::Job& job : *unfinished) {
      if (job.state() == v1::JOB_STATE_QUEUED) queue_.push_back(job.id());
    }
  }
  for (int i = 0; i < options_.max_running_jobs; ++i)
    runners_.emplace_back([this] { RunnerLoop(); });
  return absl::OkStatus();
}

void JobManager::Shutdown() {
  {
    absl::MutexLock lock(&mu_);
    shutting_down_ = true;
  }
  for (std::thread& t : runners_) t.join();
  runners_.clear();
}

absl::StatusOr<v1::Job> JobManager::Submit(const v1::JobSpec& submitted,
                                           const std::string& request_id) {
  if (const std::string why = WhyNotPrintable(request_id, kMaxRequestIdLength); !why.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("request_id: ", why));
  }
  v1::JobSpec given = submitted;
  if (given.has_path()) {
    if (absl::Status s = ResolveGains(*given.mutable_path()); !s.ok()) return s;
  }
  // What is stored is what runs: the spec with its defaults filled in (compiled->spec).
  absl::StatusOr<CompiledJob> compiled = CompileJob(given);
  if (!compiled.ok()) return compiled.status();
  v1::JobSpec& spec = compiled->spec;
  if (spec.has_seed_from()) {
    absl::StatusOr<std::vector<double>> rows =
        SeedPopulation(*store_, compiled_, *compiled, spec.seed_from());
    if (!rows.ok()) return rows.status();
    spec.mutable_seed_from()->set_count(rows->size() / compiled->problem.n_genes());
  }
  if (!request_id.empty()) {
    // A retry of a submission that was stored: its job, even when the queue is full now.
    absl::StatusOr<std::optional<int64_t>> known = store_->JobOfRequest(request_id, spec);
    if (!known.ok()) return known.status();
    if (known->has_value()) return store_->GetJob(**known);
  }
  {
    absl::MutexLock lock(&mu_);
    if (static_cast<int>(queue_.size()) >= options_.max_queued_jobs) {
      return absl::ResourceExhaustedError(
          absl::StrCat("the queue holds ", queue_.size(), " jobs already"));
    }
  }
  if (!store_->writable()) {
    // A small insert could still fit in the space a failed commit left; it is not tried.
    return absl::UnavailableError(
        absl::StrCat("the job was not stored: ", store_->write_fault().message()));
  }
  bool existed = false;
  absl::StatusOr<int64_t> id = store_->CreateJob(spec, request_id, &existed);
  if (!id.ok()) {
    return absl::Status(id.status().code(),
                        absl::StrCat("the job was not stored: ", id.status().message()));
  }
  if (!existed) {
    if (options_.metrics != nullptr) options_.metrics->JobSubmitted();
    compiled_.Put(*id, std::make_shared<const CompiledJob>(*std::move(compiled)));
    absl::MutexLock lock(&mu_);
    queue_.push_back(*id);
  }
  return store_->GetJob(*id);
}

absl::Status JobManager::ResolveGains(v1::PathPlanning& path) {
  if (path.gains_from_job() == 0) return absl::OkStatus();
  const std::string field = "spec.path.gains_from_job";
  if (path.gains_size() > 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": give gains or gains_from_job, not both"));
  }
  absl::StatusOr<v1::Job> source = store_->GetJob(path.gains_from_job());
  if (!source.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(field, ": ", source.status().message()));
  }
  if (!source->spec().has_mrac()) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": job ", source->id(), " is not an MRAC tuning job"));
  }
  absl::StatusOr<std::optional<v1::Individual>> best =
      store_->generations().BestIndividual(source->id());
  if (!best.ok()) return best.status();
  if (!best->has_value()) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": job ", source->id(), " has no committed generation yet"));
  }
  absl::StatusOr<std::shared_ptr<const CompiledJob>> compiled = compiled_.Get(source->id());
  if (!compiled.ok()) return compiled.status();
  path.mutable_gains()->Resize((*best)->genome_size(), 0.0);
  (*compiled)->problem.DecodeRows(
      (*best)->genome(), absl::MakeSpan(path.mutable_gains()->mutable_data(), path.gains_size()));
  path.set_parameterization(source->spec().mrac().parameterization());
  return absl::OkStatus();
}

absl::StatusOr<v1::Job> JobManager::Cancel(int64_t job_id, const std::string& reason,
                                           absl::Duration wait) {
  absl::StatusOr<v1::Job> job = store_->GetJob(job_id);
  if (!job.ok() || v1::IsFinal(job->state())) return job;
  const std::string why = reason.empty() ? "cancelled by client" : reason;
  bool queued = false;
  {
    absl::MutexLock lock(&mu_);
    cancelled_.emplace(job_id, why);
    // A job in the queue is in no runner: queued, held after a storage fault, or waiting to
    // resume; it ends here.
    auto it = std::find(queue_.begin(), queue_.end(), job_id);
    if (it != queue_.end()) {
      queue_.erase(it);
      queued = true;
    }
  }
  if (queued) {
    if (absl::Status s = Transition(job_id, v1::JOB_STATE_CANCELLED, why);
        store::sqlite::IsStorageFault(s)) {
      // Back in the queue: the runner that takes it ends it CANCELLED (RunJob, cancelled_).
      Hold(job_id, s);
    }
  } else {
    // The runner sees the flag within one generation; its end cannot be stored while the store
    // cannot write.
    const absl::Time until = absl::Now() + wait;
    while (absl::Now() < until && store_->writable()) {
      job = store_->GetJob(job_id);
      if (!job.ok() || v1::IsFinal(job->state())) break;
      absl::SleepFor(absl::Milliseconds(20));
    }
  }
  job = store_->GetJob(job_id);
  if (job.ok() && !v1::IsFinal(job->state()) && !store_->writable()) {
    return absl::UnavailableError(
        absl::StrCat("job ", job_id, " is not cancelled yet: ", store_->write_fault().message(),
                     "; it ends CANCELLED once the database can be written"));
  }
  return job;
}

bool JobManager::Cancelled(int64_t job_id) {
  absl::MutexLock lock(&mu_);
  return cancelled_.count(job_id) > 0;
}

std::string JobManager::CancelReason(int64_t job_id) {
  absl::MutexLock lock(&mu_);
  auto it = cancelled_.find(job_id);
  return it == cancelled_.end() ? "cancelled" : it->second;
}

bool JobManager::ShuttingDown() {
  absl::MutexLock lock(&mu_);
  return shutting_down_;
}

absl::Status JobManager::Transition(int64_t job_id, v1::JobState state, const std::string& reason) {
  v1::JobEvent event;
  if (absl::Status s = store_->SetState(job_id, state, reason, &event); !s.ok()) return s;
  hub_.Publish(event);
  return absl::OkStatus();
}

void JobManager::Finish(int64_t job_id, v1::JobState state, const std::string& reason) {
  if (absl::Status s = Transition(job_id, state, reason); store::sqlite::IsStorageFault(s)) {
    Hold(job_id, s);
  }
}

void JobManager::Fail(int64_t job_id, const absl::Status& status, const std::string& context) {
  if (store::sqlite::IsStorageFault(status)) {
    Hold(job_id, status);
  } else {
    Finish(job_id, v1::JOB_STATE_FAILED, absl::StrCat(context, status.message()));
  }
}

void JobManager::Hold(int64_t job_id, const absl::Status& fault) {
  // A fault met on a read counts too: no runner takes the job again before a probe succeeds.
  store_->ReportFault(fault);
  absl::MutexLock lock(&mu_);
  queue_.push_front(job_id);
}

void JobManager::RunnerLoop() {
  while (true) {
    int64_t job_id = 0;
    {
      absl::MutexLock lock(&mu_);
      const auto ready = [](JobManager* m) ABSL_EXCLUSIVE_LOCKS_REQUIRED(m->mu_) {
        return m->shutting_down_ || !m->queue_.empty();
      };
      mu_.AwaitWithTimeout(absl::Condition(+ready, this), absl::Milliseconds(200));
      if (shutting_down_) return;
      if (queue_.empty()) continue;
      if (!store_->writable()) {
        // While the store cannot write, a job could only fail: they wait in the queue.
        mu_.AwaitWithTimeout(absl::Condition(&shutting_down_), absl::Milliseconds(200));
        continue;
      }
      job_id = queue_.front();
      queue_.pop_front();
    }
    RunJob(job_id);
  }
}

void JobManager::RunJob(int64_t job_id) {
  if (Cancelled(job_id)) {
    Finish(job_id, v1::JOB_STATE_CANCELLED, CancelReason(job_id));
    return;
  }
  absl::StatusOr<v1::Job> job = store_->GetJob(job_id);
  if (!job.ok()) {
    // A damaged row (DATA_LOSS) fails this job alone; its state column still takes the news.
    Fail(job_id, job.status());
    return;
  }
  absl::StatusOr<std::shared_ptr<const CompiledJob>> compiled = compiled_.Get(job_id);
  if (!compiled.ok()) {
    Fail(job_id, compiled.status());
    return;
  }
  if (job->spec().has_seed_from()) {
    absl::StatusOr<std::vector<double>> rows =
        SeedPopulation(*store_, compiled_, **compiled, job->spec().seed_from());
    if (!rows.ok()) {
      Fail(job_id, rows.status());
      return;
    }
    auto seeded = std::make_shared<CompiledJob>(**compiled);
    seeded->options.initial_population = *std::move(rows);
    *compiled = std::move(seeded);
  }
  if (job->state() == v1::JOB_STATE_QUEUED) {
    if (absl::Status s = Transition(job_id, v1::JOB_STATE_RUNNING, "started"); !s.ok()) {
      Fail(job_id, s);
      return;
    }
  }
  RunToEnd(job_id, **compiled);
}

void JobManager::RunToEnd(int64_t job_id, const CompiledJob& compiled) {
  const RunContext context{store_, pool_, &hub_,
                           [this, job_id] { return Cancelled(job_id) || ShuttingDown(); },
                           options_.metrics};
  absl::StatusOr<std::string> outcome = compiled.path.has_value()
                                            ? RunPathJob(job_id, compiled, context)
                                            : RunTuningJob(job_id, compiled, context);
  if (Cancelled(job_id)) {
    Finish(job_id, v1::JOB_STATE_CANCELLED, CancelReason(job_id));
  } else if (ShuttingDown()) {
    // Left RUNNING: the next coordinator resumes it from its last committed generation or
    // waypoint.
  } else if (!outcome.ok()) {
    Fail(job_id, outcome.status());
  } else {
    Finish(job_id, v1::JOB_STATE_SUCCEEDED, *outcome);
  }
}

}  // namespace pumatune::server
