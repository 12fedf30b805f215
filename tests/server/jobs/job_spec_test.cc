// CompileJob on specs with their defaults filled in (problems::FillDefaults): for a broad set of
// specs, the filled spec compiles to the same job as the spec as given (every ga::Options field,
// the genes, the worker's problem bit for bit, a path job's path); the unfilled defaults are the
// GA library's Table 5 options and the path planner's; FillDefaults is idempotent and keeps every
// value given.
#include "server/jobs/spec/job_spec.h"

#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "server/path/point_planner.h"
#include "worker/path/shapes.h"
#include "worker/problems/problem_registry.h"
#include "worker/problems/spec_defaults.h"
#include "worker/robot/kinematics.h"
#include "worker/robot/puma560.h"

namespace pumatune::server {
namespace {

using problems::WithDefaults;

struct NamedSpec {
  std::string name;
  v1::JobSpec spec;
};

v1::WeightedScenario Scenario(const std::string& name) {
  v1::WeightedScenario s;
  s.set_name(name);
  return s;
}

// Table 5's GA written out, as the CLI's presets have it.
void TableFive(uint32_t islands, v1::GaOptions& ga) {
  ga.set_islands(islands);
  ga.set_population_size(70);
  ga.set_elite_count(10);
  ga.set_crossover_fraction(0.8);
  ga.mutable_mutation()->set_kind(v1::MUTATION_KIND_GAUSSIAN);
  ga.mutable_migration()->set_direction(v1::MIGRATION_DIRECTION_FORWARD);
  ga.mutable_migration()->set_interval(5);
  ga.mutable_migration()->set_fraction(0.2);
}

// The specs the tests compile: each problem kind with its defaults, the CLI's presets, and the
// search algorithms and options that have defaults of their own.
std::vector<NamedSpec> Specs() {
  std::vector<NamedSpec> specs;
  const auto add = [&](const std::string& name, v1::JobSpec spec) {
    specs.push_back({name, std::move(spec)});
  };
  {
    v1::JobSpec spec;
    spec.mutable_mrac();
    add("mrac, all defaults (4 islands of 70)", spec);
  }
  {
    // client/files/presets.cc "paper".
    v1::JobSpec spec;
    spec.set_name("paper");
    v1::MracTuning& mrac = *spec.mutable_mrac();
    mrac.set_model("puma560-akb");
    mrac.set_parameterization(v1::PARAMETERIZATION_DIAGONAL);
    mrac.set_fitness_reference(v1::FITNESS_REFERENCE_MODEL);
    v1::WeightedScenario& step = *mrac.add_scenarios();
    step.set_name("step");
    step.set_weight(1);
    step.set_actuators(v1::ACTUATOR_MODE_UNLIMITED);
    TableFive(1, *spec.mutable_ga());
    spec.mutable_stopping()->set_generations(20);
    spec.set_seed(1);
    add("paper preset", spec);
  }
  {
    // client/files/presets.cc "default", with a few of its gene bounds.
    v1::JobSpec spec;
    spec.set_name("default");
    v1::MracTuning& mrac = *spec.mutable_mrac();
    for (const char* name : {"step", "sinusoid", "disturbance"}) {
      v1::WeightedScenario& s = *mrac.add_scenarios() = Scenario(name);
      s.set_weight(1);
      s.set_actuators(v1::ACTUATOR_MODE_TABLE4);
      s.mutable_terms()->set_tracking(1);
      s.mutable_terms()->set_effort(0.01);
      v1::Requirement& peak = *s.add_requirements();
      peak.set_kind(v1::REQUIREMENT_KIND_PEAK_TORQUE);
      peak.set_bound(0.95);
    }
    mrac.add_variants()->set_payload_kg(0);
    v1::PlantVariant& payload = *mrac.add_variants();
    payload.set_payload_kg(2.5);
    payload.mutable_payload_offset_m()->set_z(0.05);
    mrac.set_aggregation(v1::AGGREGATION_WORST);
    v1::GeneBound& kp = *mrac.add_bounds();
    kp.set_name("Kp1");
    kp.set_lo(0);
    kp.set_hi(200);
    v1::GeneBound& alpha = *mrac.add_bounds();
    alpha.set_name("alpha");
    alpha.set_lo(1e-2);
    alpha.set_hi(1e5);
    alpha.set_log_scale(true);
    mrac.mutable_adaptation()->set_project(true);
    mrac.mutable_adaptation()->set_freeze_on_saturation(true);
    mrac.mutable_adaptation()->set_sigma(0.1);
    TableFive(3, *spec.mutable_ga());
    spec.mutable_ga()->set_population_size(40);
    spec.mutable_ga()->mutable_mutation()->set_bounds(v1::BOUND_HANDLING_REFLECT);
    spec.mutable_stopping()->set_generations(50);
    spec.set_seed(1);
    add("default preset", spec);
  }
  {
    v1::JobSpec spec;
    v1::MracTuning& mrac = *spec.mutable_mrac();
    mrac.set_parameterization(v1::PARAMETERIZATION_FULL);
    mrac.set_fitness_reference(v1::FITNESS_REFERENCE_DESIRED);
    v1::WeightedScenario& s = *mrac.add_scenarios() = Scenario("sinusoid");
    s.set_duration_s(2);
    s.set_dt_s(2e-3);
    s.set_solver(v1::SOLVER_RK4);
    *mrac.add_scenarios() = Scenario("disturbance");
    spec.mutable_ga()->set_population_size(6);  // elites: 5, below the population
    spec.mutable_ga()->mutable_mutation()->set_kind(v1::MUTATION_KIND_ADAPTIVE_FEASIBLE);
    spec.mutable_stopping()->set_stall_test(v1::STALL_TEST_RELATIVE);
    spec.mutable_stopping()->set_fitness_limit(1e-3);
    spec.mutable_stopping()->set_max_time_s(60);
    spec.mutable_stopping()->set_max_evaluations(500);
    spec.set_seed(7);
    add("mrac full, rk4, small population, adaptive feasible", spec);
  }
  {
    v1::JobSpec spec;
    spec.mutable_mrac()->add_scenarios()->set_name("step");
    spec.mutable_ga()->set_islands(2);
    spec.mutable_ga()->set_population_size(12);
    spec.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_NSGA2);
    spec.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_NSGA2);
    spec.mutable_ga()->add_objectives("J");
    spec.mutable_ga()->add_objectives("step[0].max_tau1");
    spec.mutable_ga()->set_verify(v1::VERIFY_POLICY_NONE);
    add("mrac nsga2", spec);
  }
  {
    v1::JobSpec spec;
    spec.mutable_benchmark();
    add("benchmark, all defaults", spec);
  }
  {
    v1::JobSpec spec;
    spec.mutable_benchmark()->set_function(v1::BENCHMARK_FUNCTION_SPHERE);
    spec.mutable_benchmark()->set_dimension(3);
    spec.mutable_benchmark()->set_lo(-1);
    spec.mutable_benchmark()->set_hi(2);
    spec.mutable_ga()->mutable_polish()->set_budget_fraction(0.2);
    spec.mutable_ga()->mutable_polish()->set_combined_search(true);
    spec.mutable_ga()->set_verify(v1::VERIFY_POLICY_ALL);
    add("sphere with polish", spec);
  }
  {
    v1::JobSpec spec;
    spec.mutable_benchmark()->set_function(v1::BENCHMARK_FUNCTION_ZDT1);
    spec.mutable_benchmark()->set_dimension(5);
    spec.mutable_ga()->set_islands(2);
    spec.mutable_ga()->set_population_size(20);
    spec.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_NSGA2);
    spec.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_NSGA2);
    spec.mutable_ga()->add_objectives("f1");
    spec.mutable_ga()->add_objectives("f2");
    spec.mutable_ga()->mutable_nsga2()->set_eta_m(30);
    add("zdt1 nsga2", spec);
  }
  {
    v1::JobSpec spec;
    spec.mutable_benchmark()->set_dimension(8);
    spec.mutable_ga()->set_islands(3);
    spec.mutable_ga()->set_population_size(16);
    spec.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_GA);
    spec.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_CMAES);
    spec.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_UNSPECIFIED);
    spec.mutable_ga()->mutable_cmaes()->set_max_restarts(2);
    spec.mutable_ga()->mutable_cmaes()->set_bounds(v1::BOUND_HANDLING_CLIP);
    spec.mutable_ga()->mutable_migration()->set_direction(v1::MIGRATION_DIRECTION_BOTH);
    add("rastrigin with a cma-es island", spec);
  }
  {
    v1::JobSpec spec;
    spec.mutable_path();
    add("path, all defaults (1 island of 40)", spec);
  }
  {
    v1::JobSpec spec;
    v1::PathPlanning& path = *spec.mutable_path();
    path.set_shape(v1::PATH_SHAPE_FIGURE8);
    path.set_points(60);
    path.set_size_m(0.05);
    path.set_mode(v1::TRACKING_MODE_SMOOTH);
    path.set_lambda(0);
    for (int i = 0; i < robot::kDof; ++i) path.add_step_bound(0.04);
    path.set_actuators(v1::ACTUATOR_MODE_TABLE4);
    spec.mutable_ga()->set_islands(2);
    spec.mutable_stopping()->set_generations(10);
    add("path figure8, smooth", spec);
  }
  {
    v1::JobSpec spec;
    v1::PathPlanning& path = *spec.mutable_path();
    const robot::Model model = *robot::MakeModel(robot::kPuma560Akb);
    const robot::Vector3 p0 = robot::FlangePose(model, *path::DefaultStart(robot::kPuma560Akb)).p;
    for (const robot::Vector3& p : path::BuiltinPath(path::Shape::kLine, p0, 0.02, 3)) {
      v1::Point3& w = *path.add_waypoints();
      w.set_x(p.x());
      w.set_y(p.y());
      w.set_z(p.z());
    }
    path.set_tolerance_m(2e-3);
    add("path of given waypoints", spec);
  }
  return specs;
}

