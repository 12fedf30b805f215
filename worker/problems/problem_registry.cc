#include "worker/problems/problem_registry.h"

#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "worker/problems/benchmark.h"
#include "worker/problems/path_point_from_proto.h"
#include "worker/problems/spec_defaults.h"
#include "worker/problems/tuning_from_proto.h"

namespace pumatune::problems {
namespace {

class TuningFitness final : public Problem {
 public:
  explicit TuningFitness(Tuning mrac)
      : mrac_(std::move(mrac)), diagnostics_size_(DiagnosticsSize(mrac_)) {}
  int diagnostics_size() const override { return diagnostics_size_; }

  absl::StatusOr<Evaluation> Evaluate(absl::Span<const double> genome) const override {
    absl::StatusOr<sim::TuningEvaluation> e = sim::Evaluate(mrac_.problem, mrac_.plants, genome);
    if (!e.ok()) return e.status();
    return Evaluation{e->fitness, std::move(e->diagnostics)};
  }

 private:
  const Tuning mrac_;
  const int diagnostics_size_;
};

// Genome θ (6 joint angles, rad); diagnostics position_error, kinetic_energy, max_torque_ratio,
// max_step_ratio (path::kPointDiagnostics).
class PathPointFitness final : public Problem {
 public:
  explicit PathPointFitness(PathPoint point) : point_(std::move(point)) {}
  int diagnostics_size() const override { return path::kPointDiagnostics; }

  absl::StatusOr<Evaluation> Evaluate(absl::Span<const double> genome) const override {
    if (genome.size() != robot::kDof) {
      return absl::InvalidArgumentError(
          absl::StrFormat("genome: a path point has 6 genes, got %d", genome.size()));
    }
    const robot::Vector6 theta(genome.data());
    if (!theta.allFinite()) return absl::InvalidArgumentError("genome: not finite");
    const path::PointEvaluation e = path::EvaluatePoint(point_.model, point_.problem, theta);
    return Evaluation{e.fitness,
                      {e.position_error, e.kinetic_energy, e.max_torque_ratio, e.max_step_ratio}};
  }

 private:
  const PathPoint point_;
};

Evaluation RastriginEvaluation(absl::Span<const double> x) { return {Rastrigin(x), {}}; }
Evaluation SphereEvaluation(absl::Span<const double> x) { return {Sphere(x), {}}; }
// The scalar fitness is f1 + f2; the diagnostics are the objectives {f1, f2}.
Evaluation Zdt1Evaluation(absl::Span<const double> x) {
  const std::array<double, 2> f = Zdt1(x);
  return {f[0] + f[1], {f[0], f[1]}};
}

class BenchmarkFitness final : public Problem {
 public:
  using Function = Evaluation (*)(absl::Span<const double>);
  // Genes outside [lo, hi] are an error (ZDT1 is undefined outside [0, 1]).
  BenchmarkFitness(Function f, uint32_t dimension, double lo, double hi, int diagnostics_size)
      : f_(f), dimension_(dimension), lo_(lo), hi_(hi), diagnostics_size_(diagnostics_size) {}
  int diagnostics_size() const override { return diagnostics_size_; }

  absl::StatusOr<Evaluation> Evaluate(absl::Span<const double> genome) const override {
    if (genome.size() != dimension_) {
      return absl::InvalidArgumentError(
          absl::StrFormat("genome: the benchmark has %d genes, got %d", dimension_, genome.size()));
    }
    for (size_t i = 0; i < genome.size(); ++i) {
      if (!std::isfinite(genome[i])) {
        return absl::InvalidArgumentError(absl::StrCat("genome[", i, "]: not finite"));
      }
      if (genome[i] < lo_ || genome[i] > hi_) {
        return absl::InvalidArgumentError(absl::StrFormat(
            "genome[%d]: the benchmark is defined on [%g, %g], got %g", i, lo_, hi_, genome[i]));
      }
    }
    return f_(genome);
  }

