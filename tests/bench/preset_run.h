// One preset's tuning job run in process, as the coordinator compiles it, with the island GA on
// a thread pool instead of workers: shared by bench_tune and bench_presets. Its compilation and
// fitness serve bench_search too.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "pumatune/v1/job.pb.h"
#include "server/ga/engine.h"
#include "server/ga/options.h"
#include "server/ga/problem.h"
#include "server/ga/thread_pool_evaluator.h"
#include "worker/problems/tuning_from_proto.h"

namespace pumatune::bench {

// A spec compiled as the coordinator compiles it (server::CompileJob), with the MRAC problem its
// workers simulate: shared by RunPreset and bench_search.
struct CompiledPreset {
  v1::JobSpec spec;
  ga::Problem problem;  // genes in search space: log10 for log-scale genes
  ga::Options options;
  problems::Tuning mrac;
};

absl::StatusOr<CompiledPreset> CompilePreset(const v1::JobSpec& spec);

// The fitness a worker computes for a genome in problem units, sim::Evaluate's, for a
// ThreadPoolEvaluator: a failed evaluation throws std::runtime_error. `mrac` must outlive it.
ga::ThreadPoolEvaluator::Fitness MracFitness(const problems::Tuning& mrac);

struct PresetRunOptions {
  std::string preset = "paper";
  uint64_t seed = 1;
  std::optional<v1::ActuatorMode> actuators;  // overrides every scenario's
  uint32_t generations = 0;                   // 0: the preset's
  int threads = 1;
};

struct PresetRun {
  v1::JobSpec spec;
  ga::Problem problem;
  problems::Tuning mrac;
  ga::Outcome outcome;  // its genome in problem units
  std::vector<double> best_per_generation;
  std::vector<int64_t> evaluations_per_generation;
  double wall_time = 0;  // s
};

// Runs the job; `on_generation` (may be empty) sees each committed generation's best.
absl::StatusOr<PresetRun> RunPreset(
    const PresetRunOptions& options,
    const std::function<void(int generation, double best, int64_t evaluations)>& on_generation);

}  // namespace pumatune::bench
