#include "server/jobs/spec/job_spec.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "server/jobs/spec/objectives_spec.h"
#include "server/jobs/spec/printable_text.h"
#include "server/jobs/spec/search_spec.h"
#include "server/jobs/spec/spec_errors.h"
#include "worker/control/gains.h"
#include "worker/path/point_fitness.h"
#include "worker/problems/problem_registry.h"
#include "worker/problems/spec_defaults.h"
#include "worker/problems/tuning_from_proto.h"
#include "worker/sim/simulator.h"
#include "worker/sim/tuning.h"

namespace pumatune::server {
namespace {

// The counts of an MRAC tuning spec's lists, before anything is built from it.
absl::Status CheckMracSizes(const v1::MracTuning& mrac) {
  if (mrac.scenarios_size() > kMaxScenarios) {
    return Invalid("mrac.scenarios",
                   absl::StrFormat("at most %d, got %d", kMaxScenarios, mrac.scenarios_size()));
  }
  if (mrac.bounds_size() > kMaxGeneBounds) {
    return Invalid("mrac.bounds",
                   absl::StrFormat("at most %d, got %d", kMaxGeneBounds, mrac.bounds_size()));
  }
  if (mrac.variants_size() > sim::kMaxRuns) {
    return Invalid("mrac.variants",
                   absl::StrFormat("at most %d, got %d", sim::kMaxRuns, mrac.variants_size()));
  }
  if (mrac.adaptation().boxes_size() > control::kGainCount) {
    return Invalid(
        "mrac.adaptation.boxes",
        absl::StrFormat("at most %d, got %d", control::kGainCount, mrac.adaptation().boxes_size()));
  }
  for (int k = 0; k < mrac.scenarios_size(); ++k) {
    const v1::WeightedScenario& ws = mrac.scenarios(k);
    if (ws.requirements_size() > kMaxRequirements) {
      return Invalid(
          absl::StrCat("mrac.scenarios[", k, "].requirements"),
          absl::StrFormat("at most %d, got %d", kMaxRequirements, ws.requirements_size()));
    }
    if (ws.samples_size() > kMaxTrajectorySamples) {
      return Invalid(
          absl::StrCat("mrac.scenarios[", k, "].samples"),
          absl::StrFormat("at most %d, got %d", kMaxTrajectorySamples, ws.samples_size()));
    }
  }
  return absl::OkStatus();
}

// The work of one evaluation, once every scenario's fields are known to be in range, in RK4
// steps (4 evaluations of the dynamics): duration_s / dt_s for RK4; for dopri5 its step budget
// (sim::kMaxStepsPerSecond per simulated second, 6 evaluations each) plus its samples, one every
// dt_s, counted as a step each; times the plant variants.
absl::Status CheckMracSteps(const v1::MracTuning& mrac) {
  constexpr double kDopri5StepsPerRk4Step = 6.0 / 4.0;
  double steps = 0;
  for (const v1::WeightedScenario& ws : mrac.scenarios()) {
    const double duration = ws.duration_s();
    const double samples = duration / ws.dt_s();
    steps += ws.solver() == v1::SOLVER_RK4
                 ? samples
                 : samples + kDopri5StepsPerRk4Step * sim::kMaxStepsPerSecond * duration;
  }
  steps *= std::max(1, mrac.variants_size());
  if (steps > kMaxStepsPerEvaluation) {
    return Invalid("mrac.scenarios",
                   absl::StrFormat("one evaluation may cost at most %g RK4 steps (RK4: duration_s "
                                   "/ dt_s; dopri5: as many samples plus its step budget, %g RK4 "
                                   "steps per simulated second), summed over the scenarios and "
                                   "variants, got %g",
                                   kMaxStepsPerEvaluation,
                                   kDopri5StepsPerRk4Step * sim::kMaxStepsPerSecond, steps));
  }
  return absl::OkStatus();
}

// The default genes of the parameterization with the spec's overrides.
absl::StatusOr<std::vector<ga::Gene>> MracGenes(const v1::MracTuning& mrac) {
  absl::StatusOr<control::Parameterization> parameterization =
      problems::ParameterizationFromProto(mrac.parameterization());
  if (!parameterization.ok()) {
    return Invalid("mrac.parameterization", parameterization.status().message());
  }
  const control::Parameterization p = *parameterization;
  std::vector<ga::Gene> genes;
  std::map<std::string, size_t> index;
  for (const control::Gene& g : control::DefaultGenes(p)) {
    index[g.name] = genes.size();
    genes.push_back({g.name, g.lo, g.hi, g.log_scale});
  }
  for (int i = 0; i < mrac.bounds_size(); ++i) {
    const v1::GeneBound& b = mrac.bounds(i);
    const std::string field = absl::StrCat("mrac.bounds[", i, "]");
    auto it = index.find(b.name());
    if (it == index.end()) {
      return Invalid(absl::StrCat(field, ".name"),
                     absl::StrCat("unknown gene '", b.name(), "' for this parameterization"));
    }
    if (!std::isfinite(b.lo()) || !std::isfinite(b.hi()) || b.lo() > b.hi()) {
      return Invalid(field, absl::StrFormat("needs finite lo <= hi, got [%g, %g]", b.lo(), b.hi()));
    }
    if (b.log_scale() && !(b.lo() > 0)) {
      return Invalid(absl::StrCat(field, ".lo"),
                     absl::StrFormat("must be > 0 for a log-scale gene, got %g", b.lo()));
    }
    genes[it->second] = {b.name(), b.lo(), b.hi(), b.log_scale()};
  }
  return genes;
}

absl::StatusOr<std::vector<ga::Gene>> BenchmarkGenes(const v1::BenchmarkProblem& benchmark) {
  const int n = static_cast<int>(benchmark.dimension());
  if (n > kMaxBenchmarkDimension) {
    return Invalid("benchmark.dimension",
                   absl::StrFormat("must be at most %d, got %d", kMaxBenchmarkDimension, n));
  }
  const bool zdt1 = benchmark.function() == v1::BENCHMARK_FUNCTION_ZDT1;
  const double lo = benchmark.lo(), hi = benchmark.hi();
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi) {
    return Invalid("benchmark", absl::StrFormat("needs finite lo <= hi, got [%g, %g]", lo, hi));
  }
  if (zdt1 && (lo < 0 || hi > 1)) {
    return Invalid("benchmark",
                   absl::StrFormat("ZDT1 is defined on [0, 1]; lo and hi must lie within it, got "
                                   "[%g, %g]",
                                   lo, hi));
  }
  std::vector<ga::Gene> genes;
  for (int i = 0; i < n; ++i) genes.push_back({absl::StrCat("x", i + 1), lo, hi, false});
  return genes;
}

// θ1..θ6 within the model's joint limits, rad: a path point's genes before its step bounds.
std::vector<ga::Gene> JointGenes(const robot::Model& model) {
  std::vector<ga::Gene> genes;
  for (int i = 0; i < robot::kDof; ++i) {
    genes.push_back({absl::StrCat("theta", i + 1), model.q_min()[i], model.q_max()[i], false});
  }
  return genes;
}

absl::Status MutationFromProto(const v1::GaOptions& ga, ga::Options& o) {
  switch (ga.mutation().kind()) {
    case v1::MUTATION_KIND_UNSPECIFIED:
    case v1::MUTATION_KIND_GAUSSIAN:
      o.mutation.kind = ga::MutationKind::kGaussian;
      break;
    case v1::MUTATION_KIND_ADAPTIVE_FEASIBLE:
      o.mutation.kind = ga::MutationKind::kAdaptiveFeasible;
      break;
    default:
      return Invalid("ga.mutation.kind", absl::StrCat("unknown value ", ga.mutation().kind()));
  }
  switch (ga.mutation().bounds()) {
    case v1::BOUND_HANDLING_UNSPECIFIED:
    case v1::BOUND_HANDLING_CLIP:
      o.mutation.bounds = ga::BoundHandling::kClip;
      break;
    case v1::BOUND_HANDLING_REFLECT:
      o.mutation.bounds = ga::BoundHandling::kReflect;
      break;
    case v1::BOUND_HANDLING_RESAMPLE:
      o.mutation.bounds = ga::BoundHandling::kResample;
      break;
    default:
      return Invalid("ga.mutation.bounds", absl::StrCat("unknown value ", ga.mutation().bounds()));
  }
  if (o.mutation.kind == ga::MutationKind::kAdaptiveFeasible &&
      o.mutation.bounds != ga::BoundHandling::kClip) {
    return Invalid("ga.mutation.bounds",
                   absl::StrCat("must be BOUND_HANDLING_CLIP or unset with "
                                "MUTATION_KIND_ADAPTIVE_FEASIBLE, which never leaves the bounds, "
                                "got ",
                                v1::BoundHandling_Name(ga.mutation().bounds())));
  }
  if (absl::Status s = CheckRange("ga.mutation.scale", ga.mutation().scale(), 0, 1e3); !s.ok()) {
    return s;
  }
  o.mutation.scale = ga.mutation().scale();
  if (absl::Status s = CheckRange("ga.mutation.shrink", ga.mutation().shrink(), 0, 1); !s.ok()) {
    return s;
  }
  o.mutation.shrink = ga.mutation().shrink();
  return absl::OkStatus();
}

absl::Status MigrationFromProto(const v1::GaOptions& ga, ga::Options& o) {
  switch (ga.migration().direction()) {
    case v1::MIGRATION_DIRECTION_UNSPECIFIED:
    case v1::MIGRATION_DIRECTION_FORWARD:
      o.migration.direction = ga::MigrationDirection::kForward;
      break;
    case v1::MIGRATION_DIRECTION_BOTH:
      o.migration.direction = ga::MigrationDirection::kBoth;
      break;
    default:
      return Invalid("ga.migration.direction",
                     absl::StrCat("unknown value ", ga.migration().direction()));
  }
  if (ga.migration().interval() > static_cast<uint32_t>(kMaxGenerations)) {
    return Invalid(
        "ga.migration.interval",
        absl::StrFormat("must be at most %d, got %d", kMaxGenerations, ga.migration().interval()));
  }
  o.migration.interval = static_cast<int>(ga.migration().interval());
  if (absl::Status s = CheckRange("ga.migration.fraction", ga.migration().fraction(), 0, 1);
      !s.ok()) {
    return s;
  }
  o.migration.fraction = ga.migration().fraction();
  if (ga.migration().lag() > static_cast<uint32_t>(ga::kMaxLag)) {
    return Invalid("ga.migration.lag", absl::StrFormat("must be at most %d, got %d", ga::kMaxLag,
                                                       ga.migration().lag()));
  }
  o.migration.lag = std::max(1, static_cast<int>(ga.migration().lag()));
  return absl::OkStatus();
}

absl::Status StoppingFromProto(const v1::Stopping& stop, ga::Options& o) {
  if (stop.generations() > static_cast<uint32_t>(kMaxGenerations)) {
    return Invalid("stopping.generations", absl::StrFormat("must be at most %d, got %d",
                                                           kMaxGenerations, stop.generations()));
  }
  o.stopping.generations = static_cast<int>(stop.generations());
  if (stop.stall_generations() < 1 ||
      stop.stall_generations() > static_cast<uint32_t>(kMaxGenerations)) {
    return Invalid(
        "stopping.stall_generations",
        absl::StrFormat("must be in [1, %d], got %d", kMaxGenerations, stop.stall_generations()));
  }
  o.stopping.stall_generations = static_cast<int>(stop.stall_generations());
  if (absl::Status s = CheckRange("stopping.function_tolerance", stop.function_tolerance(), 0, 1);
      !s.ok()) {
    return s;
  }
  o.stopping.function_tolerance = stop.function_tolerance();
  switch (stop.stall_test()) {
    case v1::STALL_TEST_UNSPECIFIED:
    case v1::STALL_TEST_MATLAB:
      o.stopping.stall_test = ga::StallTest::kMatlab;
      break;
    case v1::STALL_TEST_RELATIVE:
      o.stopping.stall_test = ga::StallTest::kRelative;
      break;
    default:
      return Invalid("stopping.stall_test", absl::StrCat("unknown value ", stop.stall_test()));
  }
  if (stop.has_fitness_limit()) {
    if (!std::isfinite(stop.fitness_limit())) {
      return Invalid("stopping.fitness_limit",
                     absl::StrFormat("must be finite, got %g", stop.fitness_limit()));
    }
    o.stopping.fitness_limit = stop.fitness_limit();
  }
  if (absl::Status s = CheckRange("stopping.max_time_s", stop.max_time_s(), 0, kMaxWallTime);
      !s.ok()) {
    return s;
  }
  if (stop.max_time_s() > 0) o.stopping.max_time = absl::Seconds(stop.max_time_s());
  if (stop.max_evaluations() > kMaxEvaluations) {
    return Invalid(
        "stopping.max_evaluations",
        absl::StrFormat("must be at most %d, got %d", kMaxEvaluations, stop.max_evaluations()));
  }
  o.stopping.max_evaluations = static_cast<int64_t>(stop.max_evaluations());
  return absl::OkStatus();
}

// GaOptions and Stopping of a filled spec (problems::FillDefaults): every field with a default
// is set.
absl::StatusOr<ga::Options> GaOptions(const v1::JobSpec& spec) {
  const v1::GaOptions& ga = spec.ga();
  ga::Options o;
  o.seed = spec.seed();
  o.islands = static_cast<int>(ga.islands());
  if (o.islands > kMaxIslands) {
    return Invalid("ga.islands",
                   absl::StrFormat("must be at most %d, got %d", kMaxIslands, o.islands));
  }
  o.population_size = static_cast<int>(ga.population_size());
  if (o.population_size < 2 || o.population_size > kMaxPopulation) {
    return Invalid("ga.population_size", absl::StrFormat("must be in [2, %d], got %d",
                                                         kMaxPopulation, o.population_size));
  }
  if (o.islands * o.population_size > kMaxCandidatesPerGeneration) {
    return Invalid("ga",
                   absl::StrFormat("islands × population_size must be at most %d, got %d",
                                   kMaxCandidatesPerGeneration, o.islands * o.population_size));
  }
  if (static_cast<int>(ga.elite_count()) >= o.population_size) {
    return Invalid("ga.elite_count", absl::StrFormat("must be below population_size %d, got %d",
                                                     o.population_size, ga.elite_count()));
  }
  o.elite_count = static_cast<int>(ga.elite_count());
  if (absl::Status s = CheckRange("ga.crossover_fraction", ga.crossover_fraction(), 0, 1);
      !s.ok()) {
    return s;
  }
  o.crossover_fraction = ga.crossover_fraction();
  for (absl::Status s : {MutationFromProto(ga, o), MigrationFromProto(ga, o),
                         StoppingFromProto(spec.stopping(), o)}) {
    if (!s.ok()) return s;
  }
  return o;
}

}  // namespace

