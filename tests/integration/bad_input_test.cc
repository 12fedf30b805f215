// Bad input (issue 4): malformed or out-of-range job specs get INVALID_ARGUMENT naming the field,
// leave no trace in the database, and the coordinator keeps serving.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "tests/integration/cluster.h"
#include "tests/integration/database.h"
#include "tests/integration/job_specs.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

struct BadSpec {
  std::string field;  // As the message must name it, below "spec.".
  std::function<void(v1::JobSpec&)> spoil;
};

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInfinity = std::numeric_limits<double>::infinity();

v1::WeightedScenario& Scenario(v1::JobSpec& s) { return *s.mutable_mrac()->mutable_scenarios(0); }

// Each spoils MracJob in one field, or turns it into a spoiled benchmark job.
std::vector<BadSpec> BadSpecs() {
  return {
      {"spec.name", [](v1::JobSpec& s) { s.set_name(std::string(201, 'n')); }},
      {"spec.name", [](v1::JobSpec& s) { s.set_name("clear\x1b[2J"); }},
      {"spec.name", [](v1::JobSpec& s) { s.set_name("job 7 SUCCEEDED\njob 8"); }},
      {"spec.name", [](v1::JobSpec& s) { s.set_name(std::string("nul\0", 4)); }},
      {"spec",  // 2.2 MB encoded, over the 2 MiB limit
       [](v1::JobSpec& s) {
         for (int k = 0; k < 11; ++k)
           s.mutable_mrac()->add_bounds()->set_name(std::string(200000, 'g'));
       }},
      {"spec.stopping.generations",  // 10 GB of individuals
       [](v1::JobSpec& s) {
         s.mutable_ga()->set_islands(64);
         s.mutable_ga()->set_population_size(1562);
         s.mutable_stopping()->set_generations(100);
       }},
      {"spec.ga.verify",
       [](v1::JobSpec& s) { s.mutable_ga()->set_verify(static_cast<v1::VerifyPolicy>(9)); }},
      {"spec.mrac.scenarios",
       [](v1::JobSpec& s) {
         for (int k = 0; k < 16; ++k) *s.mutable_mrac()->add_scenarios() = Scenario(s);
       }},
      {"spec.mrac.scenarios",
       [](v1::JobSpec& s) {
         Scenario(s).set_duration_s(30);
         Scenario(s).set_dt_s(1e-5);
       }},
      {"spec.mrac.bounds",
       [](v1::JobSpec& s) {
         for (int k = 0; k < 186; ++k) s.mutable_mrac()->add_bounds()->set_name("Kp1");
       }},
      {"spec.mrac.scenarios[0].samples",
       [](v1::JobSpec& s) {
         Scenario(s).set_name("custom");
         for (int k = 0; k < 20001; ++k) Scenario(s).add_samples()->set_t(k);
       }},
      {"spec.problem", [](v1::JobSpec& s) { s.clear_mrac(); }},
      {"spec.mrac.scenarios[0].terms.effort",
       [](v1::JobSpec& s) { Scenario(s).mutable_terms()->set_effort(-1); }},
      {"spec.mrac.scenarios[0].terms.tracking",
       [](v1::JobSpec& s) { Scenario(s).mutable_terms()->set_tracking(kNan); }},
      {"spec.mrac.scenarios[0].requirements[0].bound",
       [](v1::JobSpec& s) {
         v1::Requirement& r = *Scenario(s).add_requirements();
         r.set_kind(v1::REQUIREMENT_KIND_OVERSHOOT);
         r.set_bound(kInfinity);
       }},
      {"spec.mrac.scenarios[0].requirements[0].kind",
       [](v1::JobSpec& s) { Scenario(s).add_requirements()->set_bound(1); }},
      {"spec.mrac.scenarios[0].requirements[0].weight",
       [](v1::JobSpec& s) {
         v1::Requirement& r = *Scenario(s).add_requirements();
         r.set_kind(v1::REQUIREMENT_KIND_PEAK_TORQUE);
         r.set_bound(1);
         r.set_soft(true);
         r.set_weight(-3);
       }},
      {"spec.mrac.variants[0].payload_kg",
       [](v1::JobSpec& s) { s.mutable_mrac()->add_variants()->set_payload_kg(-0.5); }},
      {"spec.mrac.variants[1].payload_kg",
       [](v1::JobSpec& s) {
         s.mutable_mrac()->add_variants();
         s.mutable_mrac()->add_variants()->set_payload_kg(51);
       }},
      {"spec.mrac.variants[0].friction_scale",
       [](v1::JobSpec& s) { s.mutable_mrac()->add_variants()->set_friction_scale(0); }},
      {"spec.mrac.variants[0].inertia_scale",
       [](v1::JobSpec& s) { s.mutable_mrac()->add_variants()->set_inertia_scale(-2); }},
      {"spec.mrac.variants",
       [](v1::JobSpec& s) {
         *s.mutable_mrac()->add_scenarios() = Scenario(s);
         for (int v = 0; v < 9; ++v) s.mutable_mrac()->add_variants();  // 2 x 9 = 18 runs
       }},
      {"spec.mrac.variants",
       [](v1::JobSpec& s) {
         for (int v = 0; v < 1000; ++v) s.mutable_mrac()->add_variants();
       }},
      {"spec.mrac.aggregation",
       [](v1::JobSpec& s) { s.mutable_mrac()->set_aggregation(static_cast<v1::Aggregation>(5)); }},
      {"spec.mrac.adaptation.sigma",
       [](v1::JobSpec& s) { s.mutable_mrac()->mutable_adaptation()->set_sigma(-1); }},
      {"spec.mrac.adaptation.boxes[0].gain",
       [](v1::JobSpec& s) { s.mutable_mrac()->mutable_adaptation()->add_boxes()->set_gain("Kx"); }},
      {"spec.ga.mutation.bounds",
       [](v1::JobSpec& s) {
         s.mutable_ga()->mutable_mutation()->set_bounds(static_cast<v1::BoundHandling>(9));
       }},
      {"spec.ga.islands", [](v1::JobSpec& s) { s.mutable_ga()->set_islands(65); }},
      {"spec.ga.population_size", [](v1::JobSpec& s) { s.mutable_ga()->set_population_size(1); }},
      {"spec.ga.population_size",
       [](v1::JobSpec& s) { s.mutable_ga()->set_population_size(10001); }},
      {"spec.ga",
       [](v1::JobSpec& s) {
         s.mutable_ga()->set_islands(64);
         s.mutable_ga()->set_population_size(2000);
       }},
      {"spec.ga.elite_count", [](v1::JobSpec& s) { s.mutable_ga()->set_elite_count(20); }},
      {"spec.ga.crossover_fraction",
       [](v1::JobSpec& s) { s.mutable_ga()->set_crossover_fraction(1.5); }},
      {"spec.ga.crossover_fraction",
       [](v1::JobSpec& s) { s.mutable_ga()->set_crossover_fraction(kNan); }},
      {"spec.ga.mutation.kind",
       [](v1::JobSpec& s) {
         s.mutable_ga()->mutable_mutation()->set_kind(static_cast<v1::MutationKind>(9));
       }},
      {"spec.ga.mutation.scale",
       [](v1::JobSpec& s) { s.mutable_ga()->mutable_mutation()->set_scale(-1); }},
      {"spec.ga.mutation.shrink",
       [](v1::JobSpec& s) { s.mutable_ga()->mutable_mutation()->set_shrink(2); }},
      {"spec.ga.migration.direction",
       [](v1::JobSpec& s) {
         s.mutable_ga()->mutable_migration()->set_direction(static_cast<v1::MigrationDirection>(7));
       }},
      {"spec.ga.migration.interval",
       [](v1::JobSpec& s) { s.mutable_ga()->mutable_migration()->set_interval(200000); }},
      {"spec.ga.migration.fraction",
       [](v1::JobSpec& s) { s.mutable_ga()->mutable_migration()->set_fraction(-0.1); }},
      {"spec.ga.migration.lag",
       [](v1::JobSpec& s) { s.mutable_ga()->mutable_migration()->set_lag(101); }},
      {"spec.ga.algorithms",
       [](v1::JobSpec& s) {
         s.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_CMAES);
         s.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_GA);
       }},
      {"spec.ga.algorithms[1]",
       [](v1::JobSpec& s) {
         s.mutable_ga()->set_islands(2);
         s.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_GA);
         s.mutable_ga()->add_algorithms(static_cast<v1::IslandAlgorithm>(9));
       }},
      {"spec.ga.cmaes.lambda",
       [](v1::JobSpec& s) { s.mutable_ga()->mutable_cmaes()->set_lambda(1); }},
      {"spec.ga.cmaes.bounds",
       [](v1::JobSpec& s) {
         s.mutable_ga()->mutable_cmaes()->set_bounds(v1::BOUND_HANDLING_RESAMPLE);
       }},
      {"spec.ga.cmaes.sigma0",
       [](v1::JobSpec& s) { s.mutable_ga()->mutable_cmaes()->set_sigma0(0); }},
      {"spec.ga.cmaes.population_growth",
       [](v1::JobSpec& s) { s.mutable_ga()->mutable_cmaes()->set_population_growth(0.5); }},
      {"spec.ga.cmaes",
       [](v1::JobSpec& s) {
         s.mutable_ga()->set_islands(1);
         s.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_CMAES);
         s.mutable_ga()->mutable_cmaes()->set_lambda(5000);
         s.mutable_ga()->mutable_cmaes()->set_max_restarts(9);
       }},
      {"spec.ga.polish.budget_fraction",
       [](v1::JobSpec& s) { s.mutable_ga()->mutable_polish()->set_budget_fraction(1.5); }},
      {"spec.ga.polish.initial_mesh",
       [](v1::JobSpec& s) { s.mutable_ga()->mutable_polish()->set_initial_mesh(2); }},
      {"spec.ga.polish.mesh_tolerance",
       [](v1::JobSpec& s) { s.mutable_ga()->mutable_polish()->set_mesh_tolerance(0.5); }},
      {"spec.stopping.stall_test",
       [](v1::JobSpec& s) { s.mutable_stopping()->set_stall_test(static_cast<v1::StallTest>(4)); }},
      {"spec.stopping.generations",
       [](v1::JobSpec& s) { s.mutable_stopping()->set_generations(100001); }},
      {"spec.stopping.stall_generations",
       [](v1::JobSpec& s) { s.mutable_stopping()->set_stall_generations(0); }},
      {"spec.stopping.function_tolerance",
       [](v1::JobSpec& s) { s.mutable_stopping()->set_function_tolerance(-1); }},
      {"spec.stopping.fitness_limit",
       [](v1::JobSpec& s) { s.mutable_stopping()->set_fitness_limit(kInfinity); }},
      {"spec.stopping.max_time_s",
       [](v1::JobSpec& s) { s.mutable_stopping()->set_max_time_s(-1); }},
      {"spec.stopping.max_evaluations",
       [](v1::JobSpec& s) { s.mutable_stopping()->set_max_evaluations(10000000001); }},
      {"spec.mrac.model", [](v1::JobSpec& s) { s.mutable_mrac()->set_model("puma999"); }},
      {"spec.mrac.parameterization",
       [](v1::JobSpec& s) {
         s.mutable_mrac()->set_parameterization(static_cast<v1::Parameterization>(5));
       }},
      {"spec.mrac.fitness_reference",
       [](v1::JobSpec& s) {
         s.mutable_mrac()->set_fitness_reference(static_cast<v1::FitnessReference>(5));
       }},
      {"spec.mrac.scenarios[0].name", [](v1::JobSpec& s) { Scenario(s).set_name("moonwalk"); }},
      {"spec.mrac.scenarios[0].weight", [](v1::JobSpec& s) { Scenario(s).set_weight(0); }},
      {"spec.mrac.scenarios[0].weight", [](v1::JobSpec& s) { Scenario(s).set_weight(kNan); }},
      {"spec.mrac.scenarios[0].dt_s", [](v1::JobSpec& s) { Scenario(s).set_dt_s(1e-9); }},
      {"spec.mrac.scenarios[0].dt_s", [](v1::JobSpec& s) { Scenario(s).set_dt_s(-1e-3); }},
      {"spec.mrac.scenarios[0].duration_s", [](v1::JobSpec& s) { Scenario(s).set_duration_s(-5); }},
      {"spec.mrac.scenarios[0].rtol", [](v1::JobSpec& s) { Scenario(s).set_rtol(0); }},
      {"spec.mrac.scenarios[0].rtol", [](v1::JobSpec& s) { Scenario(s).set_rtol(-1e-6); }},
      {"spec.mrac.scenarios[0].rtol", [](v1::JobSpec& s) { Scenario(s).set_rtol(1e-15); }},
      {"spec.mrac.scenarios[0].rtol", [](v1::JobSpec& s) { Scenario(s).set_rtol(kNan); }},
      {"spec.mrac.scenarios[0].atol", [](v1::JobSpec& s) { Scenario(s).set_atol(0); }},
      {"spec.mrac.scenarios[0].atol",
       [](v1::JobSpec& s) { Scenario(s).set_atol(std::numeric_limits<double>::infinity()); }},
      {"spec.mrac.scenarios[0].max_step_s", [](v1::JobSpec& s) { Scenario(s).set_max_step_s(6); }},
      {"spec.mrac.scenarios[0].max_step_s",
       [](v1::JobSpec& s) { Scenario(s).set_max_step_s(-1e-3); }},
      {"spec.mrac.scenarios[0].solver",
       [](v1::JobSpec& s) { Scenario(s).set_solver(static_cast<v1::Solver>(9)); }},
      {"spec.mrac.scenarios[0].duration_s",
       [](v1::JobSpec& s) { Scenario(s).set_duration_s(1e9); }},
      {"spec.mrac.scenarios[0].actuators",
       [](v1::JobSpec& s) { Scenario(s).set_actuators(static_cast<v1::ActuatorMode>(8)); }},
      {"spec.mrac.scenarios[0].tau_limit",
       [](v1::JobSpec& s) { Scenario(s).set_actuators(v1::ACTUATOR_MODE_PER_JOINT); }},
      {"spec.mrac.scenarios[0].samples",
       [](v1::JobSpec& s) {
         Scenario(s).set_name("custom");
         Scenario(s).add_samples()->set_t(0);
       }},
      {"spec.mrac.bounds[0].name",
       [](v1::JobSpec& s) {
         v1::GeneBound& b = *s.mutable_mrac()->add_bounds();
         b.set_name("Kq1");
         b.set_lo(1);
         b.set_hi(2);
       }},
      {"spec.mrac.bounds[0]",
       [](v1::JobSpec& s) {
         v1::GeneBound& b = *s.mutable_mrac()->add_bounds();
         b.set_name("Kp1");
         b.set_lo(2);
         b.set_hi(1);
       }},
      {"spec.mrac.bounds[0].lo",
       [](v1::JobSpec& s) {
         v1::GeneBound& b = *s.mutable_mrac()->add_bounds();
         b.set_name("alpha");
         b.set_lo(0);
         b.set_hi(1);
         b.set_log_scale(true);
       }},
      {"spec.benchmark.dimension",
       [](v1::JobSpec& s) { s.mutable_benchmark()->set_dimension(1001); }},
      {"spec.benchmark.function",
       [](v1::JobSpec& s) {
         s.mutable_benchmark()->set_function(static_cast<v1::BenchmarkFunction>(6));
       }},
      {"spec.benchmark",
       [](v1::JobSpec& s) {
         s.mutable_benchmark()->set_lo(1);
         s.mutable_benchmark()->set_hi(-1);
       }},
      // The coordinator holds no job yet.
      {"spec.seed_from.job_id", [](v1::JobSpec& s) { s.mutable_seed_from()->set_job_id(7); }},
      {"spec.seed_from.kind",
       [](v1::JobSpec& s) {
         s.mutable_seed_from()->set_job_id(7);
         s.mutable_seed_from()->set_kind(static_cast<v1::SeedKind>(9));
       }},
  };
}

