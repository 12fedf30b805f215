#include "server/path/point_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "server/ga/engine.h"
#include "server/ga/problem.h"
#include "server/ga/random.h"
#include "worker/problems/spec_defaults.h"

namespace pumatune::planner {
namespace {

constexpr int kJoints = 6;

// SplitMix64's output function (Steele, Lea & Flood 2014).
uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

absl::StatusOr<std::vector<ga::Gene>> Genes(const PointSearch& s) {
  std::vector<ga::Gene> genes;
  for (int i = 0; i < kJoints; ++i) {
    const double lo = std::max(s.previous[i] - s.step_bound[i], s.q_min[i]);
    const double hi = std::min(s.previous[i] + s.step_bound[i], s.q_max[i]);
    if (!(std::isfinite(lo) && std::isfinite(hi) && s.step_bound[i] > 0 && lo <= hi)) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "point %d joint %d: no bounds from previous %g, step_bound %g and limits [%g, %g]",
          s.index, i + 1, s.previous[i], s.step_bound[i], s.q_min[i], s.q_max[i]));
    }
    genes.push_back({absl::StrCat("theta", i + 1), lo, hi, false});
  }
  return genes;
}

// θ_{k−1}, the extrapolation 2θ_{k−1} − θ_{k−2} when given, each followed by its neighbours:
// kSeedNeighbours Gaussian draws at each σ of kSeedScales (times ε), all clipped to the genes'
// bounds, as many rows as the islands hold.
std::vector<double> SeedRows(const PointSearch& s, const std::vector<ga::Gene>& genes,
                             uint64_t seed) {
  std::vector<std::array<double, kJoints>> centres = {s.previous};
  if (s.before_previous) {
    std::array<double, kJoints> x;
    for (int i = 0; i < kJoints; ++i) x[i] = 2 * s.previous[i] - (*s.before_previous)[i];
    centres.push_back(x);
  }
  // A stream of its own: generation −1 is never one of the GA's.
  ga::Stream stream(seed, 0, -1, ga::Purpose::kCreation);
  std::vector<double> rows;
  const size_t capacity = static_cast<size_t>(s.options.islands) * s.options.population_size;
  auto add = [&](const std::array<double, kJoints>& centre, double scale) {
    if (rows.size() / kJoints >= capacity) return;
    for (int i = 0; i < kJoints; ++i) {
      const double x = centre[i] + scale * s.step_bound[i] * stream.Normal();
      rows.push_back(std::clamp(x, genes[i].lo, genes[i].hi));
    }
  };
  for (const std::array<double, kJoints>& centre : centres) add(centre, 0);
  for (double scale : kSeedScales) {
    for (const std::array<double, kJoints>& centre : centres) {
      for (int j = 0; j < kSeedNeighbours; ++j) add(centre, scale);
    }
  }
  return rows;
}

}  // namespace

ga::Options DefaultPointOptions() {
  ga::Options options;
  options.islands = problems::defaults::kPathIslands;
  options.population_size = problems::defaults::kPathPopulation;
  options.stopping.generations = problems::defaults::kPathGenerations;
  options.mutation.scale = problems::defaults::kPathMutationScale;
  return options;
}

uint64_t PointSeed(uint64_t job_seed, int k) {
  return SplitMix64(SplitMix64(job_seed) ^ static_cast<uint64_t>(k));
}

absl::StatusOr<PointResult> PlanPoint(const PointSearch& search, ga::BatchEvaluator* evaluator,
                                      std::function<bool()> cancelled) {
  const absl::Time start = absl::Now();
  absl::StatusOr<std::vector<ga::Gene>> genes = Genes(search);
  if (!genes.ok()) return genes.status();
  absl::StatusOr<ga::Problem> problem = ga::Problem::Create(*genes);
  if (!problem.ok()) return problem.status();
  ga::Options options = search.options;
  options.seed = PointSeed(search.options.seed, search.index);
  options.initial_population = SeedRows(search, *genes, options.seed);
  absl::StatusOr<ga::Engine> engine = ga::Engine::Create(*problem, options, evaluator);
  if (!engine.ok()) return engine.status();

  PointResult result;
  engine->set_observer([&](const ga::GenerationEvent& event, const ga::State& state) {
    double sum = 0;
    size_t count = 0;
    for (const ga::IslandState& island : state.islands) {
      for (double score : island.scores) sum += score;
      count += island.scores.size();
    }
    result.history.push_back(
        {event.generation, state.best_history.back(), sum / count, event.evaluations});
  });
  if (cancelled) engine->set_cancel(std::move(cancelled));
  absl::StatusOr<ga::Outcome> outcome = engine->Run();
  if (!outcome.ok()) return outcome.status();
  if (outcome->reason == ga::StopReason::kCancelled) {
    return absl::CancelledError(absl::StrCat("point ", search.index, ": cancelled"));
  }

  result.theta = std::move(outcome->genome);
  result.fitness = outcome->fitness;
  result.diagnostics = std::move(outcome->diagnostics);
  result.generations = engine->state().generation;
  result.evaluations = outcome->evaluations;
  result.wall_time_s = absl::ToDoubleSeconds(absl::Now() - start);
  return result;
}

}  // namespace pumatune::planner
