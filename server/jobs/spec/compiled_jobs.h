// Each stored job compiled once (job_spec.h CompileJob): a stored spec never changes, so its
// CompiledJob is kept by job id and shared read-only, by the submission that compiled it, the
// runner, the queries and the jobs that name it (seed_from, gains_from_job). At most kCapacity
// are kept; the oldest kept goes first.
//
// Thread-safe. A job is compiled outside the lock: two threads that miss the same job at once
// may both compile it, to the same result.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <memory>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "server/jobs/spec/job_spec.h"
#include "server/store/job_store.h"

namespace pumatune::server {

class CompiledJobs {
 public:
  static constexpr size_t kCapacity = 64;

  // `store` must outlive this.
  explicit CompiledJobs(store::JobStore* store) : store_(store) {}

  // Keeps `job`, compiled from job `job_id`'s stored spec.
  void Put(int64_t job_id, std::shared_ptr<const CompiledJob> job);
  // The job compiled, from the store when it is not kept: the store's errors (NOT_FOUND,
  // DATA_LOSS) and CompileJob's.
  absl::StatusOr<std::shared_ptr<const CompiledJob>> Get(int64_t job_id);

 private:
  store::JobStore* const store_;
  absl::Mutex mu_;
  std::map<int64_t, std::shared_ptr<const CompiledJob>> jobs_ ABSL_GUARDED_BY(mu_);
  std::deque<int64_t> order_ ABSL_GUARDED_BY(mu_);  // ids kept, oldest first
};

}  // namespace pumatune::server
