#include "tests/integration/job_specs.h"

#include "absl/strings/str_cat.h"
#include "client/files/presets.h"

namespace pumatune::integration {
namespace {

void SetGa(v1::JobSpec& spec, uint64_t seed, uint32_t generations, uint32_t islands,
           uint32_t population) {
  v1::GaOptions& ga = *spec.mutable_ga();
  ga.set_islands(islands);
  ga.set_population_size(population);
  ga.set_elite_count(2);
  ga.set_crossover_fraction(0.8);
  ga.mutable_mutation()->set_kind(v1::MUTATION_KIND_GAUSSIAN);
  ga.mutable_migration()->set_direction(v1::MIGRATION_DIRECTION_FORWARD);
  ga.mutable_migration()->set_interval(2);
  ga.mutable_migration()->set_fraction(0.2);
  spec.set_seed(seed);
  spec.mutable_stopping()->set_generations(generations);
  // Only the generation limit ends these jobs, however the fitness evolves.
  spec.mutable_stopping()->set_stall_generations(generations + 1);
}

}  // namespace

v1::JobSpec MracJob(uint64_t seed, uint32_t generations, uint32_t islands, uint32_t population) {
  // The paper preset's problem (the step scenario), with smaller GA settings. The first second of
  // the step holds its transient; it costs a fifth of the paper's 5 s, also for the stiff genomes
  // that run into dopri5's step budget (sim::kMaxStepsPerSecond).
  v1::JobSpec spec = *cli::Preset("paper");
  spec.set_name("mrac");
  spec.mutable_mrac()->mutable_scenarios(0)->set_duration_s(kMracDuration);
  SetGa(spec, seed, generations, islands, population);
  return spec;
}

namespace {

void SetNsga2(v1::JobSpec& spec, const char* f1, const char* f2) {
  v1::GaOptions& ga = *spec.mutable_ga();
  for (uint32_t k = 0; k < ga.islands(); ++k) ga.add_algorithms(v1::ISLAND_ALGORITHM_NSGA2);
  ga.add_objectives(f1);
  ga.add_objectives(f2);
}

}  // namespace

v1::JobSpec Zdt1Job(uint64_t seed, uint32_t generations, uint32_t islands, uint32_t population) {
  v1::JobSpec spec;
  spec.set_name("zdt1");
  spec.mutable_benchmark()->set_function(v1::BENCHMARK_FUNCTION_ZDT1);
  SetGa(spec, seed, generations, islands, population);
  SetNsga2(spec, "f1", "f2");
  return spec;
}

v1::JobSpec Nsga2MracJob(uint64_t seed, uint32_t generations, uint32_t islands,
                         uint32_t population) {
  v1::JobSpec spec = MracJob(seed, generations, islands, population);
  spec.set_name("mrac-nsga2");
  SetNsga2(spec, "J", "effort");
  return spec;
}

v1::JobSpec DivergingMracJob(uint64_t seed, uint32_t generations, uint32_t islands,
                             uint32_t population) {
  v1::JobSpec spec = MracJob(seed, generations, islands, population);
  for (int joint = 1; joint <= 6; ++joint) {
    v1::GeneBound& bound = *spec.mutable_mrac()->add_bounds();
    bound.set_name(absl::StrCat("Kv", joint));
    bound.set_lo(-2000);
    bound.set_hi(-1000);
  }
  v1::GeneBound& beta = *spec.mutable_mrac()->add_bounds();
  beta.set_name("beta");
  beta.set_lo(1);
  beta.set_hi(10);
  beta.set_log_scale(true);
  return spec;
}

v1::JobSpec MixedMracJob(uint64_t seed, uint32_t generations) {
  v1::JobSpec spec = MracJob(seed, generations, /*islands=*/2, /*population=*/20);
  spec.set_name("mrac-ga-cmaes");
  spec.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_GA);
  spec.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_CMAES);
  return spec;
}

v1::JobSpec PolishedMracJob(uint64_t seed, uint32_t generations) {
  v1::JobSpec spec = MracJob(seed, generations, /*islands=*/2, /*population=*/20);
  spec.set_name("mrac-polished");
  spec.mutable_ga()->mutable_polish()->set_budget_fraction(0.5);
  return spec;
}

v1::JobSpec BenchmarkJob(uint64_t seed, uint32_t generations, uint32_t islands,
                         uint32_t population) {
  v1::JobSpec spec;
  spec.set_name("rastrigin");
  spec.mutable_benchmark()->set_function(v1::BENCHMARK_FUNCTION_RASTRIGIN);
  spec.mutable_benchmark()->set_dimension(10);
  SetGa(spec, seed, generations, islands, population);
  return spec;
}

v1::JobSpec EarlyPolishedBenchmarkJob(uint64_t seed) {
  v1::JobSpec spec = BenchmarkJob(seed, /*generations=*/30, /*islands=*/2, /*population=*/10);
  spec.set_name("rastrigin-polished");
  spec.mutable_stopping()->set_max_evaluations(100);
  spec.mutable_ga()->mutable_polish()->set_budget_fraction(0.5);
  return spec;
}

}  // namespace pumatune::integration
