// The summaries of `pumatune show` print what a spec says: a spec filled in by
// problems::FillDefaults, as the coordinator stores it, reads as the defaults of its kind.
#include "client/output/job_summary.h"

#include <gtest/gtest.h>

#include <string>

#include "client/files/presets.h"
#include "client/output/job_state.h"
#include "worker/problems/spec_defaults.h"

namespace pumatune::cli {
namespace {

using problems::WithDefaults;

TEST(JobSummary, AFilledMracSpec) {
  v1::JobSpec spec;
  spec.mutable_mrac();
  spec = WithDefaults(spec);
  EXPECT_EQ(ProblemSummary(spec),
            "MRAC tuning: puma560-akb, diagonal, scenarios step (weight 1, unlimited)");
  EXPECT_EQ(GaSummary(spec),
            "4 islands × 70, 10 elites, crossover 0.8, gaussian mutation, migration forward 0.2 "
            "every 5");
  EXPECT_EQ(StoppingSummary(spec), "20 generations, stall 50, tolerance 1e-06");
  EXPECT_EQ(TotalGenerations(spec), 20u);
}

TEST(JobSummary, TheDefaultPreset) {
  const v1::JobSpec spec = WithDefaults(*Preset("default"));
  EXPECT_EQ(
      GaSummary(spec),
      "1 island × 14; islands cmaes (CMA-ES lambda 4 + 3 ln n, sigma0 0.5, clipped to the "
      "bounds); then a pattern-search polish with 25 % of the evaluations from mesh 0.15 and a "
      "combined search step");
  EXPECT_EQ(StoppingSummary(spec),
            "285 generations, stall 285, tolerance 1e-06, at most 4000 evaluations");
}

TEST(JobSummary, AFilledPathSpec) {
  v1::JobSpec spec;
  spec.mutable_path();
  spec = WithDefaults(spec);
  EXPECT_EQ(ProblemSummary(spec),
            "path planning: circle of 148 points (0.1 m), puma560-akb, tolerance 1 mm, stepwise, "
            "hand-set gains");
  EXPECT_EQ(GaSummary(spec), "1 island × 40, 10 elites, crossover 0.8, gaussian mutation");
  EXPECT_EQ(StoppingSummary(spec), "30 generations per point, stall 50, tolerance 1e-06");
  v1::Job job;
  *job.mutable_spec() = spec;
  job.mutable_path()->set_points(148);
  job.mutable_path()->set_planned(12);
  EXPECT_EQ(GenerationProgress(job), "12/148 points");
}

TEST(JobSummary, AFilledBenchmarkSpec) {
  v1::JobSpec spec;
  spec.mutable_benchmark();
  EXPECT_EQ(ProblemSummary(WithDefaults(spec)), "benchmark: rastrigin, 10 genes in [-5.12, 5.12]");
  spec.mutable_benchmark()->set_function(v1::BENCHMARK_FUNCTION_ZDT1);
  spec.mutable_ga()->set_islands(2);
  spec.mutable_ga()->set_population_size(20);
  spec.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_NSGA2);
  spec.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_NSGA2);
  spec.mutable_ga()->add_objectives("f1");
  spec.mutable_ga()->add_objectives("f2");
  spec = WithDefaults(spec);
  EXPECT_EQ(ProblemSummary(spec), "benchmark: zdt1, 10 genes in [0, 1]");
  EXPECT_EQ(GaSummary(spec),
            "2 islands × 20, migration forward 0.2 every 5; NSGA-II islands on f1, f2 (SBX eta "
            "15, mutation eta 20)");
}

TEST(JobSummary, CmaesIslandsAndPolish) {
  v1::JobSpec spec;
  spec.mutable_benchmark()->set_dimension(4);
  spec.mutable_ga()->set_islands(2);
  spec.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_GA);
  spec.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_CMAES);
  spec.mutable_ga()->mutable_polish()->set_budget_fraction(0.1);
  spec.mutable_ga()->set_verify(v1::VERIFY_POLICY_NONE);
  spec = WithDefaults(spec);
  EXPECT_EQ(GaSummary(spec),
            "2 islands × 70, 10 elites, crossover 0.8, gaussian mutation, migration forward 0.2 "
            "every 5; islands ga, cmaes (CMA-ES lambda 4 + 3 ln n, sigma0 0.5); then a "
            "pattern-search polish with 10 % of the evaluations; results unverified");

  spec.mutable_ga()->mutable_cmaes()->set_bounds(v1::BOUND_HANDLING_CLIP);
  EXPECT_NE(GaSummary(spec).find("(CMA-ES lambda 4 + 3 ln n, sigma0 0.5, clipped to the bounds)"),
            std::string::npos)
      << GaSummary(spec);
}

// Island algorithms without a CMA-ES island: no CMA-ES options to show.
TEST(JobSummary, GaIslandsNamed) {
  v1::JobSpec spec;
  spec.mutable_benchmark();
  spec.mutable_ga()->set_islands(2);
  spec.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_GA);
  spec.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_UNSPECIFIED);
  spec = WithDefaults(spec);
  EXPECT_EQ(GaSummary(spec),
            "2 islands × 70, 10 elites, crossover 0.8, gaussian mutation, migration forward 0.2 "
            "every 5; islands ga, ga");
}

// A small population's elites are capped below it, and the summary says so.
TEST(JobSummary, ElitesOfASmallPopulation) {
  v1::JobSpec spec;
  spec.mutable_mrac();
  spec.mutable_ga()->set_islands(1);
  spec.mutable_ga()->set_population_size(6);
  spec = WithDefaults(spec);
  EXPECT_EQ(GaSummary(spec), "1 island × 6, 5 elites, crossover 0.8, gaussian mutation");
}

}  // namespace
}  // namespace pumatune::cli