void ExpectSameOptions(const ga::Options& a, const ga::Options& b, int n_diagnostics) {
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.islands, b.islands);
  EXPECT_EQ(a.population_size, b.population_size);
  EXPECT_EQ(a.elite_count, b.elite_count);
  EXPECT_EQ(a.crossover_fraction, b.crossover_fraction);
  EXPECT_EQ(a.mutation.kind, b.mutation.kind);
  EXPECT_EQ(a.mutation.scale, b.mutation.scale);
  EXPECT_EQ(a.mutation.shrink, b.mutation.shrink);
  EXPECT_EQ(a.mutation.bounds, b.mutation.bounds);
  EXPECT_EQ(a.migration.direction, b.migration.direction);
  EXPECT_EQ(a.migration.interval, b.migration.interval);
  EXPECT_EQ(a.migration.fraction, b.migration.fraction);
  EXPECT_EQ(a.stopping.generations, b.stopping.generations);
  EXPECT_EQ(a.stopping.stall_generations, b.stopping.stall_generations);
  EXPECT_EQ(a.stopping.function_tolerance, b.stopping.function_tolerance);
  EXPECT_EQ(a.stopping.stall_test, b.stopping.stall_test);
  EXPECT_EQ(a.stopping.fitness_limit, b.stopping.fitness_limit);
  EXPECT_EQ(a.stopping.max_time, b.stopping.max_time);
  EXPECT_EQ(a.stopping.max_evaluations, b.stopping.max_evaluations);
  EXPECT_EQ(a.algorithms, b.algorithms);
  EXPECT_EQ(a.cmaes.lambda, b.cmaes.lambda);
  EXPECT_EQ(a.cmaes.sigma0, b.cmaes.sigma0);
  EXPECT_EQ(a.cmaes.max_restarts, b.cmaes.max_restarts);
  EXPECT_EQ(a.cmaes.population_growth, b.cmaes.population_growth);
  EXPECT_EQ(a.cmaes.tol_fun, b.cmaes.tol_fun);
  EXPECT_EQ(a.cmaes.tol_x, b.cmaes.tol_x);
  EXPECT_EQ(a.cmaes.repair, b.cmaes.repair);
  EXPECT_EQ(a.multi_objective.count, b.multi_objective.count);
  EXPECT_EQ(a.multi_objective.nsga2.eta_c, b.multi_objective.nsga2.eta_c);
  EXPECT_EQ(a.multi_objective.nsga2.eta_m, b.multi_objective.nsga2.eta_m);
  EXPECT_EQ(a.multi_objective.nsga2.crossover_probability,
            b.multi_objective.nsga2.crossover_probability);
  EXPECT_EQ(a.multi_objective.nsga2.mutation_probability,
            b.multi_objective.nsga2.mutation_probability);
  EXPECT_EQ(static_cast<bool>(a.multi_objective.objectives),
            static_cast<bool>(b.multi_objective.objectives));
  if (a.multi_objective.objectives && b.multi_objective.objectives) {
    std::vector<double> diagnostics(n_diagnostics);
    for (int i = 0; i < n_diagnostics; ++i) diagnostics[i] = 0.5 + 0.25 * i;
    std::vector<double> fa(a.multi_objective.count), fb(b.multi_objective.count);
    double va = -1, vb = -2;
    a.multi_objective.objectives(diagnostics, absl::MakeSpan(fa), va);
    b.multi_objective.objectives(diagnostics, absl::MakeSpan(fb), vb);
    EXPECT_EQ(fa, fb);
    EXPECT_EQ(va, vb);
  }
  EXPECT_EQ(a.polish.budget_fraction, b.polish.budget_fraction);
  EXPECT_EQ(a.polish.initial_mesh, b.polish.initial_mesh);
  EXPECT_EQ(a.polish.mesh_tolerance, b.polish.mesh_tolerance);
  EXPECT_EQ(a.polish.combined_search, b.polish.combined_search);
  EXPECT_EQ(a.verify, b.verify);
  EXPECT_EQ(a.initial_population, b.initial_population);
}