using BadInputTest = ClusterTest;

TEST_F(BadInputTest, EachBadSpecIsRejectedNamingItsFieldAndLeavesNoTrace) {
  ASSERT_OK(StartCoordinator());
  CoordinatorClient client = Client();
  const std::vector<BadSpec> bad = BadSpecs();
  ASSERT_GE(bad.size(), 20u);
  for (const BadSpec& b : bad) {
    v1::JobSpec spec = MracJob(/*seed=*/1, /*generations=*/2, /*islands=*/1, /*population=*/10);
    b.spoil(spec);
    const absl::StatusOr<v1::Job> job = client.Submit(spec);
    ASSERT_FALSE(job.ok()) << b.field << ": accepted " << spec.ShortDebugString();
    EXPECT_EQ(job.status().code(), absl::StatusCode::kInvalidArgument) << job.status();
    EXPECT_TRUE(absl::StartsWith(job.status().message(), b.field + ":"))
        << "expected the message to name " << b.field << ": " << job.status();
  }

  // Still serving: a good job runs to its end.
  ASSERT_OK(StartWorker().status());
  ASSERT_OK_AND_ASSIGN(const v1::Job good, client.Submit(BenchmarkJob(1, 2, 1, 10)));
  ASSERT_OK_AND_ASSIGN(const v1::Job end, client.WaitForEnd(good.id(), kJobTimeout));
  EXPECT_EQ(end.state(), v1::JOB_STATE_SUCCEEDED) << end.reason();

  ASSERT_OK_AND_ASSIGN(const std::vector<v1::Job> jobs, client.ListAllJobs());
  EXPECT_EQ(jobs.size(), 1u);
  ASSERT_OK_AND_ASSIGN(const Database db, Database::OpenReadOnly(db_path()));
  EXPECT_EQ(*db.QueryInt("SELECT COUNT(*) FROM jobs"), 1);
  EXPECT_EQ(
      *db.QueryInt("SELECT COUNT(*) FROM job_events WHERE job_id <> " + std::to_string(good.id())),
      0);
}

