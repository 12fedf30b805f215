// A job's warm start (JobSpec.seed_from): its initial population taken from another job's final
// population. Submit resolves it to check the spec; the runner resolves it again when the job
// starts or resumes. The source is in a final state, so both give the same rows, and a restarted
// coordinator starts the job as the first one would have.
#pragma once

#include <vector>

#include "absl/status/statusor.h"
#include "pumatune/v1/job.pb.h"
#include "server/jobs/spec/compiled_jobs.h"
#include "server/jobs/spec/job_spec.h"
#include "server/store/job_store.h"

namespace pumatune::server {

// The initial rows of `job` (ga::Options::initial_population: problem units, row-major, n_genes
// wide, at most islands × population_size rows) from the last committed generation of job
// seed_from.job_id, as job.proto's SeedFrom states. INVALID_ARGUMENT naming the field
// ("spec.seed_from.job_id: no job 7") for a source that does not exist, is of another kind than
// `job`, is not in a final state, has no committed generation or tunes other genes, and for a path
// job. The source is compiled through `jobs`.
absl::StatusOr<std::vector<double>> SeedPopulation(store::JobStore& store, CompiledJobs& jobs,
                                                   const CompiledJob& job,
                                                   const v1::SeedFrom& seed_from);

}  // namespace pumatune::server