void ExpectSamePath(const CompiledPath& a, const CompiledPath& b) {
  EXPECT_EQ(a.model.name(), b.model.name());
  EXPECT_EQ(a.start, b.start);
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.point.target, b.point.target);
  EXPECT_EQ(a.point.previous, b.point.previous);
  EXPECT_EQ(a.point.tolerance, b.point.tolerance);
  EXPECT_EQ(a.point.lambda, b.point.lambda);
  EXPECT_EQ(a.point.step_bound, b.point.step_bound);
  EXPECT_EQ(a.point.segment_time, b.point.segment_time);
  EXPECT_EQ(a.tracking.mode, b.tracking.mode);
  EXPECT_EQ(a.tracking.hold, b.tracking.hold);
  EXPECT_EQ(a.tracking.segment_time, b.tracking.segment_time);
  EXPECT_EQ(a.tracking.dt, b.tracking.dt);
  EXPECT_EQ(a.tracking.sample_interval, b.tracking.sample_interval);
  EXPECT_EQ(a.tracking.actuators.mode, b.tracking.actuators.mode);
  EXPECT_EQ(a.tracking.actuators.tau_limit, b.tracking.actuators.tau_limit);
  EXPECT_EQ(a.tracking.solver.kind, b.tracking.solver.kind);
  EXPECT_EQ(a.tracking.solver.rtol, b.tracking.solver.rtol);
  EXPECT_EQ(a.tracking.solver.atol, b.tracking.solver.atol);
  EXPECT_EQ(a.tracking.solver.max_step, b.tracking.solver.max_step);
  EXPECT_EQ(a.parameterization, b.parameterization);
  EXPECT_EQ(a.gains, b.gains);
}