TEST_F(BadInputTest, ASubmissionRetriedWithItsRequestIdIsStoredOnce) {
  ASSERT_OK(StartCoordinator());
  CoordinatorClient client = Client();
  const v1::JobSpec spec = BenchmarkJob(1, 2, 1, 10);
  ASSERT_OK_AND_ASSIGN(const v1::Job first, client.Submit(spec, "req-1"));
  ASSERT_OK_AND_ASSIGN(const v1::Job again, client.Submit(spec, "req-1"));
  EXPECT_EQ(again.id(), first.id());
  ASSERT_OK_AND_ASSIGN(const v1::Job other, client.Submit(spec, "req-2"));
  EXPECT_NE(other.id(), first.id());
  // The same id with another spec is a client's mistake, not a retry.
  const absl::StatusOr<v1::Job> clash = client.Submit(BenchmarkJob(2, 2, 1, 10), "req-1");
  EXPECT_EQ(clash.status().code(), absl::StatusCode::kAlreadyExists) << clash.status();
  EXPECT_NE(
      clash.status().message().find("request_id 'req-1' was used for job 1 with another spec"),
      std::string::npos)
      << clash.status();
  const absl::StatusOr<v1::Job> bad = client.Submit(spec, "tab\t");
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument) << bad.status();
  ASSERT_OK_AND_ASSIGN(const std::vector<v1::Job> jobs, client.ListAllJobs());
  EXPECT_EQ(jobs.size(), 2u);
}

