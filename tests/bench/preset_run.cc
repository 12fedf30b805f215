#include "tests/bench/preset_run.h"

#include <time.h>

#include <stdexcept>
#include <utility>

#include "client/files/presets.h"
#include "server/jobs/spec/job_spec.h"
#include "worker/sim/tuning.h"

namespace pumatune::bench {
namespace {

double WallSeconds() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

absl::StatusOr<v1::JobSpec> Spec(const PresetRunOptions& o) {
  absl::StatusOr<v1::JobSpec> spec = cli::Preset(o.preset);
  if (!spec.ok()) return spec.status();
  spec->set_seed(o.seed);
  if (o.generations > 0) spec->mutable_stopping()->set_generations(o.generations);
  if (o.actuators.has_value()) {
    for (v1::WeightedScenario& ws : *spec->mutable_mrac()->mutable_scenarios()) {
      ws.set_actuators(*o.actuators);
    }
  }
  return spec;
}

}  // namespace

absl::StatusOr<CompiledPreset> CompilePreset(const v1::JobSpec& spec) {
  absl::StatusOr<server::CompiledJob> job = server::CompileJob(spec);
  if (!job.ok()) return job.status();
  absl::StatusOr<problems::Tuning> mrac = problems::TuningFromProto(spec.mrac());
  if (!mrac.ok()) return mrac.status();
  return CompiledPreset{spec, std::move(job->problem), std::move(job->options), *std::move(mrac)};
}

ga::ThreadPoolEvaluator::Fitness MracFitness(const problems::Tuning& mrac) {
  return [&mrac](absl::Span<const double> genome) {
    absl::StatusOr<sim::TuningEvaluation> e = sim::Evaluate(mrac.problem, mrac.plants, genome);
    if (!e.ok()) throw std::runtime_error(e.status().ToString());
    return ga::Evaluation{e->fitness, std::move(e->diagnostics)};
  };
}

absl::StatusOr<PresetRun> RunPreset(
    const PresetRunOptions& o,
    const std::function<void(int generation, double best, int64_t evaluations)>& on_generation) {
  absl::StatusOr<v1::JobSpec> spec = Spec(o);
  if (!spec.ok()) return spec.status();
  absl::StatusOr<CompiledPreset> preset = CompilePreset(*spec);
  if (!preset.ok()) return preset.status();
  PresetRun run{std::move(preset->spec), preset->problem, std::move(preset->mrac), {}, {}, {}, 0};
  absl::StatusOr<ga::ThreadPoolEvaluator> evaluator =
      ga::ThreadPoolEvaluator::Create(o.threads, MracFitness(run.mrac));
  if (!evaluator.ok()) return evaluator.status();
  absl::StatusOr<ga::Engine> engine = ga::Engine::Create(run.problem, preset->options, &*evaluator);
  if (!engine.ok()) return engine.status();
  engine->set_observer([&](const ga::GenerationEvent& event, const ga::State& state) {
    run.best_per_generation.push_back(state.best_history.back());
    run.evaluations_per_generation.push_back(event.evaluations);
    if (on_generation)
      on_generation(event.generation, state.best_history.back(), event.evaluations);
  });
  const double start = WallSeconds();
  absl::StatusOr<ga::Outcome> outcome = engine->Run();
  run.wall_time = WallSeconds() - start;
  if (!outcome.ok()) return outcome.status();
  run.outcome = *std::move(outcome);
  return run;
}

}  // namespace pumatune::bench