void ExpectSameGenes(const ga::Problem& a, const ga::Problem& b) {
  ASSERT_EQ(a.n_genes(), b.n_genes());
  for (int g = 0; g < a.n_genes(); ++g) {
    EXPECT_EQ(a.genes()[g].name, b.genes()[g].name);
    EXPECT_EQ(a.genes()[g].lo, b.genes()[g].lo);
    EXPECT_EQ(a.genes()[g].hi, b.genes()[g].hi);
    EXPECT_EQ(a.genes()[g].log_scale, b.genes()[g].log_scale);
  }
}

// The middle of every gene's box, in problem units.
std::vector<double> MiddleGenome(const ga::Problem& problem) {
  std::vector<double> genome;
  for (int g = 0; g < problem.n_genes(); ++g) {
    const ga::Gene& gene = problem.genes()[g];
    genome.push_back(
        problem.Decode(g, 0.5 * (problem.Encode(g, gene.lo) + problem.Encode(g, gene.hi))));
  }
  return genome;
}

TEST(CompileJob, AFilledSpecCompilesToTheSameJob) {
  for (const NamedSpec& named : Specs()) {
    SCOPED_TRACE(named.name);
    const absl::StatusOr<CompiledJob> given = CompileJob(named.spec);
    const absl::StatusOr<CompiledJob> filled = CompileJob(WithDefaults(named.spec));
    ASSERT_TRUE(given.ok()) << given.status();
    ASSERT_TRUE(filled.ok()) << filled.status();
    ExpectSameGenes(given->problem, filled->problem);
    const int diagnostics =
        given->path ? 0 : problems::DiagnosticsSize(given->worker_problem).value_or(-1);
    ExpectSameOptions(given->options, filled->options, diagnostics);
    EXPECT_EQ(given->worker_problem.SerializeAsString(),
              filled->worker_problem.SerializeAsString());
    ASSERT_EQ(given->path.has_value(), filled->path.has_value());
    if (given->path) ExpectSamePath(*given->path, *filled->path);
  }
}