TEST_F(BadInputTest, ACancelReasonThatIsNotShortPrintableTextIsRejected) {
  ASSERT_OK(StartCoordinator());
  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(BenchmarkJob(1, 2, 1, 10)));
  // (Invalid UTF-8 cannot be sent: proto3 strings are UTF-8, and the client refuses to encode it.)
  for (const std::string& reason :
       {std::string(1001, 'r'), std::string("line\nfake row"), std::string("bell\a")}) {
    const absl::StatusOr<v1::Job> cancelled = client.Cancel(job.id(), reason);
    ASSERT_FALSE(cancelled.ok());
    EXPECT_EQ(cancelled.status().code(), absl::StatusCode::kInvalidArgument) << cancelled.status();
    EXPECT_TRUE(absl::StartsWith(cancelled.status().message(), "reason: must be"))
        << cancelled.status();
  }
  ASSERT_OK_AND_ASSIGN(const v1::Job cancelled, client.Cancel(job.id(), "done with it, ünïcode"));
  ASSERT_OK_AND_ASSIGN(const v1::Job end, client.WaitForEnd(job.id(), kJobTimeout));
  EXPECT_EQ(end.state(), v1::JOB_STATE_CANCELLED);
  EXPECT_EQ(end.reason(), "done with it, ünïcode");
}

}  // namespace
}  // namespace pumatune::integration
