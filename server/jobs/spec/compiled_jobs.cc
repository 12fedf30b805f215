#include "server/jobs/spec/compiled_jobs.h"

#include <utility>

namespace pumatune::server {

void CompiledJobs::Put(int64_t job_id, std::shared_ptr<const CompiledJob> job) {
  absl::MutexLock lock(&mu_);
  if (!jobs_.insert_or_assign(job_id, std::move(job)).second) return;
  order_.push_back(job_id);
  if (order_.size() > kCapacity) {
    jobs_.erase(order_.front());
    order_.pop_front();
  }
}

absl::StatusOr<std::shared_ptr<const CompiledJob>> CompiledJobs::Get(int64_t job_id) {
  {
    absl::MutexLock lock(&mu_);
    if (auto it = jobs_.find(job_id); it != jobs_.end()) return it->second;
  }
  absl::StatusOr<v1::Job> job = store_->GetJob(job_id);
  if (!job.ok()) return job.status();
  absl::StatusOr<CompiledJob> compiled = CompileJob(job->spec());
  if (!compiled.ok()) return compiled.status();
  auto shared = std::make_shared<const CompiledJob>(*std::move(compiled));
  Put(job_id, shared);
  return shared;
}

}  // namespace pumatune::server