TEST(CompileJob, ThePolishOptionsReachTheEngine) {
  v1::JobSpec spec;
  spec.mutable_benchmark();
  v1::PolishOptions& polish = *spec.mutable_ga()->mutable_polish();
  polish.set_budget_fraction(0.2);
  polish.set_initial_mesh(0.15);
  polish.set_mesh_tolerance(1e-5);
  polish.set_combined_search(true);
  const absl::StatusOr<CompiledJob> compiled = CompileJob(spec);
  ASSERT_TRUE(compiled.ok()) << compiled.status();
  EXPECT_EQ(compiled->options.polish.budget_fraction, 0.2);
  EXPECT_EQ(compiled->options.polish.initial_mesh, 0.15);
  EXPECT_EQ(compiled->options.polish.mesh_tolerance, 1e-5);
  EXPECT_TRUE(compiled->options.polish.combined_search);
}

// What the workers evaluate: the problem as the spec gave it (a worker fills in its own defaults)
// and as compiled score a genome bit for bit alike.
TEST(CompileJob, TheWorkersProblemEvaluatesAsTheSpecAsGiven) {
  for (const NamedSpec& named : Specs()) {
    if (named.spec.has_path()) continue;
    SCOPED_TRACE(named.name);
    const absl::StatusOr<CompiledJob> compiled = CompileJob(named.spec);
    ASSERT_TRUE(compiled.ok()) << compiled.status();
    v1::ProblemSpec as_given;
    if (named.spec.has_mrac()) {
      *as_given.mutable_mrac() = named.spec.mrac();
      as_given.mutable_mrac()->clear_bounds();
    } else {
      *as_given.mutable_benchmark() = named.spec.benchmark();
    }
    const auto a = problems::BuildProblem(as_given);
    const auto b = problems::BuildProblem(compiled->worker_problem);
    ASSERT_TRUE(a.ok()) << a.status();
    ASSERT_TRUE(b.ok()) << b.status();
    ASSERT_EQ((*a)->diagnostics_size(), (*b)->diagnostics_size());
    const std::vector<double> genome = MiddleGenome(compiled->problem);
    const auto ea = (*a)->Evaluate(genome);
    const auto eb = (*b)->Evaluate(genome);
    ASSERT_TRUE(ea.ok()) << ea.status();
    ASSERT_TRUE(eb.ok()) << eb.status();
    EXPECT_EQ(ea->fitness, eb->fitness);
    EXPECT_EQ(ea->diagnostics, eb->diagnostics);
  }
}

