// Runs the coordinator's jobs (SPEC 7): validates and queues submissions, runs up to
// max_running_jobs at once on the shared worker pool, commits every generation with its events
// and evaluation attempts in one transaction, publishes events to watchers, and on start resumes
// every unfinished job from its last committed generation.
//
// A storage fault (the disk full, the file read-only) fails no job: the job goes back to the
// queue's front, no runner takes a job while the store is unwritable, and once it can write
// again (JobStore::ProbeWrite) the job resumes from its last committed generation, ending with
// the generations and best it would have had.
//
// Thread-safe. Shutdown() stops dispatching: running jobs drop the generation in progress and stay
// RUNNING in the store, to be resumed by the next coordinator.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "pumatune/v1/job.pb.h"
#include "server/ga/engine.h"
#include "server/jobs/event_hub.h"
#include "server/jobs/spec/compiled_jobs.h"
#include "server/jobs/spec/job_spec.h"
#include "server/metrics/coordinator_metrics.h"
#include "server/pool/worker_pool.h"
#include "server/store/job_store.h"

namespace pumatune::server {

struct JobManagerOptions {
  int max_running_jobs = 4;
  int max_queued_jobs = 1000;
  CoordinatorMetrics* metrics = nullptr;  // counts submissions and commits; null: none
};

class JobManager {
 public:
  JobManager(store::JobStore* store, WorkerPool* pool, JobManagerOptions options = {});
  ~JobManager();

  // Queues the store's unfinished jobs (RUNNING ones resume) and starts the runners.
  absl::Status Start();
  // Stops dispatching and joins the runners.
  void Shutdown();

  // INVALID_ARGUMENT naming the field for a bad spec (nothing is stored then). The spec is stored
  // with its defaults filled in (problems::FillDefaults), a path spec with the gains of
  // gains_from_job, a seed_from with the number of rows it takes (seed_from.h); RESOURCE_EXHAUSTED
  // when the queue is full. With a request_id, a retry of a stored submission returns its job.
  absl::StatusOr<v1::Job> Submit(const v1::JobSpec& spec, const std::string& request_id = "");
  // Marks a job in the queue (queued, held after a storage fault, or waiting to resume) CANCELLED
  // at once; a running one stops within one generation, and this
  // waits up to `wait` for it to reach CANCELLED. A finished job is returned unchanged.
  absl::StatusOr<v1::Job> Cancel(int64_t job_id, const std::string& reason,
                                 absl::Duration wait = absl::Seconds(10));
  // Events of `job_id` from now on.
  std::shared_ptr<EventHub::Subscription> Subscribe(int64_t job_id) {
    return hub_.Subscribe(job_id);
  }

  store::JobStore* store() const { return store_; }

 private:
  void RunnerLoop();
  void RunJob(int64_t job_id);
  // Runs a compiled job (RunTuningJob or RunPathJob) and stores how it ended: CANCELLED once
  // cancelled, left RUNNING on shutdown, else FAILED or SUCCEEDED with its reason.
  void RunToEnd(int64_t job_id, const CompiledJob& compiled);
  // A path spec's gains_from_job: the best gains of that finished tuning job copied into gains,
  // so that the job stays the same whatever happens to the other one.
  absl::Status ResolveGains(v1::PathPlanning& path);
  // Stores and publishes a state transition.
  absl::Status Transition(int64_t job_id, v1::JobState state, const std::string& reason);
  // A transition that ends a run: held (Hold) if the store cannot take it.
  void Finish(int64_t job_id, v1::JobState state, const std::string& reason);
  // Ends a run that failed with `status`: FAILED with `context` and its message, or held when
  // it is a storage fault.
  void Fail(int64_t job_id, const absl::Status& status, const std::string& context = "");
  // Puts a job that met the storage fault `fault` back at the queue's front, to resume once the
  // store can write.
  void Hold(int64_t job_id, const absl::Status& fault);
  bool Cancelled(int64_t job_id);
  std::string CancelReason(int64_t job_id);
  bool ShuttingDown();

  store::JobStore* const store_;
  WorkerPool* const pool_;
  const JobManagerOptions options_;
  CompiledJobs compiled_;  // from Submit to the runner; the sources of seed_from, gains_from_job
  EventHub hub_;

  absl::Mutex mu_;
  std::deque<int64_t> queue_ ABSL_GUARDED_BY(mu_);
  std::map<int64_t, std::string> cancelled_ ABSL_GUARDED_BY(mu_);  // job id → reason
  bool shutting_down_ ABSL_GUARDED_BY(mu_) = false;
  std::vector<std::thread> runners_;
};

}  // namespace pumatune::server
