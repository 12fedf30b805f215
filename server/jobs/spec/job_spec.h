// A submitted pumatune.v1.JobSpec checked and compiled, once, into everything derived from it that
// the GA engine, the workers and the queries need (SPEC 7 Job, Limits). Every defaulted field
// takes the default its proto comment states, as problems::FillDefaults
// (worker/problems/spec_defaults.h) writes it: CompileJob fills the spec once and compiles the
// filled spec, so that a spec compiles to the same job filled or not.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "pumatune/v1/job.pb.h"
#include "pumatune/v1/worker.pb.h"
#include "server/ga/options.h"
#include "server/ga/problem.h"
#include "server/jobs/spec/path_spec.h"
#include "server/pool/worker_pool.h"
#include "worker/problems/tuning_from_proto.h"

namespace pumatune::server {

// Bounds on what one job may ask for (SPEC 7 Limits).
inline constexpr size_t kMaxNameLength = 200;  // bytes of UTF-8
// The largest spec, protobuf-encoded: above the largest custom scenario (kMaxTrajectorySamples
// samples, ~1.3 MB), below the replies' limit (job_queries.h kMaxReplyBytes, 3 MiB).
inline constexpr size_t kMaxSpecBytes = 2 << 20;
// The most a job may store (individuals with genes and diagnostics over all generations): the
// database stays far below the disk, and the coordinator's memory far below the machine's.
inline constexpr double kMaxJobBytes = 1 << 30;
// The longest submission request id, bytes of UTF-8.
inline constexpr size_t kMaxRequestIdLength = 128;
// The longest cancel reason, bytes of UTF-8.
inline constexpr size_t kMaxReasonLength = 1000;
inline constexpr int kMaxIslands = 64;
inline constexpr int kMaxPopulation = 10000;
inline constexpr int kMaxCandidatesPerGeneration = 100000;  // islands × population
inline constexpr int kMaxGenerations = 100000;
// Stopping.max_evaluations: as many as the most generations of the most candidates.
inline constexpr uint64_t kMaxEvaluations = uint64_t{kMaxGenerations} * kMaxCandidatesPerGeneration;
inline constexpr int kMaxBenchmarkDimension = 1000;
inline constexpr double kMaxWallTime = 7 * 24 * 3600.0;  // s
inline constexpr int kMaxScenarios = 16;
inline constexpr int kMaxTrajectorySamples = 20000;  // per custom scenario
inline constexpr int kMaxGeneBounds = 185;           // the full parameterization's genes
inline constexpr int kMaxRequirements = 16;          // per scenario
// Integration steps of one evaluation, summed over its scenarios: 2e6 is 400 s of simulated time
// at the default 1 ms, about 2 s of CPU.
inline constexpr double kMaxStepsPerEvaluation = 2e6;

struct CompiledJob {
  // The spec with its defaults filled in (problems::FillDefaults): what the coordinator stores
  // and what runs.
  v1::JobSpec spec;
  ga::Problem problem;
  ga::Options options;
  // What workers evaluate; problem_id is left for the caller to set. Unset for a path job, whose
  // runner makes one per point.
  v1::ProblemSpec worker_problem;
  // An MRAC job's tuning problem as the workers build it from worker_problem (its objectives,
  // traces and the shape of its results come from it); null for other jobs.
  std::shared_ptr<const problems::Tuning> mrac;
  // What each of the workers' results must be: the problem's diagnostics, a fitness of at least
  // problems::kLeastFitness. A path job's is a point's (every point has the same shape).
  ResultCheck check;
  // For a path job: `problem` is θ1..θ6 within the joint limits and `options` one point's GA.
  std::optional<CompiledPath> path;
};

// INVALID_ARGUMENT naming the field below the spec ("spec.ga.population_size: ...") for anything
// out of range or unknown. The spec may be given filled or not.
absl::StatusOr<CompiledJob> CompileJob(const v1::JobSpec& spec);

}  // namespace pumatune::server