// The spec's defaults are the GA library's (paper Table 5) and the path planner's.
TEST(CompileJob, DefaultsAreTheLibrariesDefaults) {
  v1::JobSpec mrac;
  mrac.mutable_mrac();
  const absl::StatusOr<CompiledJob> tuning = CompileJob(mrac);
  ASSERT_TRUE(tuning.ok()) << tuning.status();
  ExpectSameOptions(tuning->options, ga::Options(), 0);

  v1::JobSpec path;
  path.mutable_path();
  const absl::StatusOr<CompiledJob> planning = CompileJob(path);
  ASSERT_TRUE(planning.ok()) << planning.status();
  ExpectSameOptions(planning->options, planner::DefaultPointOptions(), 0);
  const path::PointProblem point;
  EXPECT_EQ(planning->path->point.tolerance, point.tolerance);
  EXPECT_EQ(planning->path->point.lambda, point.lambda);
  EXPECT_EQ(planning->path->point.step_bound, point.step_bound);
  EXPECT_EQ(planning->path->point.segment_time, point.segment_time);
  const path::TrackingOptions tracking;
  EXPECT_EQ(planning->path->tracking.mode, tracking.mode);
  EXPECT_EQ(planning->path->tracking.hold, tracking.hold);
  EXPECT_EQ(planning->path->tracking.dt, tracking.dt);
  EXPECT_EQ(planning->path->path.size(), problems::defaults::kPathPoints + 1);
}

TEST(CompileJob, CmaesBoundsChooseTheRepair) {
  v1::JobSpec spec;
  spec.mutable_benchmark()->set_dimension(4);
  spec.mutable_ga()->set_islands(1);
  spec.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_CMAES);
  const std::pair<v1::BoundHandling, ga::cmaes::Repair> cases[] = {
      {v1::BOUND_HANDLING_UNSPECIFIED, ga::cmaes::Repair::kReflect},
      {v1::BOUND_HANDLING_REFLECT, ga::cmaes::Repair::kReflect},
      {v1::BOUND_HANDLING_CLIP, ga::cmaes::Repair::kClip},
  };
  for (const auto& [bounds, repair] : cases) {
    spec.mutable_ga()->mutable_cmaes()->set_bounds(bounds);
    const absl::StatusOr<CompiledJob> job = CompileJob(spec);
    ASSERT_TRUE(job.ok()) << job.status();
    EXPECT_EQ(job->options.cmaes.repair, repair) << v1::BoundHandling_Name(bounds);
  }
  spec.mutable_ga()->mutable_cmaes()->set_bounds(v1::BOUND_HANDLING_RESAMPLE);
  const absl::StatusOr<CompiledJob> resample = CompileJob(spec);
  EXPECT_EQ(resample.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(resample.status().message().find("ga.cmaes.bounds"), std::string::npos)
      << resample.status();
}

TEST(FillDefaults, IsIdempotentAndKeepsEveryValueGiven) {
  for (const NamedSpec& named : Specs()) {
    SCOPED_TRACE(named.name);
    const v1::JobSpec filled = WithDefaults(named.spec);
    EXPECT_EQ(WithDefaults(filled).SerializeAsString(), filled.SerializeAsString());
    // PARTIAL: every field set in the spec as given has the same value in the filled one. An
    // island algorithm UNSPECIFIED is one left to the default, as a 0 field is.
    v1::JobSpec given = named.spec;
    for (int k = 0; k < given.ga().algorithms_size(); ++k) {
      if (given.ga().algorithms(k) == v1::ISLAND_ALGORITHM_UNSPECIFIED) {
        given.mutable_ga()->set_algorithms(k, v1::ISLAND_ALGORITHM_GA);
      }
    }
    google::protobuf::util::MessageDifferencer differencer;
    differencer.set_scope(google::protobuf::util::MessageDifferencer::PARTIAL);
    std::string differences;
    differencer.ReportDifferencesToString(&differences);
    EXPECT_TRUE(differencer.Compare(given, filled)) << differences;
  }
}