 private:
  const Function f_;
  const uint32_t dimension_;
  const double lo_, hi_;
  const int diagnostics_size_;
};

absl::StatusOr<std::shared_ptr<const Problem>> BuildBenchmark(const v1::BenchmarkProblem& b) {
  BenchmarkFitness::Function f = nullptr;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double lo = -kInf, hi = kInf;
  switch (b.function()) {
    case v1::BENCHMARK_FUNCTION_UNSPECIFIED:
    case v1::BENCHMARK_FUNCTION_RASTRIGIN:
      f = RastriginEvaluation;
      break;
    case v1::BENCHMARK_FUNCTION_SPHERE:
      f = SphereEvaluation;
      break;
    case v1::BENCHMARK_FUNCTION_ZDT1:
      f = Zdt1Evaluation;
      lo = 0;
      hi = 1;
      break;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat("benchmark.function: unknown value ", b.function()));
  }
  // The job's bounds (lo, hi) are the GA's business: the worker evaluates given genomes.
  const uint32_t dimension = b.dimension() == 0 ? defaults::kBenchmarkDimension : b.dimension();
  if (b.function() == v1::BENCHMARK_FUNCTION_ZDT1 && dimension < 2) {
    return absl::InvalidArgumentError(
        absl::StrFormat("benchmark.dimension: ZDT1 needs at least 2 genes, got %d", dimension));
  }
  const int diagnostics =
      b.function() == v1::BENCHMARK_FUNCTION_ZDT1 ? static_cast<int>(kZdt1Objectives.size()) : 0;
  return std::make_shared<const BenchmarkFitness>(f, dimension, lo, hi, diagnostics);
}

}  // namespace

absl::StatusOr<std::shared_ptr<const Problem>> BuildProblem(const v1::ProblemSpec& spec) {
  switch (spec.problem_case()) {
    case v1::ProblemSpec::kMrac: {
      absl::StatusOr<Tuning> mrac = TuningFromProto(spec.mrac());
      if (!mrac.ok()) return mrac.status();
      return std::make_shared<const TuningFitness>(*std::move(mrac));
    }
    case v1::ProblemSpec::kBenchmark:
      return BuildBenchmark(spec.benchmark());
    case v1::ProblemSpec::kPathPoint: {
      absl::StatusOr<PathPoint> point = PathPointFromProto(spec.path_point());
      if (!point.ok()) return point.status();
      return std::make_shared<const PathPointFitness>(*std::move(point));
    }
    case v1::ProblemSpec::PROBLEM_NOT_SET:
      break;
  }
  return absl::InvalidArgumentError("problem: one of mrac, benchmark or path_point is required");
}

int DiagnosticsSize(const Tuning& mrac) {
  return static_cast<int>(sim::DiagnosticNames(mrac.problem).size());
}

absl::StatusOr<int> DiagnosticsSize(const v1::ProblemSpec& spec) {
  absl::StatusOr<std::shared_ptr<const Problem>> problem = BuildProblem(spec);
  if (!problem.ok()) return problem.status();
  return (*problem)->diagnostics_size();
}

absl::Status ProblemRegistry::Add(const v1::ProblemSpec& spec) {
  absl::StatusOr<std::shared_ptr<const Problem>> problem = BuildProblem(spec);
  absl::Status status = problem.status();
  absl::MutexLock lock(&mutex_);
  problems_.insert_or_assign(spec.problem_id(), std::move(problem));
  return status;
}

void ProblemRegistry::Forget(const std::string& problem_id) {
  absl::MutexLock lock(&mutex_);
  problems_.erase(problem_id);
}

v1::Result ProblemRegistry::Evaluate(const v1::Task& task) const {
  const absl::Time start = absl::Now();
  v1::Result result;
  result.set_task_id(task.task_id());
  result.set_attempt(task.attempt());
  std::shared_ptr<const Problem> problem;
  {
    absl::MutexLock lock(&mutex_);
    auto it = problems_.find(task.problem_id());
    if (it == problems_.end()) {
      result.set_error(
          absl::StrCat("problem_id: '", task.problem_id(), "' has no ProblemSpec on this stream"));
      return result;
    }
    if (!it->second.ok()) {
      result.set_error(
          absl::StrCat("problem '", task.problem_id(), "': ", it->second.status().message()));
      return result;
    }
    problem = *it->second;
  }
  absl::StatusOr<Evaluation> evaluation = problem->Evaluate(task.genome());
  if (evaluation.ok()) {
    result.set_fitness(evaluation->fitness);
    result.mutable_diagnostics()->Assign(evaluation->diagnostics.begin(),
                                         evaluation->diagnostics.end());
  } else {
    result.set_error(std::string(evaluation.status().message()));
  }
  result.set_wall_time_s(absl::ToDoubleSeconds(absl::Now() - start));
  return result;
}

}  // namespace pumatune::problems
