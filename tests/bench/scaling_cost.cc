#include "tests/bench/scaling_cost.h"

#include <time.h>

#include <string>
#include <utility>

#include "tests/bench/preset_run.h"
#include "worker/sim/diagnostics_layout.h"

namespace pumatune::bench {
namespace {

// A payload run's cost per step over a nominal one's (issue 37, from bench_dynamics: the
// generic RNEA + CRBA path against the closed form).
constexpr double kPayloadStepWeight = 1.8;

double ThreadCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

double StepCost(const sim::TuningProblem& problem, absl::Span<const double> diagnostics) {
  const int variants = sim::VariantCount(problem);
  const size_t runs = problem.scenarios.size() * static_cast<size_t>(variants);
  if (diagnostics.size() < runs * sim::kDiagnosticsPerRun) return 0;
  double steps = 0;
  for (size_t r = 0; r < runs; ++r) {
    const absl::Span<const double> block = diagnostics.subspan(r * sim::kDiagnosticsPerRun);
    const size_t v = r % static_cast<size_t>(variants);
    const bool payload = !problem.variants.empty() && problem.variants[v].payload_kg > 0;
    steps += (payload ? kPayloadStepWeight : 1.0) *
             (block[sim::kRunStepsAccepted] + block[sim::kRunStepsRejected]);
  }
  return steps;
}

std::string EvaluationCache::Key(absl::Span<const double> genome) {
  return std::string(reinterpret_cast<const char*>(genome.data()), genome.size() * sizeof(double));
}

const EvaluationCache::Entry* EvaluationCache::Find(absl::Span<const double> genome) const {
  const auto it = entries_.find(Key(genome));
  return it == entries_.end() ? nullptr : &it->second;
}

void EvaluationCache::Insert(absl::Span<const double> genome, Entry entry) {
  entries_.insert_or_assign(Key(genome), std::move(entry));
}

ga::ThreadPoolEvaluator::Fitness TimedMracFitness(const problems::Tuning& mrac,
                                                  std::vector<TaskCost>* log,
                                                  EvaluationCache* cache) {
  return [fitness = MracFitness(mrac), &mrac, log, cache](absl::Span<const double> genome) {
    if (cache != nullptr) {
      if (const EvaluationCache::Entry* hit = cache->Find(genome)) {
        log->push_back(hit->cost);
        return hit->evaluation;
      }
    }
    const double start = ThreadCpuSeconds();
    ga::Evaluation e = fitness(genome);
    const double cpu_s = ThreadCpuSeconds() - start;
    const TaskCost cost{e.fitness, cpu_s, StepCost(mrac.problem, e.diagnostics)};
    log->push_back(cost);
    if (cache != nullptr) cache->Insert(genome, {e, cost});
    return e;
  };
}

}  // namespace pumatune::bench