TEST(FillDefaults, FillsWhatTheClientShows) {
  v1::JobSpec spec;
  spec.mutable_mrac();
  problems::FillDefaults(spec);
  EXPECT_EQ(spec.mrac().model(), "puma560-akb");
  ASSERT_EQ(spec.mrac().scenarios_size(), 1);
  EXPECT_EQ(spec.mrac().scenarios(0).name(), "step");
  EXPECT_EQ(spec.mrac().scenarios(0).weight(), 1);
  EXPECT_EQ(spec.mrac().scenarios(0).duration_s(), 5);
  EXPECT_EQ(spec.mrac().scenarios(0).dt_s(), 1e-3);
  EXPECT_EQ(spec.ga().islands(), 4u);
  EXPECT_EQ(spec.ga().population_size(), 70u);
  EXPECT_EQ(spec.ga().elite_count(), 10u);
  EXPECT_EQ(spec.ga().crossover_fraction(), 0.8);
  EXPECT_EQ(spec.ga().migration().fraction(), 0.2);
  EXPECT_EQ(spec.ga().migration().interval(), 5u);
  EXPECT_EQ(spec.stopping().generations(), 20u);
  EXPECT_EQ(spec.stopping().stall_generations(), 50u);
  EXPECT_EQ(spec.stopping().function_tolerance(), 1e-6);
  EXPECT_FALSE(spec.ga().has_cmaes());  // no CMA-ES island
  EXPECT_FALSE(spec.ga().has_nsga2());

  spec.Clear();
  spec.mutable_path();
  problems::FillDefaults(spec);
  EXPECT_EQ(spec.ga().islands(), 1u);
  EXPECT_EQ(spec.ga().population_size(), 40u);
  EXPECT_EQ(spec.ga().mutation().scale(), 0.1);
  EXPECT_EQ(spec.stopping().generations(), 30u);
  EXPECT_EQ(spec.path().points(), 148u);
  EXPECT_EQ(spec.path().size_m(), 0.1);
  EXPECT_EQ(spec.path().tolerance_m(), 1e-3);
  EXPECT_EQ(spec.path().model(), "puma560-akb");
  EXPECT_TRUE(spec.path().start().empty());  // the model's, derived

  spec.Clear();
  spec.mutable_benchmark()->set_function(v1::BENCHMARK_FUNCTION_ZDT1);
  spec.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_NSGA2);
  problems::FillDefaults(spec);
  EXPECT_EQ(spec.benchmark().dimension(), 10u);
  EXPECT_EQ(spec.benchmark().lo(), 0);
  EXPECT_EQ(spec.benchmark().hi(), 1);
  EXPECT_EQ(spec.ga().nsga2().eta_c(), 15);
  EXPECT_EQ(spec.ga().nsga2().eta_m(), 20);
  EXPECT_EQ(spec.ga().nsga2().crossover_probability(), 0.9);
  EXPECT_EQ(spec.ga().nsga2().mutation_probability(), 0);  // 1 / n, derived

  spec.Clear();
  spec.mutable_benchmark();
  spec.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_CMAES);
  problems::FillDefaults(spec);
  EXPECT_EQ(spec.benchmark().lo(), -5.12);
  EXPECT_EQ(spec.benchmark().hi(), 5.12);
  EXPECT_EQ(spec.ga().cmaes().sigma0(), 0.5);
  EXPECT_EQ(spec.ga().cmaes().lambda(), 0u);  // 4 + floor(3 ln n), derived
  EXPECT_EQ(spec.ga().cmaes().bounds(), v1::BOUND_HANDLING_REFLECT);

  spec.Clear();  // no problem: nothing to fill
  problems::FillDefaults(spec);
  EXPECT_EQ(spec.ByteSizeLong(), 0u);
}

// A path of given waypoints records their count whatever `points` said (job.proto).
TEST(FillDefaults, PointsOfGivenWaypointsAreTheirCount) {
  v1::JobSpec spec;
  spec.mutable_path()->set_points(7);
  spec.mutable_path()->add_waypoints();
  spec.mutable_path()->add_waypoints();
  problems::FillDefaults(spec);
  EXPECT_EQ(spec.path().points(), 2u);
  EXPECT_EQ(spec.path().shape(), v1::PATH_SHAPE_UNSPECIFIED);  // ignored with waypoints
  EXPECT_EQ(spec.path().size_m(), 0);
}

}  // namespace
}  // namespace pumatune::server