absl::StatusOr<CompiledJob> CompileJob(const v1::JobSpec& given) {
  if (const size_t bytes = given.ByteSizeLong(); bytes > kMaxSpecBytes) {
    return absl::InvalidArgumentError(
        absl::StrFormat("spec: must be at most %d bytes encoded, got %d", kMaxSpecBytes, bytes));
  }
  // The spec as the coordinator stores it: below, every field with a default is read as it is.
  v1::JobSpec spec = problems::WithDefaults(given);
  if (const std::string why = WhyNotPrintable(spec.name(), kMaxNameLength); !why.empty()) {
    return Invalid("name", why);
  }
  absl::StatusOr<std::vector<ga::Gene>> genes;
  v1::ProblemSpec worker_problem;
  std::shared_ptr<const problems::Tuning> tuning;
  ResultCheck check{.min_fitness = problems::kLeastFitness};
  std::optional<CompiledPath> path;
  switch (spec.problem_case()) {
    case v1::JobSpec::kMrac: {
      if (absl::Status sizes = CheckMracSizes(spec.mrac()); !sizes.ok()) return sizes;
      // The one build of the job's tuning problem (the workers build theirs from worker_problem,
      // which is spec.mrac without the gene bounds that TuningFromProto ignores).
      absl::StatusOr<problems::Tuning> mrac = problems::TuningFromProto(spec.mrac());
      if (!mrac.ok()) {
        return absl::InvalidArgumentError(absl::StrCat("spec.", mrac.status().message()));
      }
      if (absl::Status steps = CheckMracSteps(spec.mrac()); !steps.ok()) return steps;
      genes = MracGenes(spec.mrac());
      *worker_problem.mutable_mrac() = spec.mrac();
      worker_problem.mutable_mrac()->clear_bounds();
      tuning = std::make_shared<const problems::Tuning>(*std::move(mrac));
      check.diagnostics = problems::DiagnosticsSize(*tuning);
      break;
    }
    case v1::JobSpec::kBenchmark: {
      genes = BenchmarkGenes(spec.benchmark());
      *worker_problem.mutable_benchmark() = spec.benchmark();
      absl::StatusOr<std::shared_ptr<const problems::Problem>> built =
          problems::BuildProblem(worker_problem);
      if (!built.ok()) {
        return absl::InvalidArgumentError(absl::StrCat("spec.", built.status().message()));
      }
      check.diagnostics = (*built)->diagnostics_size();
      break;
    }
    case v1::JobSpec::kPath: {
      absl::StatusOr<CompiledPath> compiled = CompilePath(spec.path());
      if (!compiled.ok()) return compiled.status();
      genes = JointGenes(compiled->model);
      path = *std::move(compiled);
      check.diagnostics = path::kPointDiagnostics;
      break;
    }
    case v1::JobSpec::PROBLEM_NOT_SET:
      return Invalid("problem", "set one of mrac, benchmark or path");
  }
  if (!genes.ok()) return genes.status();
  absl::StatusOr<ga::Problem> problem = ga::Problem::Create(*std::move(genes));
  if (!problem.ok()) return Invalid("problem", problem.status().message());
  absl::StatusOr<ga::Options> options = GaOptions(spec);
  if (!options.ok()) return options.status();
  if (absl::Status s = SearchOptionsFromProto(spec.ga(), problem->n_genes(), *options); !s.ok()) {
    return s;
  }
  if (options->multi_objective_islands()) {
    absl::StatusOr<JobObjectives> objectives = ObjectivesFromSpec(spec, tuning.get());
    if (!objectives.ok()) return objectives.status();
    const ga::Nsga2Options nsga2 = options->multi_objective.nsga2;
    options->multi_objective = std::move(objectives->multi_objective);
    options->multi_objective.nsga2 = nsga2;
  } else if (spec.ga().objectives_size() > 0) {
    return Invalid("ga.objectives",
                   "only nsga2 islands have objectives; set ga.algorithms to nsga2");
  }
  if (absl::Status s = ga::Options::Validate(*options, *problem); !s.ok()) {
    return Invalid("ga", s.message());
  }
  if (!path) {
    // What the job may store: every generation's individuals, genes and diagnostics as doubles.
    const double bytes = 8.0 * options->islands * options->population_size *
                         (problem->n_genes() + check.diagnostics) *
                         (options->stopping.generations + 1.0);
    if (bytes > kMaxJobBytes) {
      return Invalid("stopping.generations",
                     absl::StrFormat("islands × population × (genes + diagnostics) × 8 B × "
                                     "(generations + 1) = %.3g GB would be stored, at most %.3g GB",
                                     bytes / 1e9, kMaxJobBytes / 1e9));
    }
  }
  return CompiledJob{std::move(spec),     *std::move(problem),
                     *std::move(options), std::move(worker_problem),
                     std::move(tuning),   check,
                     std::move(path)};
}

}  // namespace pumatune::server
